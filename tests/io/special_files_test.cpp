// Readers meet files that are not what they should be: a FIFO, a device, a folder or a huge
// sparse file as a case, base, grid, run or snapshot file is exit 2 at once (never a hang, never
// read into memory); a snapshot file that links another file (HDF5 external link) or a snapshot
// folder or file that is a symbolic link is refused. Each load runs in a child process with a
// time and memory limit, so a reader that would hang or fill memory fails the test instead.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>

#include "app/app_test_cases.hpp"
#include "bounded_outcome.hpp"
#include "oobleck/io/case_file.hpp"
#include "oobleck/io/hdf5.hpp"
#include "oobleck/io/run_record.hpp"
#include "oobleck/sweep/sweep.hpp"
#include "oobleck/util/errors.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace oobleck;

namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// One of four kinds of file that are no case, grid, run or snapshot file at `file`: a FIFO, a link to
// /dev/zero, a folder, or 64 GiB of holes (no block written: they read as zeros).
enum class Special { fifo, zero, folder, sparse };
constexpr Special kSpecials[] = {Special::fifo, Special::zero, Special::folder, Special::sparse};

void make_special(const fs::path& file, Special kind) {
  if (kind == Special::fifo) {
    EXPECT_EQ(::mkfifo(file.c_str(), 0600), 0);
  }
  if (kind == Special::zero) fs::create_symlink("/dev/zero", file);
  if (kind == Special::folder) fs::create_directories(file);
  if (kind == Special::sparse) {
    const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    EXPECT_EQ(::ftruncate(fd, off_t{64} << 30), 0);
    ::close(fd);
  }
}

std::string special_name(Special kind) {
  return kind == Special::fifo     ? "fifo"
         : kind == Special::zero   ? "zero"
         : kind == Special::folder ? "folder"
                                   : "sparse";
}

// A short run of the smooth case with snapshots at strain 0, 0.01 and 0.02, written through the binary.
fs::path short_run(const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path case_file = oobleck::testing::write_smooth_case(dir);
  const fs::path out = dir / "run";
  EXPECT_EQ(oobleck::testing::run_binary({"run", case_file.string(), "--out", out.string(), "--quiet", "--set",
                                          "run.strain=0.02", "--set", "run.snapshot_interval=0.01"}),
            0);
  EXPECT_TRUE(fs::exists(out / "run_snapshots" / "1.h5"));
  return out;
}

// A copy of a run folder (run.h5 and its snapshot files).
fs::path copy_run(const fs::path& run, const fs::path& to) {
  fs::copy(run, to, fs::copy_options::recursive);
  fs::remove(to / ".run.h5.lock");
  return to;
}

}  // namespace

TEST(SpecialFiles, a_fifo_device_folder_or_huge_file_as_case_base_or_grid_is_exit_2_at_once) {
  const fs::path dir = oobleck::testing::temp_dir("special_case_files");
  for (const Special kind : kSpecials) {
    const fs::path file = dir / (special_name(kind) + ".toml");
    make_special(file, kind);
    const std::string name = file.filename().string();
    const std::string direct = oobleck::testing::bounded_outcome([&] { load_case(file); });
    EXPECT_TRUE(contains(direct, "input error: " + file.string() + ": ")) << name << ": " << direct;
    const std::string grid = oobleck::testing::bounded_outcome([&] { load_grid(file); });
    EXPECT_TRUE(contains(grid, "input error: " + file.string() + ": ")) << name << ": " << grid;
    // As a base: refused at the line that names it.
    const fs::path with_base = dir / ("on_" + name);
    std::ofstream(with_base) << "# a case\nbase = \"" << name << "\"\n";
    const std::string base = oobleck::testing::bounded_outcome([&] { load_case(with_base); });
    EXPECT_TRUE(contains(base, "input error: " + with_base.string() + ":2: base = ")) << name << ": " << base;
    const fs::path grid_on_base = dir / ("grid_on_" + name);
    std::ofstream(grid_on_base) << "base = \"" << name << "\"\n[grid]\n\"flow.shear_rate\" = [1]\n";
    const std::string grid_base = oobleck::testing::bounded_outcome([&] { load_grid(grid_on_base); });
    EXPECT_TRUE(contains(grid_base, "input error: " + grid_on_base.string() + ":1: base = "))
        << name << ": " << grid_base;
  }
  // What each is called: the FIFO and the device "not a regular file", the sparse file its size against the cap.
  const std::string fifo = oobleck::testing::bounded_outcome([&] { load_case(dir / "fifo.toml"); });
  EXPECT_TRUE(contains(fifo, "is not a regular file (a FIFO), not the case file")) << fifo;
  const std::string sparse = oobleck::testing::bounded_outcome([&] { load_case(dir / "sparse.toml"); });
  EXPECT_TRUE(contains(sparse, "holds 68719476736 bytes, more than the case file may (16777216 bytes)")) << sparse;
}

TEST(SpecialFiles, a_run_or_snapshot_file_that_is_a_fifo_or_device_is_exit_2_at_once) {
  const fs::path dir = oobleck::testing::temp_dir("special_run_files");
  const fs::path run = short_run(dir / "a");
  for (const Special kind : kSpecials) {
    const std::string name = special_name(kind);
    const fs::path special = dir / (name + ".h5");
    make_special(special, kind);
    const std::string as_run = oobleck::testing::bounded_outcome([&] { read_run_file(special); });
    EXPECT_TRUE(contains(as_run, "input error: " + special.string())) << name << ": " << as_run;
    // The same kind of file where a snapshot file should be (snapshot 0 of a copy of the run).
    const fs::path copy = copy_run(run, dir / ("copy_" + name));
    fs::remove(copy / "run_snapshots" / "0.h5");
    make_special(copy / "run_snapshots" / "0.h5", kind);
    const std::string as_snapshot = oobleck::testing::bounded_outcome([&] { read_run_file(copy / "run.h5"); });
    EXPECT_TRUE(contains(as_snapshot, "input error: " + (copy / "run.h5").string() +
                                          ": unreadable run file: "
                                          "'/snapshots/0': "))
        << name << ": " << as_snapshot;
  }
}

TEST(SpecialFiles, a_snapshot_file_with_an_external_link_or_a_linked_snapshot_folder_is_refused) {
  const fs::path dir = oobleck::testing::temp_dir("snapshot_links");
  const fs::path run = short_run(dir / "a");
  // Snapshot 0's group /snapshot made an external link to snapshot 1's: the reader would show strain 0.02's particles.
  const fs::path linked = copy_run(run, dir / "linked");
  {
    hdf5::File f = hdf5::File::open_read_write(linked / "run_snapshots" / "0.h5");
    f.link_external("snapshot", (run / "run_snapshots" / "1.h5").string(), "/snapshot");
  }
  const std::string e = oobleck::testing::bounded_outcome([&] { read_run_file(linked / "run.h5"); });
  EXPECT_TRUE(contains(e, "'/snapshots/0': is an external link to another file")) << e;
  // The same in the run file itself, for /initial.
  const fs::path initial = copy_run(run, dir / "initial");
  {
    hdf5::File f = hdf5::File::open_read_write(initial / "run.h5");
    f.link_external("initial", (run / "run_snapshots" / "1.h5").string(), "/snapshot");
  }
  const std::string i = oobleck::testing::bounded_outcome([&] { read_run_file(initial / "run.h5"); });
  EXPECT_TRUE(contains(i, "'/initial': is an external link to another file")) << i;
  // A snapshot folder that is a link (to the run's own files, here) is refused when read, and a run
  // file is not written through it.
  const fs::path through = dir / "through";
  fs::create_directories(through);
  fs::copy_file(run / "run.h5", through / "run.h5");
  fs::create_directory_symlink(run / "run_snapshots", through / "run_snapshots");
  const std::string l = oobleck::testing::bounded_outcome([&] { read_run_file(through / "run.h5"); });
  EXPECT_TRUE(contains(l, "its folder is a symbolic link")) << l;
  const RunRecord record = read_run_file(run / "run.h5");
  const std::string w = oobleck::testing::bounded_outcome([&] { write_run_file(through / "run.h5", record); });
  EXPECT_TRUE(contains(w, "run_snapshots: the run's snapshot folder is a symbolic link")) << w;
}

// Found by the hostile pass: a run folder whose run_snapshots linked another run's wrote its
// snapshots there, then deleted that run's "unlinked" files; the other run could not be read.
TEST(SpecialFiles, a_run_or_restart_into_a_linked_snapshot_folder_is_exit_2_and_the_other_run_is_untouched) {
  const fs::path dir = oobleck::testing::temp_dir("snapshot_folder_link");
  const fs::path other = short_run(dir / "a");
  const std::string before = oobleck::testing::read_text(other / "run_snapshots" / "0.h5");
  const auto count = [&] {
    return std::distance(fs::directory_iterator(other / "run_snapshots"), fs::directory_iterator());
  };
  const auto files = count();
  const fs::path b = dir / "b";
  fs::create_directories(b);
  fs::create_directory_symlink(other / "run_snapshots", b / "run_snapshots");
  EXPECT_EQ(oobleck::testing::run_binary({"run", (dir / "a" / "smooth.toml").string(), "--out", b.string(), "--quiet",
                                          "--set", "run.strain=0.03", "--set", "run.snapshot_interval=0.005"}),
            2);
  EXPECT_FALSE(fs::exists(b / "run.h5"));
  fs::copy_file(other / "run.h5", b / "run.h5", fs::copy_options::overwrite_existing);
  EXPECT_EQ(oobleck::testing::run_binary({"restart", (b / "run.h5").string(), "--strain", "0.03", "--quiet"}), 2);
  EXPECT_TRUE(oobleck::testing::read_text(other / "run_snapshots" / "0.h5") == before);  // not overwritten
  EXPECT_EQ(count(), files);  // none written there by b, none deleted
  EXPECT_EQ(read_run_file(other / "run.h5").snapshots.size(), static_cast<std::size_t>(files));  // still whole
}
