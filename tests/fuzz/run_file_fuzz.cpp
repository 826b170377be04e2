// libFuzzer harness: the run.h5 reader and what `oobleck info` and `oobleck export` compute
// from it. Bad input may only raise InputError (exit 2 naming the dataset); anything else —
// another exception, a crash, a hang inside libhdf5, a leak of ours — is a bug. Seeds: run
// files written by `oobleck run` (scripts/fuzz), read beside that run's snapshot files.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "fuzz_support.hpp"

namespace {

// The input as run.h5 in a folder of this process beside a copy of the seed run's snapshot
// files (OOBLECK_FUZZ_SNAPSHOTS, set by scripts/fuzz): a mutated run.h5 then links real
// snapshot files and the reader goes on to its checkpoint.
std::filesystem::path run_file_beside_snapshots(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path folder = [] {
    const std::filesystem::path base = oobleck::fuzz::input_file(nullptr, 0, "_run"), f = base.string() + "_folder";
    std::filesystem::remove(base);
    std::filesystem::remove_all(f);
    std::filesystem::create_directories(f);
    if (const char* snapshots = std::getenv("OOBLECK_FUZZ_SNAPSHOTS"); snapshots && std::filesystem::is_directory(snapshots))
      std::filesystem::copy(snapshots, f / "run_snapshots", std::filesystem::copy_options::recursive);
    return f;
  }();
  const std::filesystem::path file = folder / "run.h5";
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), size);
  return file;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = run_file_beside_snapshots(data, size);
  oobleck::fuzz::read_as_info_and_export(file);
  return 0;
}
