// Snapshot files: each snapshot written once beside run.h5 and linked from it, so a save
// rewrites only the small run file; links are checked (folder, index, run) before use.
#include <sys/stat.h>

#include <filesystem>

#include <gtest/gtest.h>

#include "oobleck/io/hdf5.hpp"
#include "oobleck/io/run_record.hpp"
#include "oobleck/util/errors.hpp"
#include "run_file_corruption.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using oobleck::RunRecord;
using oobleck::Snapshot;

namespace {

Snapshot snapshot_at(double strain, unsigned seed) {
  Snapshot s;
  s.configuration = oobleck::testing::random_configuration(64, 0.3, seed);
  s.strain = s.configuration.strain = strain;
  s.time = strain;
  s.contacts.push_back({0, 1, 0.5, oobleck::Vec3(0.1, 0, 0), oobleck::Vec3(0, 0.01, 0), false});
  return s;
}

RunRecord record_with(int snapshots) {
  RunRecord r;
  r.case_toml = "# test";
  r.initial = snapshot_at(0, 1).configuration;
  for (int k = 0; k < snapshots; ++k) r.snapshots.push_back(snapshot_at(0.1 * k, 2 + k));
  return r;
}

struct FileStamp {
  ino_t inode;
  timespec modified;
};

FileStamp stamp(const fs::path& file) {
  struct stat st {};
  EXPECT_EQ(::stat(file.c_str(), &st), 0) << file;
  return {st.st_ino, st.st_mtim};
}

bool same(const FileStamp& a, const FileStamp& b) {
  return a.inode == b.inode && a.modified.tv_sec == b.modified.tv_sec && a.modified.tv_nsec == b.modified.tv_nsec;
}

void expect_same_snapshots(const RunRecord& read, const RunRecord& written) {
  ASSERT_EQ(read.snapshots.size(), written.snapshots.size());
  for (std::size_t k = 0; k < read.snapshots.size(); ++k) {
    EXPECT_EQ(read.snapshots[k].strain, written.snapshots[k].strain);
    EXPECT_EQ(read.snapshots[k].configuration.positions, written.snapshots[k].configuration.positions);
    ASSERT_EQ(read.snapshots[k].contacts.size(), 1u);
    EXPECT_EQ(read.snapshots[k].contacts[0].stretch, written.snapshots[k].contacts[0].stretch);
  }
}

}  // namespace

TEST(RunFiles, a_save_rewrites_only_the_run_file_and_new_snapshots) {
  const fs::path dir = oobleck::testing::temp_dir("snapshot_files");
  const fs::path file = dir / "run.h5";
  RunRecord r = record_with(1);
  oobleck::RunFileWriter writer(file);
  writer.save(r);
  const fs::path first = dir / "run_snapshots" / "0.h5";
  ASSERT_TRUE(fs::exists(first));
  const FileStamp first_stamp = stamp(first);
  const auto size_with_one = fs::file_size(file);
  for (int k = 1; k < 6; ++k) {
    r.snapshots.push_back(snapshot_at(0.1 * k, 2 + k));
    writer.save(r);
  }
  EXPECT_TRUE(same(stamp(first), first_stamp)) << "snapshot 0 was rewritten";
  // Five more snapshots of 64 particles (~3 KiB of positions each) add only their links.
  EXPECT_LT(fs::file_size(file), size_with_one + 2048);
  expect_same_snapshots(oobleck::read_run_file(file), r);

  // A restart from a checkpoint with 3 snapshots: its first save unlinks 3..5, then removes them.
  RunRecord resumed = oobleck::read_run_file(file);
  resumed.snapshots.resize(3);
  oobleck::RunFileWriter(file).save(resumed);
  EXPECT_FALSE(fs::exists(dir / "run_snapshots" / "3.h5"));
  EXPECT_FALSE(fs::exists(dir / "run_snapshots" / "5.h5"));
  expect_same_snapshots(oobleck::read_run_file(file), resumed);
}

TEST(RunFiles, a_run_file_moved_with_its_folder_still_reads_and_h5_links_resolve) {
  const fs::path dir = oobleck::testing::temp_dir("snapshot_files_moved");
  const RunRecord r = record_with(2);
  oobleck::write_run_file(dir / "a" / "run.h5", r);
  fs::rename(dir / "a", dir / "b");
  expect_same_snapshots(oobleck::read_run_file(dir / "b" / "run.h5"), r);
  // What h5py does: follow the link from run.h5.
  const oobleck::hdf5::File f = oobleck::hdf5::File::open_read_only(dir / "b" / "run.h5");
  EXPECT_DOUBLE_EQ(f.open_group("snapshots/1").read_attribute_double("strain"), 0.1);
}

TEST(RunFiles, a_missing_foreign_or_misplaced_snapshot_file_is_exit_2_naming_it) {
  const fs::path dir = oobleck::testing::temp_dir("snapshot_files_bad");
  const fs::path file = dir / "run.h5";
  const RunRecord r = record_with(2);
  oobleck::write_run_file(file, r);
  const fs::path one = dir / "run_snapshots" / "1.h5";

  fs::rename(one, dir / "kept.h5");
  oobleck::testing::expect_unreadable(file, {"'/snapshots/1'", "does not exist", "(in run_snapshots/1.h5)"});
  fs::rename(dir / "kept.h5", one);

  // Another run's snapshot 1 in its place.
  RunRecord other = record_with(2);
  oobleck::write_run_file(dir / "other" / "run.h5", other);
  fs::copy_file(dir / "other" / "run_snapshots" / "1.h5", one, fs::copy_options::overwrite_existing);
  oobleck::testing::expect_unreadable(file, {"run_snapshots/1.h5", "belongs to another run"});
  oobleck::write_run_file(file, r);

  // Snapshot 0's file linked as snapshot 1.
  fs::copy_file(dir / "run_snapshots" / "0.h5", one, fs::copy_options::overwrite_existing);
  oobleck::testing::expect_unreadable(file, {"holds snapshot 0", "as snapshot 1"});
  oobleck::write_run_file(file, r);

  // A link that leaves the folder beside the run file.
  for (const char* target : {"../run_snapshots/1.h5", "/etc/1.h5", "run_snapshots/0.h5", "1.h5"}) {
    {
      oobleck::hdf5::File f = oobleck::hdf5::File::open_read_write(file);
      oobleck::hdf5::Group snaps = f.open_group("snapshots");
      snaps.link_external("1", target, "/snapshot");
    }
    oobleck::testing::expect_unreadable(file, {"'/snapshots/1'", "links to", target});
  }
}

TEST(RunFiles, files_with_snapshots_inline_still_read) {
  const fs::path dir = oobleck::testing::temp_dir("snapshot_files_inline");
  const fs::path file = dir / "run.h5";
  const RunRecord r = record_with(1);
  oobleck::write_run_file(file, r);
  {
    // The layout before snapshot files: the group itself under /snapshots/0, no run_id.
    oobleck::hdf5::File f = oobleck::hdf5::File::open_read_write(file);
    const oobleck::hdf5::File s = oobleck::hdf5::File::open_read_only(dir / "run_snapshots" / "0.h5");
    ASSERT_GE(H5Ldelete(f.id(), "/snapshots/0", H5P_DEFAULT), 0);
    ASSERT_GE(H5Ocopy(s.id(), "snapshot", f.id(), "/snapshots/0", H5P_DEFAULT, H5P_DEFAULT), 0);
    ASSERT_GE(H5Adelete(f.id(), "run_id"), 0);
  }
  fs::remove_all(dir / "run_snapshots");
  expect_same_snapshots(oobleck::read_run_file(file), r);
}
