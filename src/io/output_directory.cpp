#include "oobleck/io/output_directory.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <system_error>

#include "oobleck/util/errors.hpp"

namespace oobleck {

namespace fs = std::filesystem;

std::optional<std::string> unsafe_folder_name(std::string_view key, std::string_view value) {
  const auto plain = [](unsigned char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
           c == '+' || c == '-';
  };
  bool safe =
      !value.empty() && value.size() <= 255 && value.front() != '.' && value.front() != '+' && value.front() != '-';
  for (std::size_t k = 0; safe && k < value.size(); ++k) {
    const auto c = static_cast<unsigned char>(value[k]);
    // Non-ASCII: UTF-8 bytes (the case and grid readers check the encoding), except the C1 controls U+0080..U+009F.
    safe = plain(c) || (c >= 0x80 && !c1_control_at(value, k));
  }
  if (safe) return std::nullopt;
  return fmt::format("{} = \"{}\" is not a safe folder name (accepted: {})", key, visible_text(value), kFolderNameRule);
}

std::string visible_text(std::string_view value) {
  std::string shown;
  for (const char ch : value) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\')
      shown += std::string("\\") + ch;
    else if (c < 0x20 || c == 0x7F)
      shown += fmt::format("\\u{:04X}", c);
    else
      shown += ch;
  }
  return shown;
}

// ---------------------------------------------------------------------------------------------

fs::path run_lock_file(const fs::path& run_file) {
  std::string name = ".";  // built with += : GCC 12 warns falsely on the + chain (PR 105329)
  name += run_file.filename().string();
  name += ".lock";
  return run_file.parent_path() / name;
}

std::optional<pid_t> lock_holder(const fs::path& lock_file) {
  const int fd = ::open(lock_file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  char text[32] = {};
  const ssize_t n = ::read(fd, text, sizeof text - 1);
  ::close(fd);
  pid_t pid = 0;
  if (n <= 0 || std::from_chars(text, text + n, pid).ec != std::errc{} || pid <= 0) return std::nullopt;
  return pid;
}

fs::path run_folder_lock_file(const fs::path& run_folder) { return run_folder / ".oobleck-task.lock"; }

namespace {

// Opens lock_file and flocks it (LOCK_EX or LOCK_SH, never waiting); the descriptor. A lock
// held the other way is refused with an InputError naming `what` and the holder when known.
int take_flock(const fs::path& lock_file, const std::string& what, int operation) {
  const int fd = ::open(lock_file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(lock_file, 0, fmt::format("cannot create the lock file ({})", std::strerror(errno)));
  if (::flock(fd, operation | LOCK_NB) == 0) return fd;
  const int error = errno;
  // Refused an exclusive lock that a shared one would get: shared holders (their pids are not recorded).
  const bool shared_holders = error == EWOULDBLOCK && operation == LOCK_EX && ::flock(fd, LOCK_SH | LOCK_NB) == 0;
  ::close(fd);
  if (error != EWOULDBLOCK) throw InputError(lock_file, 0, fmt::format("cannot lock ({})", std::strerror(error)));
  const std::optional<pid_t> holder = lock_holder(lock_file);
  const std::string who = shared_holders ? std::string("shared by Slurm array tasks of a sweep")
                          : holder       ? fmt::format("pid {}", *holder)
                                         : std::string("pid unknown");
  throw InputError(fmt::format(
      "{} is in use by another oobleck process ({}, holding the lock {}): wait for it to end, or write somewhere else",
      what, who, lock_file.string()));
}

}  // namespace

ExclusiveLock::ExclusiveLock(const fs::path& lock_file, const std::string& what) {
  fd_ = take_flock(lock_file, what, LOCK_EX);
  const std::string pid = std::to_string(::getpid()) + "\n";
  // The pid is for messages only: a failed write leaves the lock held and the pid unknown.
  [[maybe_unused]] const bool pid_written =
      ::ftruncate(fd_, 0) == 0 && ::pwrite(fd_, pid.data(), pid.size(), 0) == static_cast<ssize_t>(pid.size());
}

ExclusiveLock::~ExclusiveLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

// Shared holders write no pid: the file names the last exclusive holder, shown only to a refused shared one.
SharedLock::SharedLock(const fs::path& lock_file, const std::string& what) : fd_(take_flock(lock_file, what, LOCK_SH)) {}

SharedLock::~SharedLock() {
  if (fd_ >= 0) ::close(fd_);
}

// ---------------------------------------------------------------------------------------------

fs::path temporary_for(const fs::path& file) { return fs::path(file.string() + fmt::format(".tmp{}", ::getpid())); }

std::vector<fs::path> remove_stale_temporaries(const fs::path& file) {
  std::vector<fs::path> removed;
  const fs::path folder = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  const std::string prefix = file.filename().string() + ".tmp";
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    pid_t pid = 0;
    const char* digits = name.data() + prefix.size();
    const auto [end, error] = std::from_chars(digits, name.data() + name.size(), pid);
    if (error != std::errc{} || end != name.data() + name.size()) continue;  // not ours: <file>.tmp<pid> only
    if (std::error_code removing; fs::remove(entry.path(), removing)) removed.push_back(entry.path());
  }
  return removed;
}

namespace {

// "(N bytes needed, M bytes free on its file system[, file size limit L bytes])".
std::string space_report(const fs::path& file, std::size_t needed) {
  std::string s = fmt::format("{} bytes needed", needed);
  struct statvfs fs_info {};
  const fs::path folder = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  if (::statvfs(folder.c_str(), &fs_info) == 0)
    s += fmt::format(", {} bytes free on its file system",
                     static_cast<unsigned long long>(fs_info.f_bavail) * fs_info.f_frsize);
  struct rlimit limit {};
  if (::getrlimit(RLIMIT_FSIZE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
    s += fmt::format(", file size limit (ulimit -f) {} bytes", static_cast<unsigned long long>(limit.rlim_cur));
  return s;
}

// Writes all of `bytes` to fd and makes them durable; 0, or the errno of the first failure.
int write_durably(int fd, std::string_view bytes) {
  if (!bytes.empty()) {
    const int reserved = ::posix_fallocate(fd, 0, static_cast<off_t>(bytes.size()));
    if (reserved != 0 && reserved != EOPNOTSUPP && reserved != EINVAL)
      return reserved;  // no space: fail before writing
  }
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : EIO;
    done += static_cast<std::size_t>(n);
  }
  return ::fsync(fd) == 0 ? 0 : errno;
}

}  // namespace

void write_file_atomically(const fs::path& file, std::string_view bytes) {
  const fs::path tmp = temporary_for(file);
  const auto fail = [&](int error) {
    ::unlink(tmp.c_str());
    throw std::system_error(error, std::generic_category(),
                            fmt::format("cannot write {} ({}; {} is as it was)", file.string(),
                                        space_report(file, bytes.size()), file.string()));
  };
  // O_NOFOLLOW: a link put where the temporary goes must not redirect the write into another file.
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0) fail(errno);
  int error = write_durably(fd, bytes);
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) fail(error);
  if (::rename(tmp.c_str(), file.c_str()) != 0) fail(errno);  // atomic: readers see the old or the new file
  // Best effort: the rename itself survives a power cut once the folder is synced.
  const fs::path folder = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

}  // namespace oobleck
