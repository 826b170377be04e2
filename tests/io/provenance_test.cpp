// Provenance in run.h5: a fresh run records the build (commit, build type, compiler, library
// versions) and one segment (command line, host, strain range, UTC times, wall seconds, end
// status); info shows it; a file without it (older versions) reads as "not recorded"; and a
// provenance the file contradicts is refused naming the object.
#include <gtest/gtest.h>

#include <sundials/sundials_config.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "io/run_file_corruption.hpp"
#include "oobleck/io/hdf5.hpp"
#include "oobleck/io/provenance.hpp"
#include "oobleck/io/run_record.hpp"
#include "oobleck/util/build_info.hpp"
#include "oobleck/util/errors.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace oobleck;

namespace {

bool iso_utc(const std::string& t) {
  return t.size() == 20 && t[4] == '-' && t[7] == '-' && t[10] == 'T' && t[13] == ':' && t[16] == ':' && t[19] == 'Z';
}

// The InputError message read_run_file gives, or "" if it reads.
std::string read_error(const fs::path& file) {
  try {
    read_run_file(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Provenance, a_fresh_run_file_records_the_build_the_command_and_one_segment) {
  const fs::path dir = oobleck::testing::temp_dir("provenance_fresh");
  const fs::path file = oobleck::testing::write_tiny_run(dir);
  const RunRecord r = read_run_file(file);
  ASSERT_TRUE(r.provenance);
  const Provenance& p = *r.provenance;
  EXPECT_FALSE(p.build.commit.empty());
  EXPECT_EQ(p.build.commit, build_info().commit);
  EXPECT_FALSE(p.build.build_type.empty());
  EXPECT_NE(p.build.compiler.find(' '), std::string::npos) << p.build.compiler;  // id and version
  EXPECT_EQ(p.build.sundials, SUNDIALS_VERSION);
  EXPECT_EQ(p.build.hdf5, H5_VERSION);
  EXPECT_EQ(p.build.eigen, build_info().eigen);
  EXPECT_EQ(p.build.suitesparse, build_info().suitesparse);
  ASSERT_EQ(p.segments.size(), 1u);
  const RunSegment& s = p.segments[0];
  EXPECT_NE(s.command.find(" run "), std::string::npos) << s.command;
  EXPECT_NE(s.command.find("tiny.toml"), std::string::npos) << s.command;
  EXPECT_EQ(s.host, host_name());
  EXPECT_EQ(s.commit, build_info().commit);
  EXPECT_EQ(s.start_strain, 0);
  EXPECT_NEAR(s.end_strain, 0.02, 1e-12);
  EXPECT_TRUE(iso_utc(s.started)) << s.started;
  EXPECT_TRUE(iso_utc(s.ended)) << s.ended;
  EXPECT_LE(s.started, s.ended);
  EXPECT_GE(s.wall_seconds, 0);
  EXPECT_EQ(s.status, "finished");
}

TEST(Provenance, info_shows_it_and_says_not_recorded_for_older_files) {
  const fs::path dir = oobleck::testing::temp_dir("provenance_info");
  const fs::path file = oobleck::testing::write_tiny_run(dir);
  const std::string out = (dir / "info.txt").string();
  ASSERT_EQ(std::system((std::string(OOBLECK_BINARY) + " info " + file.string() + " > " + out).c_str()), 0);
  const std::string text = oobleck::testing::read_text(out);
  EXPECT_NE(text.find("built from " + build_info().commit), std::string::npos) << text;
  EXPECT_NE(text.find("SUNDIALS " + build_info().sundials), std::string::npos) << text;
  EXPECT_NE(text.find("segment 0: strain 0 to 0.02"), std::string::npos) << text;
  ASSERT_EQ(std::system((std::string(OOBLECK_BINARY) + " info --json " + file.string() + " > " + out).c_str()), 0);
  const nlohmann::json j = nlohmann::json::parse(oobleck::testing::read_text(out));
  EXPECT_EQ(j["provenance"]["recorded"], true);
  EXPECT_EQ(j["provenance"]["commit"], build_info().commit);
  EXPECT_EQ(j["provenance"]["libraries"]["hdf5"], H5_VERSION);
  EXPECT_EQ(j["provenance"]["segments"].size(), 1u);
  // A file of a version before provenance: the same file without /provenance.
  RunRecord old = read_run_file(file);
  old.provenance.reset();
  write_run_file(file, old);
  EXPECT_FALSE(read_run_file(file).provenance);
  ASSERT_EQ(std::system((std::string(OOBLECK_BINARY) + " info " + file.string() + " > " + out).c_str()), 0);
  EXPECT_NE(oobleck::testing::read_text(out).find("provenance: not recorded"), std::string::npos);
  ASSERT_EQ(std::system((std::string(OOBLECK_BINARY) + " info --json " + file.string() + " > " + out).c_str()), 0);
  EXPECT_EQ(nlohmann::json::parse(oobleck::testing::read_text(out))["provenance"]["recorded"], false);
}

TEST(Provenance, a_provenance_the_file_contradicts_is_refused_naming_the_object) {
  const fs::path dir = oobleck::testing::temp_dir("provenance_refused");
  const fs::path file = oobleck::testing::write_tiny_run(dir);
  const RunRecord good = read_run_file(file);
  struct Edit {
    const char* what;
    void (*change)(Provenance&);
    const char* object;
  };
  const Edit edits[] = {
      {"timestamp", [](Provenance& p) { p.segments[0].started = "yesterday"; }, "/provenance/segments/0"},
      {"status", [](Provenance& p) { p.segments[0].status = "paused"; }, "/provenance/segments/0"},
      {"strain range", [](Provenance& p) { p.segments[0].end_strain = -1; }, "/provenance/segments/0"},
      {"wall seconds", [](Provenance& p) { p.segments[0].wall_seconds = std::nan(""); }, "/provenance/segments/0"},
      {"no segments", [](Provenance& p) { p.segments.clear(); }, "/provenance"},
  };
  for (const Edit& e : edits) {
    SCOPED_TRACE(e.what);
    RunRecord r = good;
    e.change(*r.provenance);
    write_run_file(file, r);
    const std::string error = read_error(file);
    EXPECT_NE(error.find(std::string("'") + e.object + "'"), std::string::npos) << error;
  }
  // Counts and the run's attributes against the segments: edited in the file itself.
  write_run_file(file, good);
  {
    hdf5::File f = hdf5::File::open_read_write(file);
    f.open_group("provenance").write_attribute("segment_count", std::int64_t{3});
  }
  EXPECT_NE(read_error(file).find("segment_count gives 3"), std::string::npos) << read_error(file);
  write_run_file(file, good);
  {
    hdf5::File f = hdf5::File::open_read_write(file);
    f.open_group("provenance").write_attribute("host", "elsewhere");
  }
  EXPECT_NE(read_error(file).find("'/provenance'"), std::string::npos) << read_error(file);
  // A text longer than the limit: the writer shortens it (storable_provenance_text), so only an
  // edit of the file itself can hold one, and the reader refuses it.
  write_run_file(file, good);
  {
    hdf5::File f = hdf5::File::open_read_write(file);
    f.open_group("provenance/segments/0").write_attribute("host", std::string(kMaxProvenanceText + 1, 'h'));
  }
  EXPECT_NE(read_error(file).find("'/provenance/segments/0': attribute 'host' holds 65537 characters"), std::string::npos)
      << read_error(file);
}
