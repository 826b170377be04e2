// libFuzzer harness: the run.h5 reader and what `oobleck info` computes from it. Bad input
// may only raise InputError (exit 2 naming the dataset); anything else is a bug. Seeds:
// run files written by the tests and by `oobleck run` on the cases.
#include <cstdint>

#include "fuzz_support.hpp"
#include "oobleck/io/run_record.hpp"
#include "oobleck/app/simulation.hpp"
#include "oobleck/util/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = oobleck::fuzz::input_file(data, size, ".h5");
  try {
    const oobleck::RunRecord r = oobleck::read_run_file(file);
    (void)oobleck::run_summary(r).dump();
  } catch (const oobleck::InputError&) {
  }
  return 0;
}
