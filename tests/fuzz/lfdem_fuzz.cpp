// libFuzzer harness: the LF_DEM configuration reader (.dat) and the configuration checks
// every read passes. Bad input may only raise InputError; anything else is a bug.
#include <cstdint>

#include "fuzz_support.hpp"
#include "oobleck/io/configuration_io.hpp"
#include "oobleck/util/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = oobleck::fuzz::input_file(data, size, ".dat");
  try {
    const oobleck::Configuration c = oobleck::read_configuration(file);
    (void)c.volume_fraction();
  } catch (const oobleck::InputError&) {
  }
  return 0;
}
