// What the libFuzzer harnesses share: the input written to a private file (the readers
// take paths), and what info and export read of a run file, where the one exception type bad
// input may raise is caught. Not a harness.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "oobleck/io/run_record.hpp"
#include "oobleck/io/snapshot_export.hpp"
#include "oobleck/run/simulation.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck::fuzz {

// The input as a file with the given extension in /dev/shm (or /tmp), one per process.
inline std::filesystem::path input_file(const std::uint8_t* data, std::size_t size, const std::string& extension) {
  static const std::filesystem::path dir = std::filesystem::exists("/dev/shm") ? "/dev/shm" : "/tmp";
  const std::filesystem::path file = dir / ("oobleck_fuzz_" + std::to_string(::getpid()) + extension);
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), size);
  return file;
}

// What `info` and `export` read of a run file: the record, its summary, the extended-XYZ frames
// of every snapshot. Bad input may only raise InputError, caught here.
inline void read_as_info_and_export(const std::filesystem::path& run_file) {
  try {
    const RunRecord r = read_run_file(run_file);
    (void)run_summary(r).dump();
    std::ostringstream frames;
    for (const Snapshot& s : r.snapshots) write_extended_xyz(frames, s, "fuzz");
  } catch (const InputError&) {
  }
}

}  // namespace oobleck::fuzz
