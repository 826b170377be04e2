// The snapshot files beside a run file (run_snapshots/<k>.h5): their names, and the checks that
// keep every write, delete and read inside the run's own folder. Not their contents (run_record.cpp).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

#include "oobleck/io/hdf5.hpp"

namespace oobleck {

// "<stem>_snapshots/<k>.h5": how run.h5 links snapshot k, relative to its own folder.
std::string snapshot_link(const std::filesystem::path& run_file, std::size_t k);

// Whether `target` is "<folder>/<k>.h5", one folder beside the run file (no absolute path, no
// "..": a crafted link must not reach elsewhere).
bool is_snapshot_link(const std::string& target, std::size_t k);

// A new, empty snapshot file k in memory, its folder made if missing (refused, an InputError, if
// that is a symbolic link or not a folder); hdf5::File::save_atomically() of it, after
// save_snapshot_file checks the folder again, writes it.
hdf5::File new_snapshot_file(const std::filesystem::path& run_file, std::size_t k);
void save_snapshot_file(const std::filesystem::path& run_file, hdf5::File& file);

// After a run's first save: files <k>.h5 with k ≥ count are no run's (an earlier run in this
// folder, or snapshots after the checkpoint a restart resumed from), nor are <k>.h5.tmp<pid>.
// Only regular files are removed, and nothing when the folder is a link.
void remove_unlinked_snapshot_files(const std::filesystem::path& run_file, std::size_t count);

// Snapshot file `target` (is_snapshot_link) beside the run file, opened for reading: an Error
// naming it unless its folder is a folder (not a link), it is a regular file (not a link, FIFO or
// device) and it holds no external link (which would show another file's particles).
hdf5::File open_snapshot_file(const std::filesystem::path& run_file, const std::string& target);

}  // namespace oobleck
