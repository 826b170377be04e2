// libFuzzer harness: the run.h5 reader and what `oobleck info` and `oobleck export` compute
// from it. Bad input may only raise InputError (exit 2 naming the dataset); anything else —
// another exception, a crash, a hang inside libhdf5, a leak of ours — is a bug. Seeds: run
// files written by `oobleck run` (scripts/fuzz).
#include <cstdint>
#include <sstream>

#include "fuzz_support.hpp"
#include "oobleck/app/simulation.hpp"
#include "oobleck/io/run_record.hpp"
#include "oobleck/io/snapshot_export.hpp"
#include "oobleck/util/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = oobleck::fuzz::input_file(data, size, ".h5");
  try {
    const oobleck::RunRecord r = oobleck::read_run_file(file);
    (void)oobleck::run_summary(r).dump();
    std::ostringstream frames;
    for (const oobleck::Snapshot& s : r.snapshots) oobleck::write_extended_xyz(frames, s, "fuzz");
  } catch (const oobleck::InputError&) {
  }
  return 0;
}
