// Grid file entries that never meant what they said (issue 27, item 4): a [[rule]] that can never
// apply, a rule or variant that changes a grid axis (sweep.csv showed the grid value, not the
// one that ran), a control character in a string, a grid of absurdly many points. Each is now
// exit 2 at the grid file's line, before any run.
#include <gtest/gtest.h>

#include <fstream>

#include "app/app_test_cases.hpp"
#include "bounded_outcome.hpp"
#include "oobleck/sweep/sweep.hpp"
#include "test_support.hpp"

using namespace oobleck;
namespace fs = std::filesystem;

namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// What reading and expanding the grid [grid] flow.shear_rate = [1, 2] plus `extra` gives.
std::string outcome_of(const fs::path& dir, const std::string& extra, const std::string& axes = "") {
  oobleck::testing::write_smooth_case(dir);
  std::ofstream(dir / "grid.toml") << "base = \"smooth.toml\"\n[grid]\n\"flow.shear_rate\" = [1, 2]\n" << axes << extra;
  return oobleck::testing::bounded_outcome([&] { expand_grid(load_grid(dir / "grid.toml")); });
}

}  // namespace

// Found on main: all three ran (exit 0). The unknown key and the empty window never applied; the
// NaN bound applied to every point (x < NaN is false).
TEST(GridChanges, a_rule_that_can_never_apply_is_exit_2_at_its_line) {
  const fs::path dir = oobleck::testing::temp_dir("grid_changes_rules");
  const std::string set = "set = { \"contact.kn\" = 2e4 }\n";
  const std::string unknown = outcome_of(dir, "[[rule]]\nwhere = { \"flow.shear_rat\" = 1 }\n" + set);
  EXPECT_TRUE(contains(unknown, "grid.toml:5: a condition: flow.shear_rat is not a case key")) << unknown;
  const std::string window = outcome_of(dir, "[[rule]]\nwhere = { \"flow.shear_rate\" = { min = 3, max = 2 } }\n" + set);
  EXPECT_TRUE(contains(window, "grid.toml:5: flow.shear_rate: min = 3 above max = 2 is an empty window")) << window;
  const std::string nan = outcome_of(dir, "[[rule]]\nwhere = { \"flow.shear_rate\" = { min = nan } }\n" + set);
  EXPECT_TRUE(contains(nan, "grid.toml:5: flow.shear_rate: a bound is NaN")) << nan;
  const std::string unset = outcome_of(dir, "[[rule]]\nwhere = { \"flow.shear_rate\" = 1 }\nset = { \"contact.k\" = 1 }\n");
  EXPECT_TRUE(contains(unset, "grid.toml:4: [[rule]] set: contact.k is not a case key")) << unset;
  EXPECT_EQ(outcome_of(dir, "[[rule]]\nwhere = { \"flow.shear_rate\" = { min = 2, max = 2 } }\n" + set), "read");
}

// Found on main: a rule setting flow.shear_rate = 5 at the point shear_rate1 ran it at 5, and
// sweep.csv said 1. The same for a variant's set or scale of an axis.
TEST(GridChanges, a_rule_or_variant_that_changes_a_grid_axis_is_exit_2_at_its_line) {
  const fs::path dir = oobleck::testing::temp_dir("grid_changes_axes");
  const std::string rule = outcome_of(dir, "[[rule]]\nwhere = { \"flow.shear_rate\" = 1 }\nset = { \"flow.shear_rate\" = 5 }\n");
  EXPECT_TRUE(contains(rule, "grid.toml:4: [[rule]] set changes flow.shear_rate, a [grid] axis")) << rule;
  const std::string scale = outcome_of(dir, "[variant.fast]\nscale = { \"flow.shear_rate\" = 2 }\n");
  EXPECT_TRUE(contains(scale, "grid.toml:4: [variant.fast] scale changes flow.shear_rate, a [grid] axis")) << scale;
  const std::string set = outcome_of(dir, "[variant.slow]\nset = { \"flow.shear_rate\" = 0.5 }\n");
  EXPECT_TRUE(contains(set, "grid.toml:4: [variant.slow] set changes flow.shear_rate")) << set;
  EXPECT_EQ(outcome_of(dir, "[variant.stiff]\nscale = { \"contact.kn\" = 2 }\n"), "read");
}

// Found on main: "bdf\u0001" in a grid list left toml++'s "unescaped control characters" (exit 3,
// no file:line) when the point's --set was read back.
TEST(GridChanges, a_control_character_in_a_grid_string_is_exit_2_at_its_line) {
  const fs::path dir = oobleck::testing::temp_dir("grid_changes_control");
  const std::string axis = outcome_of(dir, "", "\"integrator.method\" = [\"bdf\\u0001\"]\n");
  EXPECT_TRUE(contains(axis, "grid.toml:4: integrator.method \"bdf\\u0001\" has a control character")) << axis;
  const std::string set = outcome_of(dir, "[set]\n\"integrator.method\" = \"bd\\u007Ff\"\n");
  EXPECT_TRUE(contains(set, "grid.toml:5: integrator.method \"bd\\u007Ff\" has a control character")) << set;
}

// Two generators of 10 000 values each: 1e8 points, each a case resolved; bounded before expanding.
TEST(GridChanges, a_grid_of_more_than_a_hundred_thousand_points_is_exit_2_before_expanding) {
  const fs::path dir = oobleck::testing::temp_dir("grid_changes_size");
  const std::string e =
      outcome_of(dir, "", "\"contact.kn\" = { from = 1e4, to = 2e4, count = 10000, digits = 9 }\n"
                          "\"contact.mu\" = { from = 0.1, to = 1, count = 10000, digits = 9 }\n");
  EXPECT_TRUE(contains(e, "grid.toml: [grid]: the axes give 2e+08 runs (accepted: at most 100000)")) << e;
}

// Found on main: a rule or variant whose condition matches none of the grid's points ran the
// grid without it, exit 0, and said nothing (flow.shear_rate = 3 is not among [1, 2]).
TEST(GridChanges, a_rule_or_variant_that_holds_at_no_point_is_exit_2_at_its_line) {
  const fs::path dir = oobleck::testing::temp_dir("grid_changes_unused");
  const std::string rule = outcome_of(dir, "[[rule]]\nwhere = { \"flow.shear_rate\" = 3 }\nset = { \"contact.kn\" = 2e4 }\n");
  EXPECT_TRUE(contains(rule, "grid.toml:4: [[rule]] applies to no grid point: its where (flow.shear_rate) holds at none"))
      << rule;
  const std::string window =
      outcome_of(dir, "[[rule]]\nwhere = { \"flow.shear_rate\" = { min = 2.5 } }\nset = { \"contact.kn\" = 2e4 }\n");
  EXPECT_TRUE(contains(window, "grid.toml:4: [[rule]] applies to no grid point")) << window;
  const std::string variant = outcome_of(dir, "[variant.slow]\nwhere = { \"flow.shear_rate\" = 0.5 }\nset = { \"contact.kn\" = 2e4 }\n");
  EXPECT_TRUE(contains(variant, "grid.toml:4: [variant.slow] keeps no grid point: its where (flow.shear_rate)")) << variant;
  EXPECT_EQ(outcome_of(dir, "[[rule]]\nwhere = { \"flow.shear_rate\" = 2 }\nset = { \"contact.kn\" = 2e4 }\n"), "read");
  EXPECT_EQ(outcome_of(dir, "[variant.slow]\nwhere = { \"flow.shear_rate\" = 1 }\nset = { \"contact.kn\" = 2e4 }\n"), "read");
}
