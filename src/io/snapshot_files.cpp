#include "snapshot_files.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <charconv>
#include <string_view>
#include <system_error>

#include "oobleck/io/input_file.hpp"
#include "oobleck/io/run_record.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

namespace fs = std::filesystem;

namespace {

// Why `folder` is not the run's own snapshot folder (a link would lead the writes and deletes into
// another run's files), or "" when it is one or does not exist yet.
std::string snapshot_folder_problem(const fs::path& folder) {
  struct stat st {};
  if (::lstat(folder.c_str(), &st) != 0) return "";
  if (S_ISLNK(st.st_mode))
    return "is a symbolic link: snapshot files are written, deleted and read only in the run's own folder "
           "(accepted: a folder, or none)";
  if (!S_ISDIR(st.st_mode)) return "is not a folder (accepted: a folder, or none)";
  return "";
}

}  // namespace

void require_own_snapshot_folder(const fs::path& run_file) {
  const fs::path folder = snapshot_folder(run_file);
  if (const std::string problem = snapshot_folder_problem(folder); !problem.empty())
    throw InputError(folder, 0, "the run's snapshot folder " + problem);
}

std::string snapshot_link(const fs::path& run_file, std::size_t k) {
  return snapshot_folder(run_file).filename().string() + "/" + std::to_string(k) + ".h5";
}

bool is_snapshot_link(const std::string& target, std::size_t k) {
  const std::size_t slash = target.find('/');
  if (slash == std::string::npos || slash == 0 || target.find('/', slash + 1) != std::string::npos) return false;
  const std::string folder = target.substr(0, slash);
  return folder != "." && folder != ".." && target.substr(slash + 1) == std::to_string(k) + ".h5";
}

hdf5::File new_snapshot_file(const fs::path& run_file, std::size_t k) {
  require_own_snapshot_folder(run_file);
  const fs::path folder = snapshot_folder(run_file);
  if (std::error_code ec; !fs::create_directories(folder, ec) && ec)
    throw hdf5::Error(folder, "/", "cannot create the snapshot folder: " + ec.message());
  return hdf5::File::create_in_memory(run_file.parent_path() / snapshot_link(run_file, k));
}

void save_snapshot_file(const fs::path& run_file, hdf5::File& file) {
  require_own_snapshot_folder(run_file);  // again, just before the write: it may have changed meanwhile
  file.save_atomically();
}

void remove_unlinked_snapshot_files(const fs::path& run_file, std::size_t count) {
  const fs::path folder = snapshot_folder(run_file);
  if (!snapshot_folder_problem(folder).empty()) return;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    std::size_t k = 0;
    const auto [end, error] = std::from_chars(name.data(), name.data() + name.size(), k);
    const std::string_view rest(end, static_cast<std::size_t>(name.data() + name.size() - end));
    const bool temporary = rest.size() > 7 && rest.substr(0, 7) == ".h5.tmp";
    if (error == std::errc{} && ((rest == ".h5" && k >= count) || temporary) && entry.is_regular_file(ec) &&
        !entry.is_symlink(ec))
      fs::remove(entry.path(), ec);
  }
}

hdf5::File open_snapshot_file(const fs::path& run_file, const std::string& target) {
  const fs::path file = run_file.parent_path() / target;
  if (const std::string problem = snapshot_folder_problem(file.parent_path()); !problem.empty())
    throw hdf5::Error(file, "/", "its folder " + problem);
  if (const auto problem = unreadable_file_problem(file, "a snapshot file", std::numeric_limits<std::uintmax_t>::max(),
                                                   FileLinks::refuse))
    throw hdf5::Error(file, "/", *problem);
  hdf5::File f = hdf5::File::open_read_only(file);
  if (const auto links = f.external_links(); !links.empty())
    throw hdf5::Error(file, "/" + links.front(),
                      "is an external link to another file (a snapshot file holds its particles itself)");
  return f;
}

}  // namespace oobleck
