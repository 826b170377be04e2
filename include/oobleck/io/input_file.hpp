// The check every reader makes before it opens a file named on the command line or in a case.
#pragma once

#include <filesystem>
#include <string_view>

namespace oobleck {

// Throws InputError naming `file` unless it is an existing regular file: a missing file, a
// folder, or a FIFO or device (which would block or never end when read) is refused before it
// is opened. `expected` says what the file should be ("a configuration file").
void require_regular_file(const std::filesystem::path& file, std::string_view expected);

}  // namespace oobleck
