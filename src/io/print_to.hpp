// fmt formatting straight into a stream, for the text exports (XYZ, legacy VTK, VTP headers).
// Not a file writer (io/snapshot_export.hpp opens and checks the files).
#pragma once

#include <iterator>
#include <ostream>
#include <utility>

#include <fmt/format.h>

namespace oobleck {

// fmt's "{}" for a double is the shortest decimal that reads back to the same double.
template <class... Args>
void print_to(std::ostream& out, fmt::format_string<Args...> format, Args&&... args) {
  fmt::format_to(std::ostreambuf_iterator<char>(out), format, std::forward<Args>(args)...);
}

}  // namespace oobleck
