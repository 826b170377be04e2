// What the libFuzzer harnesses share: the input written to a private file (the readers
// take paths), and the one exception type bad input may raise. Not a harness.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace oobleck::fuzz {

// The input as a file with the given extension in /dev/shm (or /tmp), one per process.
inline std::filesystem::path input_file(const std::uint8_t* data, std::size_t size, const std::string& extension) {
  static const std::filesystem::path dir = std::filesystem::exists("/dev/shm") ? "/dev/shm" : "/tmp";
  const std::filesystem::path file = dir / ("oobleck_fuzz_" + std::to_string(::getpid()) + extension);
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), size);
  return file;
}

}  // namespace oobleck::fuzz
