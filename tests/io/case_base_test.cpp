// `base = "FILE"` in a case file: the base's keys under the file's, paths relative to the file
// that gives them, and the grid files' errors (not a string, no such file) plus cycles, at file:line.
#include "oobleck/io/case_base.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "case_file_cases.hpp"
#include "oobleck/io/case_file.hpp"
#include "test_support.hpp"

using namespace oobleck;
using namespace oobleck::case_file_testing;
namespace fs = std::filesystem;

namespace {

std::string error_of(const fs::path& file) {
  try {
    load_case(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(CaseBase, the_file_overrides_its_base_and_paths_stay_relative_to_the_file_giving_them) {
  const fs::path dir = oobleck::testing::temp_dir("case_base");
  fs::create_directories(dir / "common");
  write_file(dir / "common" / "conf.dat",
             "# np1 np2 vf lx ly lz vf1 vf2 disp\n# 2 0 0.01 10 10 10 0 0 0\n1 1 1 1\n5 5 5 1\n");
  write_file(dir / "common" / "base.toml",
             "[system]\nconfiguration = \"conf.dat\"\n[flow]\nshear_rate = 2.0\n[contact]\nkn = 1e4\nmu = 1.0\n");
  const fs::path file =
      write_file(dir / "case.toml", "base = \"common/base.toml\"\nname = \"derived\"\n[contact]\nmu = 0.1\n");
  const CaseParameters p = load_case(file);
  EXPECT_EQ(p.name, "derived");
  EXPECT_DOUBLE_EQ(p.contact.mu, 0.1);  // the file's
  EXPECT_DOUBLE_EQ(p.contact.kn, 1e4);  // the base's
  EXPECT_DOUBLE_EQ(p.flow.shear_rate, 2.0);
  EXPECT_EQ(p.system.configuration, (dir / "common" / "conf.dat").lexically_normal());
  // The file's control key replaces the base's other one (a derived stress-controlled case).
  write_file(dir / "stress.toml", "base = \"common/base.toml\"\n[flow]\nstress = 3.0\n");
  EXPECT_EQ(load_case(dir / "stress.toml").flow.control, FlowControl::stress);
  // The base's name and output folder name its own run: not inherited.
  write_file(dir / "named_base.toml", "base = \"common/base.toml\"\nname = \"base\"\n[output]\ndir = \"elsewhere\"\n");
  write_file(dir / "unnamed.toml", "base = \"named_base.toml\"\n");
  EXPECT_EQ(load_case(dir / "unnamed.toml").name, "unnamed");
  EXPECT_TRUE(load_case(dir / "unnamed.toml").output.dir.empty());
  // A base of a base.
  write_file(dir / "grand.toml", "base = \"case.toml\"\n[run]\nstrain = 0.5\n");
  EXPECT_DOUBLE_EQ(load_case(dir / "grand.toml").contact.mu, 0.1);
  EXPECT_DOUBLE_EQ(load_case(dir / "grand.toml").run.strain, 0.5);
}

TEST(CaseBase, errors_name_the_file_and_line_as_in_grid_files) {
  const fs::path dir = oobleck::testing::temp_dir("case_base_errors");
  write_file(dir / "absent.toml", "# a case\n\nbase = \"nowhere.toml\"\n");
  EXPECT_EQ(error_of(dir / "absent.toml"),
            (dir / "absent.toml").string() + ":3: base = " + (dir / "nowhere.toml").string() + ": no such file");
  write_file(dir / "number.toml", "base = 3\n");
  EXPECT_EQ(error_of(dir / "number.toml"),
            (dir / "number.toml").string() + ":1: base must be a string (the base case file)");
  write_file(dir / "a.toml", "base = \"b.toml\"\n");
  write_file(dir / "b.toml", "# b\n\nbase = \"a.toml\"\n[flow]\nshear_rate = 1\n");
  EXPECT_EQ(error_of(dir / "a.toml"),
            (dir / "b.toml").string() + ":3: base = \"a.toml\": a cycle of bases (a.toml -> b.toml -> a.toml)");
  write_file(dir / "self.toml", "base = \"self.toml\"\n");
  EXPECT_NE(error_of(dir / "self.toml").find(":1: base = \"self.toml\": a cycle of bases"), std::string::npos);
  // A bad key in the base is reported at the base's line.
  write_file(dir / "bad_base.toml", "[flow]\nshear_rat = 1\n");
  write_file(dir / "uses_bad.toml", "base = \"bad_base.toml\"\n");
  EXPECT_EQ(
      error_of(dir / "uses_bad.toml").rfind((dir / "bad_base.toml").string() + ":2: unknown key flow.shear_rat", 0), 0u)
      << error_of(dir / "uses_bad.toml");
}

// Found on main: a chain of 20 000 bases took over a minute (each level compared its base with
// every file above it). A chain is now at most kMaxBaseDepth bases; one deeper is exit 2 at the
// line of the first base past the cap, before it is read.
TEST(CaseBase, a_chain_of_bases_deeper_than_the_cap_is_an_error_at_the_line_past_it) {
  const fs::path dir = oobleck::testing::temp_dir("case_base_depth");
  write_file(dir / "base_0.toml", "[system]\nn = 8\nphi = 0.3\n[flow]\nshear_rate = 2.0\n");
  const std::size_t files = 2000;
  for (std::size_t k = 1; k < files; ++k)
    write_file(dir / fmt::format("base_{}.toml", k), fmt::format("base = \"base_{}.toml\"\n", k - 1));
  const fs::path top = dir / fmt::format("base_{}.toml", files - 1);
  const std::string e = error_of(top);
  const std::string past = fmt::format("base_{}.toml:1: base = \"base_{}.toml\": the chain of bases is deeper than {} "
                                       "files (accepted: a case file and at most {} bases below it)",
                                       files - 1 - kMaxBaseDepth, files - 2 - kMaxBaseDepth, kMaxBaseDepth,
                                       kMaxBaseDepth);
  EXPECT_NE(e.find(past), std::string::npos) << e;
  // A chain of exactly the cap reads.
  EXPECT_DOUBLE_EQ(load_case(dir / fmt::format("base_{}.toml", kMaxBaseDepth)).flow.shear_rate, 2.0);
}
