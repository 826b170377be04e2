// A run.h5 that disagrees with itself is an input error naming the dataset, never a crash,
// a loop or garbage: each test writes a real run file, edits one length, range or
// cross-reference with the HDF5 wrapper, and reads it (and runs info, export, restart on it).
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <limits>
#include <vector>

#include "oobleck/io/hdf5.hpp"
#include "run_file_corruption.hpp"

namespace fs = std::filesystem;
using oobleck::Vec3;
using oobleck::testing::expect_unreadable;

namespace {

class RunFileValidation : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = oobleck::testing::temp_dir("run_file_validation");
    file_ = oobleck::testing::write_tiny_run(dir_);
    original_ = oobleck::read_run_file(file_);
    ASSERT_TRUE(original_.checkpoint);
    ASSERT_GT(original_.checkpoint->history.pairs(), 2u) << "the tiny run should end with touching pairs";
    ASSERT_GT(original_.snapshots.back().contacts.size(), 2u);
  }
  oobleck::hdf5::File edit() { return oobleck::hdf5::File::open_read_write(file_); }
  // info, export and restart all refuse the file with exit 2.
  void expect_every_command_refuses() {
    EXPECT_EQ(oobleck::testing::run_binary({"info", file_.string()}), 2);
    EXPECT_EQ(oobleck::testing::run_binary({"export", file_.string(), "--out", (dir_ / "export").string()}), 2);
    EXPECT_EQ(oobleck::testing::run_binary({"restart", file_.string(), "--strain", "0.03"}), 2);
  }
  std::size_t n() const { return original_.initial.size(); }
  // The run folder as written (run.h5 and its snapshot files), to edit one thing at a time.
  fs::path keep_pristine() const {
    const fs::path copy = dir_ / "pristine";
    fs::copy(file_.parent_path(), copy, fs::copy_options::recursive);
    return copy;
  }
  void restore_pristine(const fs::path& copy) const {
    fs::copy(copy, file_.parent_path(), fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  }

  fs::path dir_, file_;
  oobleck::RunRecord original_;
};

TEST_F(RunFileValidation, a_run_folder_reads_as_its_run_file_and_a_folder_without_one_is_refused) {
  const oobleck::RunRecord from_folder = oobleck::read_run_file(file_.parent_path());
  EXPECT_EQ(from_folder.status, original_.status);
  EXPECT_EQ(from_folder.series.rows(), original_.series.rows());
  EXPECT_EQ(oobleck::testing::run_binary({"info", file_.parent_path().string()}), 0);
  const fs::path empty = dir_ / "not_a_run";
  fs::create_directories(empty);
  expect_unreadable(empty, {"run.h5", "not a run's output"});
  EXPECT_EQ(oobleck::testing::run_binary({"info", empty.string()}), 2);
}

TEST_F(RunFileValidation, history_shorter_than_its_pair_ids_names_the_dataset) {
  {
    auto g = edit().open_group("checkpoint");
    std::vector<double> history = g.read_doubles("history");
    history.resize(history.size() / 2);
    g.write("history", history);
  }
  expect_unreadable(file_, {"/checkpoint/history", "history_size"});
  expect_every_command_refuses();
}

TEST_F(RunFileValidation, legacy_stretches_shorter_than_their_pair_ids_names_the_dataset) {
  {
    auto g = edit().open_group("checkpoint");
    ASSERT_GE(H5Adelete(g.id(), "history_size"), 0);
    std::vector<std::int64_t> ids = g.read_int64s("history_pair_ids");
    g.write("stretch_pair_ids", ids);
    g.write("stretches", std::vector<Vec3>(ids.size() - 1, Vec3(0, 0, 0)));
  }
  expect_unreadable(file_, {"/checkpoint/stretches", "stretch_pair_ids"});
  expect_every_command_refuses();
}

TEST_F(RunFileValidation, pair_id_outside_the_particles_names_the_dataset) {
  {
    auto g = edit().open_group("checkpoint");
    std::vector<std::int64_t> ids = g.read_int64s("history_pair_ids");
    ids.back() = static_cast<std::int64_t>(n() * n());
    g.write("history_pair_ids", ids);
  }
  expect_unreadable(file_, {"/checkpoint/history_pair_ids", "entry"});
}

TEST_F(RunFileValidation, modes_shorter_than_their_pair_ids_names_the_dataset) {
  {
    auto g = edit().open_group("checkpoint");
    g.write("mode_pair_ids", std::vector<std::int64_t>{1, 2, 3});
    g.write("modes", std::vector<std::int32_t>{2});
  }
  expect_unreadable(file_, {"/checkpoint/modes", "mode_pair_ids"});
  expect_every_command_refuses();
}

TEST_F(RunFileValidation, contact_arrays_shorter_than_the_contact_list_name_the_dataset) {
  {
    auto g = edit().open_group("snapshots/2/contacts");
    std::vector<double> fn = g.read_doubles("normal_force");
    fn.pop_back();
    g.write("normal_force", fn);
  }
  expect_unreadable(file_, {"/snapshots/2/contacts/normal_force"});
  expect_every_command_refuses();
}

TEST_F(RunFileValidation, contact_naming_a_missing_particle_names_the_dataset) {
  {
    auto g = edit().open_group("snapshots/1/contacts");
    std::vector<std::int32_t> j = g.read_int32s("j");
    j.front() = static_cast<std::int32_t>(n());
    g.write("j", j);
  }
  expect_unreadable(file_, {"/snapshots/1/contacts", "contact 0"});
}

TEST_F(RunFileValidation, next_checkpoint_negative_or_far_off_is_refused) {
  for (const std::int64_t k : {std::int64_t{-1}, std::int64_t{-4000000000000}, std::int64_t{4000000000000}}) {
    edit().open_group("checkpoint").write_attribute("next_checkpoint", k);
    expect_unreadable(file_, {"/checkpoint", "next_checkpoint"});
  }
  EXPECT_EQ(oobleck::testing::run_binary({"restart", file_.string(), "--strain", "0.03"}), 2);
  // In range but not the event after the checkpoint's strain: restart refuses it (the intervals
  // are the case's, known once it is parsed), and would otherwise skip every checkpoint.
  edit().open_group("checkpoint").write_attribute("next_checkpoint", std::int64_t{1000});
  const oobleck::RunRecord r = oobleck::read_run_file(file_);
  oobleck::RunParameters run;
  run.checkpoint_interval = 0.01, run.output_interval = 0.005, run.snapshot_interval = 0.01;  // tiny.toml's
  EXPECT_THROW(oobleck::check_checkpoint_events(file_, r, run), oobleck::InputError);
  EXPECT_NO_THROW(oobleck::check_checkpoint_events(file_, original_, run));
  EXPECT_EQ(oobleck::testing::run_binary({"restart", file_.string(), "--strain", "0.03"}), 2);
}

TEST_F(RunFileValidation, checkpoint_rows_beyond_the_series_are_refused) {
  edit().open_group("checkpoint").write_attribute("rows", static_cast<std::int64_t>(original_.series.rows() + 1));
  expect_unreadable(file_, {"/checkpoint", "'rows'"});
}

TEST_F(RunFileValidation, non_finite_values_where_finite_ones_are_required_are_refused) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const fs::path pristine = keep_pristine();
  auto restore = [&] { restore_pristine(pristine); };

  edit().open_group("checkpoint").write_attribute("strain", nan);
  expect_unreadable(file_, {"/checkpoint", "'strain'", "finite"});
  restore();
  edit().write_attribute("end_strain", inf);
  expect_unreadable(file_, {"end_strain", "finite"});
  restore();
  {
    auto g = edit().open_group("checkpoint");
    std::vector<double> history = g.read_doubles("history");
    history[1] = inf;
    g.write("history", history);
  }
  expect_unreadable(file_, {"/checkpoint/history", "entry 1"});
  restore();
  {
    auto g = edit().open_group("snapshots/2/contacts");
    std::vector<Vec3> ft = g.read_vec3s("tangential_force");
    ft[0] = Vec3(nan, 0, 0);
    g.write("tangential_force", ft);
  }
  expect_unreadable(file_, {"/snapshots/2/contacts/tangential_force", "row 0"});
  restore();
  {
    auto g = edit().open_group("checkpoint");
    std::vector<Vec3> x = g.read_vec3s("positions");
    x[3] = Vec3(0, inf, 0);
    g.write("positions", x);
  }
  expect_unreadable(file_, {"/checkpoint", "particle 3"});
}

TEST_F(RunFileValidation, sizes_that_disagree_with_n_are_refused) {
  const fs::path pristine = keep_pristine();
  {
    auto g = edit().open_group("checkpoint");
    std::vector<Vec3> x = g.read_vec3s("positions");
    std::vector<double> a = g.read_doubles("radii");
    x.pop_back(), a.pop_back();
    g.write("positions", x);
    g.write("radii", a);
  }
  expect_unreadable(file_, {"/checkpoint/positions", "particles"});
  expect_every_command_refuses();
  restore_pristine(pristine);
  {
    auto ts = edit().open_group("timeseries");
    std::vector<double> v = ts.read_doubles("viscosity");
    v.pop_back();
    ts.write("viscosity", v);
  }
  expect_unreadable(file_, {"/timeseries/viscosity", "strain column"});
}

TEST_F(RunFileValidation, a_snapshot_group_not_named_by_its_index_is_refused) {
  {
    auto f = edit();
    ASSERT_GE(H5Lmove(f.id(), "snapshots/1", f.id(), "snapshots/one", H5P_DEFAULT, H5P_DEFAULT), 0);
  }
  expect_unreadable(file_, {"/snapshots/one"});
}

}  // namespace

TEST_F(RunFileValidation, per_particle_motion_of_the_wrong_length_or_half_missing_names_the_dataset) {
  ASSERT_EQ(original_.snapshots[1].velocities.size(), n()) << "snapshots record the particle velocities";
  ASSERT_EQ(original_.snapshots[1].particle_stress.size(), n());
  {
    auto g = edit().open_group("snapshots/1");
    std::vector<Vec3> v = g.read_vec3s("velocities");
    v.pop_back();
    g.write("velocities", v);
  }
  expect_unreadable(file_, {"/snapshots/1/velocities", "particle count"});
  expect_every_command_refuses();
  {
    auto g = edit().open_group("snapshots/1");
    g.write("velocities", original_.snapshots[1].velocities);
    std::vector<double> s = g.read_doubles("particle_stress");
    s.resize(s.size() - 3);
    g.write("particle_stress", s);
  }
  expect_unreadable(file_, {"/snapshots/1/particle_stress", "9 × the particle count"});
  {
    auto g = edit().open_group("snapshots/1");
    ASSERT_GE(H5Ldelete(g.id(), "velocities", H5P_DEFAULT), 0);  // the others stay: half a record
  }
  expect_unreadable(file_, {"/snapshots/1/velocities", "missing"});
}

TEST_F(RunFileValidation, snapshots_without_per_particle_motion_read_as_older_files_wrote_them) {
  {
    auto f = edit();
    for (std::size_t k = 0; k < original_.snapshots.size(); ++k) {
      auto g = f.open_group("snapshots/" + std::to_string(k));
      for (const char* name : {"velocities", "angular_velocities", "particle_stress"})
        ASSERT_GE(H5Ldelete(g.id(), name, H5P_DEFAULT), 0);
    }
  }
  const oobleck::RunRecord r = oobleck::read_run_file(file_);
  ASSERT_EQ(r.snapshots.size(), original_.snapshots.size());
  EXPECT_TRUE(r.snapshots[1].velocities.empty() && r.snapshots[1].particle_stress.empty());
  EXPECT_EQ(r.snapshots[1].configuration.positions, original_.snapshots[1].configuration.positions);
  EXPECT_EQ(oobleck::testing::run_binary({"export", file_.string(), "--format", "all", "--out",
                                          (dir_ / "export").string()}),
            0);
}
