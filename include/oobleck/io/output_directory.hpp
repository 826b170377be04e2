// Safe use of output folders: which user strings may become folder names, one writer per run
// file (an flock'ed lock file), temporaries a killed writer left, and all-or-nothing writes.
// Not a file format (io/run_record.hpp, io/hdf5.hpp) and not where a run goes (cli/commands.hpp).
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace oobleck {

// What a user string that becomes one folder name (case `name`, sweep `name`, [labels],
// variant names, the folder a grid point gets) must look like.
inline constexpr std::string_view kFolderNameRule =
    "1 to 255 bytes of A-Z a-z 0-9 _ . + - and non-ASCII UTF-8 characters (γ), the first not . + -";

// Why `value` of `key` cannot be a folder name, as one message naming both and kFolderNameRule
// ("name = \"../x\" is not a safe folder name (accepted: ...)"); nullopt when it can.
std::optional<std::string> unsafe_folder_name(std::string_view key, std::string_view value);

// Whether value[k] starts a C1 control character in UTF-8 (U+0080-U+009F: bytes C2 80..9F),
// which terminals act on as on the C0 ones.
inline bool c1_control_at(std::string_view value, std::size_t k) {
  return static_cast<unsigned char>(value[k]) == 0xC2 && k + 1 < value.size() &&
         static_cast<unsigned char>(value[k + 1]) < 0xA0;
}

// `value` as the inside of a TOML basic string (" and \ escaped, control characters as \uXXXX),
// so a message that quotes a user string stays one line and shows what the string holds.
std::string visible_text(std::string_view value);

// An exclusive flock on a lock file, taken at construction and held until destruction. The
// file is opened O_CLOEXEC (worker processes do not inherit it), holds the holder's pid, and is
// never removed (removing it would let two processes lock two different files). A second
// holder is refused with an InputError naming `what`, the lock file and the holder's pid.
class ExclusiveLock {
 public:
  ExclusiveLock(const std::filesystem::path& lock_file, const std::string& what);
  ~ExclusiveLock();
  ExclusiveLock(const ExclusiveLock&) = delete;
  ExclusiveLock& operator=(const ExclusiveLock&) = delete;

 private:
  int fd_ = -1;
};

// A shared flock on the same kind of lock file: any number of holders at once, refused (an
// InputError naming `what` and the lock file) while an ExclusiveLock holds it, and holding an
// ExclusiveLock off. Slurm array tasks of one sweep share its root this way.
class SharedLock {
 public:
  SharedLock(const std::filesystem::path& lock_file, const std::string& what);
  ~SharedLock();
  SharedLock(const SharedLock&) = delete;
  SharedLock& operator=(const SharedLock&) = delete;

 private:
  int fd_ = -1;
};

// The lock file of a run file: <folder>/.<file name>.lock (out/x/.run.h5.lock).
std::filesystem::path run_lock_file(const std::filesystem::path& run_file);
// The lock a sweep task holds on a run folder from planning the run to its end, so two tasks
// (two submissions of one grid) never run one point at once: <folder>/.oobleck-task.lock.
std::filesystem::path run_folder_lock_file(const std::filesystem::path& run_folder);
// The pid written into a lock file by its last holder (nullopt: none readable).
std::optional<pid_t> lock_holder(const std::filesystem::path& lock_file);

// Where this process writes a new version of `file` before renaming it: <file>.tmp<pid>.
std::filesystem::path temporary_for(const std::filesystem::path& file);
// Removes every <file>.tmp<pid> (left by a writer killed between writing and renaming it).
// Call with the file's lock held: every writer of the file holds it, so no other process can
// still be writing one of them, whatever its pid. Returns those removed.
std::vector<std::filesystem::path> remove_stale_temporaries(const std::filesystem::path& file);

// Writes `bytes` to `file` all or nothing: temporary_for(file), space reserved first
// (posix_fallocate), written, fsync'ed, renamed over `file`. On failure (disk full, size limit,
// I/O error) the temporary is removed, `file` is as it was, and std::system_error is thrown
// whose what() names the file, the reason, and the bytes needed against the bytes free.
void write_file_atomically(const std::filesystem::path& file, std::string_view bytes);

}  // namespace oobleck
