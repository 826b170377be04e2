// --set of the control key: it changes the value the case file gives (rate or stress) but never
// switches the control; the other key is an input error naming the --set and the file's key,
// and a case file with `base =` is the way to switch.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "case_file_cases.hpp"
#include "oobleck/io/case_file.hpp"
#include "test_support.hpp"

using namespace oobleck;
using namespace oobleck::case_file_testing;
namespace fs = std::filesystem;

TEST(ControlOverride, the_other_control_key_is_refused_naming_the_set_and_the_file_key) {
  EXPECT_EQ(parse_error(kMinimal, {"flow.stress=2"}),
            "--set flow.stress=2: the case gives flow.shear_rate (case.toml:6: rate control); --set changes the value "
            "of the case's control but does not switch it: a case file with base = \"case.toml\" and [flow] stress = 2 "
            "runs it under stress control");
  const std::string stress_case = "[system]\nn = 16\nphi = 0.3\n[flow]\nstress = 5\n";
  EXPECT_NE(
      parse_error(stress_case, {"flow.shear_rate=1"}).find("the case gives flow.stress (case.toml:5: stress control)"),
      std::string::npos);
  // The case's own control key takes any valid value.
  EXPECT_DOUBLE_EQ(parse_case(kMinimal, "case.toml", {"flow.shear_rate=2"}).flow.shear_rate, 2.0);
  const CaseParameters stress = parse_case(stress_case, "case.toml", {"flow.stress=7"});
  EXPECT_EQ(stress.flow.control, FlowControl::stress);
  EXPECT_DOUBLE_EQ(stress.flow.stress, 7.0);
}

TEST(ControlOverride, a_case_with_base_switches_the_control_and_the_command_line_exits_2) {
  const fs::path dir = oobleck::testing::temp_dir("control_override");
  const fs::path rate = write_file(dir / "case.toml", kMinimal);
  write_file(dir / "stress.toml", "base = \"case.toml\"\n[flow]\nstress = 2\n");
  const CaseParameters p = load_case(dir / "stress.toml");
  EXPECT_EQ(p.flow.control, FlowControl::stress);
  EXPECT_DOUBLE_EQ(p.flow.stress, 2.0);
  EXPECT_EQ(oobleck::testing::run_binary({"evaluate", rate.string(), "--set", "flow.stress=2"}), 2);
}
