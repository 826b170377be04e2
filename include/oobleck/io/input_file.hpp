// The one check every reader makes before it opens a file named on the command line, in a case
// or grid file or in a run file: a regular file (and not too large to read whole). Not a parser.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace oobleck {

// Largest case, grid or base file read: they are a few kB; /dev/zero or a sparse file of
// terabytes must not be read into memory before the parser refuses it.
inline constexpr std::uintmax_t kMaxCaseFileBytes = std::uintmax_t{16} << 20;

enum class FileLinks { follow, refuse };  // refuse: a symbolic link is not this file (snapshot files)

// Why `file` cannot be opened as `expected` ("the case file"), or nullopt when it can: it does not
// exist, is a folder, is not a regular file (a FIFO blocks in open, a device never ends), is a
// symbolic link (FileLinks::refuse) or holds more than max_bytes. Checked with stat, before any open.
std::optional<std::string> unreadable_file_problem(
    const std::filesystem::path& file, std::string_view expected,
    std::uintmax_t max_bytes = std::numeric_limits<std::uintmax_t>::max(), FileLinks links = FileLinks::follow);

// Throws InputError naming `file` for what unreadable_file_problem finds. For files a library
// opens by name (HDF5).
void require_regular_file(const std::filesystem::path& file, std::string_view expected,
                          std::uintmax_t max_bytes = std::numeric_limits<std::uintmax_t>::max(),
                          FileLinks links = FileLinks::follow);

// The whole of `file` after require_regular_file, read from a descriptor opened non-blocking and
// checked again with fstat (a FIFO put there after the check cannot block either), at most
// max_bytes of it: a file that grew past them is refused the same way.
std::string read_regular_file(const std::filesystem::path& file, std::string_view expected, std::uintmax_t max_bytes);

}  // namespace oobleck
