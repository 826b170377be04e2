// libFuzzer harness: the case-file parser with --set overrides. The input is TOML text, then
// optionally a line "--set" and one override per line. Bad input may only raise InputError
// (exit 2 with a message); anything else — another exception, a crash, a hang, a leak — is
// a bug. A case that parses must survive to_toml → parse_case with the same flatten().
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "oobleck/io/case_file.hpp"
#include "oobleck/util/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t split = input.find("\n--set\n");
  const std::string toml = input.substr(0, split);
  std::vector<std::string> overrides;
  if (split != std::string::npos) {
    std::istringstream rest(input.substr(split + 7));
    for (std::string line; std::getline(rest, line);) overrides.push_back(line);
  }
  oobleck::CaseParameters parsed;
  try {
    parsed = oobleck::parse_case(toml, "/nonexistent/fuzz.toml", overrides);
  } catch (const oobleck::InputError&) {
    return 0;
  }
  const std::string written = oobleck::to_toml(parsed);
  const oobleck::CaseParameters again = oobleck::parse_case(written, "/nonexistent/fuzz.toml");
  if (oobleck::flatten(again) != oobleck::flatten(parsed)) __builtin_trap();  // the round trip must hold
  return 0;
}
