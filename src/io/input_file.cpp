#include "oobleck/io/input_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "oobleck/util/errors.hpp"

namespace oobleck {

namespace {

// What a stat says is wrong with the file, or nullopt.
std::optional<std::string> stat_problem(const struct stat& st, std::string_view expected, std::uintmax_t max_bytes) {
  const auto kind = [&]() -> const char* {
    if (S_ISFIFO(st.st_mode)) return "a FIFO";
    if (S_ISCHR(st.st_mode)) return "a character device";
    if (S_ISBLK(st.st_mode)) return "a block device";
    if (S_ISSOCK(st.st_mode)) return "a socket";
    return "not a file";
  };
  if (S_ISDIR(st.st_mode)) return fmt::format("is a folder, not {}", expected);
  if (S_ISLNK(st.st_mode))
    return fmt::format("is a symbolic link, not {} (links are not followed here: one could lead into another run)",
                       expected);
  if (!S_ISREG(st.st_mode))
    return fmt::format("is not a regular file ({}), not {}: reading it would block or never end", kind(), expected);
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    return fmt::format("holds {} bytes, more than {} may ({} bytes)", st.st_size, expected, max_bytes);
  return std::nullopt;
}

}  // namespace

std::optional<std::string> unreadable_file_problem(const std::filesystem::path& file, std::string_view expected,
                                                   std::uintmax_t max_bytes, FileLinks links) {
  struct stat st {};
  const int status = links == FileLinks::refuse ? ::lstat(file.c_str(), &st) : ::stat(file.c_str(), &st);
  if (status != 0)
    return errno == ENOENT || errno == ENOTDIR ? fmt::format("cannot open {}: it does not exist", expected)
                                               : fmt::format("cannot open {} ({})", expected, std::strerror(errno));
  return stat_problem(st, expected, max_bytes);
}

void require_regular_file(const std::filesystem::path& file, std::string_view expected, std::uintmax_t max_bytes,
                          FileLinks links) {
  if (const auto problem = unreadable_file_problem(file, expected, max_bytes, links))
    throw InputError(file, 0, *problem);
}

std::string read_regular_file(const std::filesystem::path& file, std::string_view expected, std::uintmax_t max_bytes) {
  require_regular_file(file, expected, max_bytes);
  const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) throw InputError(file, 0, fmt::format("cannot open {} ({})", expected, std::strerror(errno)));
  std::string text;
  struct stat st {};
  std::optional<std::string> problem = ::fstat(fd, &st) != 0
                                           ? fmt::format("cannot open {} ({})", expected, std::strerror(errno))
                                           : stat_problem(st, expected, max_bytes);
  char buffer[1 << 16];
  while (!problem) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) problem = fmt::format("cannot read {} ({})", expected, std::strerror(errno));
    if (got <= 0) break;
    text.append(buffer, static_cast<std::size_t>(got));
    if (text.size() > max_bytes) problem = fmt::format("holds more than the {} bytes {} may", max_bytes, expected);
  }
  ::close(fd);
  if (problem) throw InputError(file, 0, *problem);
  return text;
}

}  // namespace oobleck
