// The writer never stores what its own reader refuses (issue 27, item 3): a provenance text
// longer than the limit, a run folder whose path is not UTF-8, a snapshot position far outside
// the box. Each is stored so that it reads back, or refused before anything is written.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "app/app_test_cases.hpp"
#include "oobleck/io/case_file.hpp"
#include "oobleck/io/hdf5.hpp"
#include "oobleck/io/provenance.hpp"
#include "oobleck/io/run_record.hpp"
#include "oobleck/util/errors.hpp"
#include "test_support.hpp"

using namespace oobleck;
namespace fs = std::filesystem;
using oobleck::testing::run_binary;

namespace {

std::vector<std::string> run_args(const fs::path& dir, const fs::path& out) {
  return {"run", (dir / "smooth.toml").string(), "--quiet", "--out", out.string(), "--set", "run.strain=0.02"};
}

// info (text and --json), export and restart of the run file all succeed.
void expect_every_reader_accepts(const fs::path& run_file) {
  EXPECT_EQ(run_binary({"info", run_file.string()}), 0);
  EXPECT_EQ(run_binary({"info", "--json", run_file.string()}), 0);
  EXPECT_EQ(run_binary({"export", run_file.string()}), 0);
  EXPECT_EQ(run_binary({"restart", run_file.string(), "--strain", "0.03", "--quiet"}), 0);
}

}  // namespace

// Found on main: 73 000 characters of --set ran (exit 0), then info, export and restart exited 2:
// the stored command was longer than read_provenance's 65 536.
TEST(StoredTextRoundTrip, a_command_line_longer_than_the_provenance_limit_is_stored_shortened_and_reads) {
  const fs::path dir = oobleck::testing::temp_dir("round_trip_long_command");
  oobleck::testing::write_smooth_case(dir);
  std::vector<std::string> args = run_args(dir, dir / "out");
  for (int k = 0; k < 5000; ++k) args.insert(args.end(), {"--set", "contact.mu=" + std::to_string(k % 10) + ".0"});
  ASSERT_EQ(run_binary(args), 0);
  const RunRecord r = read_run_file(dir / "out" / "run.h5");
  ASSERT_TRUE(r.provenance);
  const std::string& command = r.provenance->first().command;
  EXPECT_LE(command.size(), kMaxProvenanceText);
  EXPECT_NE(command.find("more bytes not stored]"), std::string::npos) << command.substr(command.size() - 80);
  expect_every_reader_accepts(dir / "out" / "run.h5");
  // The limit is one for both sides: the shortened text is what the reader accepts, unchanged.
  const std::string long_text(3 * kMaxProvenanceText, 'x');
  EXPECT_EQ(storable_provenance_text(long_text).size(), kMaxProvenanceText);
  EXPECT_EQ(storable_provenance_text(storable_provenance_text(long_text)), storable_provenance_text(long_text));
  std::string e;  // never cut inside a character: whole "é"s before the note
  for (std::size_t k = 0; k < kMaxProvenanceText; ++k) e += "\xC3\xA9";
  const std::string kept = storable_provenance_text(e);
  EXPECT_EQ(kept.find("\xC3 "), std::string::npos);
}

// Found on main: a run in a folder whose name is not UTF-8 ran, but restart refused its own
// internal --set (exit 2) and info --json failed (exit 3). It is now refused before anything is
// written; folder names with quotes, spaces, backslashes and non-ASCII text round-trip.
TEST(StoredTextRoundTrip, every_run_folder_a_run_accepts_reads_back_and_a_non_utf8_one_is_refused) {
  const fs::path dir = oobleck::testing::temp_dir("round_trip_folders");
  oobleck::testing::write_smooth_case(dir);
  for (const std::string name : {"a b'c\"d$x\\e ", "\"quoted\"", "γ=1"}) {
    SCOPED_TRACE(name);
    const fs::path out = dir / name;
    ASSERT_EQ(run_binary(run_args(dir, out)), 0);
    expect_every_reader_accepts(out / "run.h5");
    EXPECT_EQ(read_run_file(out / "run.h5").status, "finished");
  }
  const fs::path latin1 = dir / "caf\xE9";
  EXPECT_EQ(run_binary(run_args(dir, latin1)), 2);
  EXPECT_FALSE(fs::exists(latin1));
  // A run folder renamed afterwards: info --json still prints (the bytes as U+FFFD), restart is exit 2.
  const fs::path good = dir / "good";
  ASSERT_EQ(run_binary(run_args(dir, good)), 0);
  fs::rename(good, latin1);
  EXPECT_EQ(run_binary({"info", "--json", (latin1 / "run.h5").string()}), 0);
  EXPECT_EQ(run_binary({"restart", (latin1 / "run.h5").string(), "--strain", "0.03", "--quiet"}), 2);
}

// Found on main: a snapshot position of 1e300 (finite) was exported as 0. Every run writes its
// configurations wrapped into the box; the reader now holds them to the starting limit (one box
// length outside [0, L)) and refuses the file (exit 2 naming the dataset).
TEST(StoredTextRoundTrip, a_snapshot_position_far_outside_the_box_is_refused_not_exported_as_zero) {
  const fs::path dir = oobleck::testing::temp_dir("round_trip_position");
  oobleck::testing::write_smooth_case(dir);
  const fs::path run_file = dir / "out" / "run.h5";
  ASSERT_EQ(run_binary(run_args(dir, dir / "out")), 0);
  for (const double x : {1e300, -20.0}) {
    {
      hdf5::File f = hdf5::File::open_read_write(run_file);
      hdf5::Group g = f.open_group("snapshots/0");
      std::vector<Vec3> positions = g.read_vec3s("positions");
      positions[1].x() = x;
      g.write("positions", positions);
    }
    try {
      read_run_file(run_file);
      ADD_FAILURE() << "read a position of " << x;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("/snapshots/0/positions"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("particle 1: position x ="), std::string::npos) << e.what();
    }
    EXPECT_EQ(run_binary({"export", run_file.string(), "--out", (dir / "export").string()}), 2);
  }
}

// Every path a run stores (the case's configuration, resolved to an absolute path, and the case
// file, in the stored case's text) reads back from folders whose names hold quotes, a backslash,
// a dollar sign, spaces, non-ASCII text and, for the inputs, a newline: info, export and restart
// accept the run, and its stored case names the same configuration. Found on main: a newline in
// the case file's folder ended the stored case's "# Resolved from" comment and restart exited 2
// (TOML syntax error); a case file in a non-UTF-8 folder ran and its restart exited 2 (invalid
// UTF-8): it is now refused at the configuration key.
TEST(StoredTextRoundTrip, every_stored_path_reads_back_from_folders_with_hostile_names) {
  const fs::path dir = oobleck::testing::temp_dir("round_trip_paths");
  const std::string hostile = "a b'c\"d$x\\e γ";
  const fs::path inputs = dir / ("in " + hostile + "\nname = \"evil\"");
  fs::create_directories(inputs / "cfg");
  oobleck::testing::write_smooth_case(inputs / "cfg");
  std::ofstream(inputs / ("base " + hostile + ".toml"))
      << "[system]\nconfiguration = " << toml_quoted("cfg/smooth.dat") << "\n[flow]\nshear_rate = 1.0\n";
  const std::string case_text = "name = \"paths\"\nbase = " + toml_quoted("base " + hostile + ".toml") +
                                "\n[integrator]\nmethod = \"bdf\"\nrtol = 1e-6\natol = 1e-9\n[run]\nstrain = 0.02\n"
                                "output_interval = 0.01\n";
  const fs::path case_file = inputs / ("case " + hostile + ".toml");
  std::ofstream(case_file) << case_text;
  const fs::path out = dir / ("out " + hostile);
  ASSERT_EQ(run_binary({"run", case_file.string(), "--quiet", "--out", out.string()}), 0);
  const RunRecord first = read_run_file(out / "run.h5");
  const CaseParameters stored = parse_case(first.case_toml, out / "run.h5");
  EXPECT_TRUE(fs::equivalent(stored.system.configuration, inputs / "cfg" / "smooth.dat")) << stored.system.configuration;
  EXPECT_EQ(stored.name, "paths");
  expect_every_reader_accepts(out / "run.h5");
  const RunRecord resumed = read_run_file(out / "run.h5");
  EXPECT_EQ(resumed.status, "finished");
  EXPECT_EQ(resumed.series.rows(), 4u);  // strain 0, 0.01, 0.02, then 0.03 from the restart
  // A configuration in a folder whose name is not UTF-8 cannot be stored: refused before the run.
  const fs::path latin1 = dir / "caf\xE9";
  fs::create_directories(latin1);
  oobleck::testing::write_smooth_case(latin1);
  EXPECT_EQ(run_binary({"run", (latin1 / "smooth.toml").string(), "--quiet", "--out", (dir / "latin1").string()}), 2);
  EXPECT_FALSE(fs::exists(dir / "latin1"));
}
