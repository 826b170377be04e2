#include "oobleck/io/input_file.hpp"

#include <system_error>

#include <fmt/format.h>

#include "oobleck/util/errors.hpp"

namespace oobleck {

void require_regular_file(const std::filesystem::path& file, std::string_view expected) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw InputError(file, 0, fmt::format("does not exist, expected {}", expected));
  if (std::filesystem::is_directory(file, ec)) throw InputError(file, 0, fmt::format("is a directory, expected {}", expected));
  if (!std::filesystem::is_regular_file(file, ec))
    throw InputError(file, 0, fmt::format("is not a regular file (a FIFO, device or socket), expected {}", expected));
}

}  // namespace oobleck
