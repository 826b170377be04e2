// `base = "FILE"` in a case file or a grid file: the case file it builds on, resolved
// relative to the file's folder. Not the reading of either file (io/case_file.hpp, sweep/sweep.hpp).
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace oobleck {

// The most bases below a case file (or a grid file): a chain of 20 000 took over a minute.
inline constexpr std::size_t kMaxBaseDepth = 64;

// The base named at file:line (`value`: the string given; nullopt: not a string), absolute.
// InputError at file:line unless it is an existing file outside `chain` (the files whose bases
// lead here, the file itself included: a base among them is a cycle), and `chain` holds at most
// kMaxBaseDepth files.
std::filesystem::path base_file(const std::optional<std::string>& value, const std::filesystem::path& file, long line,
                                const std::vector<std::filesystem::path>& chain = {});

}  // namespace oobleck
