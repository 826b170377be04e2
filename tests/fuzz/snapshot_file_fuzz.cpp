// libFuzzer harness: a run's snapshot folder (run_snapshots/<k>.h5, the files run.h5 links)
// under a real run file, read as `oobleck info`, `export` and `restart` read it. The input is
// one snapshot file; run.h5 and the other snapshot files are the seed run's (scripts/fuzz sets
// OOBLECK_FUZZ_RUN to its run.h5). Bad input may only raise InputError (exit 2 naming the file
// and object); a crash, a hang inside libhdf5, another exception or a leak of ours is a bug.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "fuzz_support.hpp"

namespace fs = std::filesystem;

namespace {

// A folder of this process holding a copy of the seed run (run.h5 and run_snapshots/); the
// input replaces its first snapshot file. Empty when OOBLECK_FUZZ_RUN is not set.
fs::path seed_run_copy() {
  static const fs::path run = [] {
    const char* seed = std::getenv("OOBLECK_FUZZ_RUN");
    if (!seed || !fs::is_regular_file(seed)) return fs::path();
    const fs::path base = oobleck::fuzz::input_file(nullptr, 0, "_snapshots"), folder = base.string() + "_folder";
    fs::remove(base);
    fs::remove_all(folder);
    fs::create_directories(folder);
    fs::copy_file(seed, folder / "run.h5");
    const fs::path snapshots = fs::path(seed).parent_path() / "run_snapshots";
    if (fs::is_directory(snapshots)) fs::copy(snapshots, folder / "run_snapshots", fs::copy_options::recursive);
    return folder / "run.h5";
  }();
  return run;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path run = seed_run_copy();
  if (run.empty()) {  // without the seed run there is nothing to link the input: say so once
    static bool told = false;
    if (!told) std::fprintf(stderr, "snapshot_file_fuzz: set OOBLECK_FUZZ_RUN to a run.h5 with snapshots\n");
    told = true;
    return 0;
  }
  std::ofstream(run.parent_path() / "run_snapshots" / "0.h5", std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  oobleck::fuzz::read_as_info_and_export(run);
  return 0;
}
