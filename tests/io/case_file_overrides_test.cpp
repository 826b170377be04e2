// --set overrides: they change a key of the file, are validated like it and located at the
// --set, replace the file's alternative (rate/stress), and must be text a TOML file can hold.
#include "oobleck/io/case_file.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "case_file_cases.hpp"

using namespace oobleck;
using namespace oobleck::case_file_testing;
namespace fs = std::filesystem;

TEST(CaseFile, set_override_changes_and_is_validated) {
  const CaseParameters p =
      parse_case(kMinimal, "case.toml",
                 {"flow.shear_rate=0.5", "integrator.method=euler", "name=foo", "integrator.dt = 2e-4",
                  "hydrodynamics.stokes_drag=false", "contact.kn=20000", "system.n=32", "integrator.linear_solver=\"klu\"",
                  "hydrodynamics.lubrication='normal'"});
  EXPECT_DOUBLE_EQ(p.flow.shear_rate, 0.5);
  EXPECT_EQ(p.integrator.method, "euler");
  EXPECT_EQ(p.name, "foo");
  EXPECT_DOUBLE_EQ(*p.integrator.dt, 2e-4);
  EXPECT_FALSE(p.hydrodynamics.stokes_drag);
  EXPECT_DOUBLE_EQ(p.contact.kn, 2e4);  // [contact] absent from the file: created
  EXPECT_EQ(p.system.n, 32);
  EXPECT_EQ(p.integrator.linear_solver, "klu");
  EXPECT_EQ(p.hydrodynamics.lubrication, "normal");

  // Quoted and bare strings agree; a string key keeps a numeric-looking value as text.
  EXPECT_EQ(parse_case(kMinimal, "case.toml", {"integrator.method=\"predictor-corrector\""}).integrator.method,
            "predictor-corrector");
  EXPECT_EQ(parse_case(kMinimal, "case.toml", {"integrator.method=bdf-dae"}).integrator.method, "bdf-dae");
  EXPECT_EQ(parse_case(kMinimal, "case.toml", {"name=2024"}).name, "2024");
  // The later of two overrides of one key wins.
  EXPECT_DOUBLE_EQ(parse_case(kMinimal, "case.toml", {"flow.shear_rate=2", "flow.shear_rate=3"}).flow.shear_rate, 3);

  // Validated like the file's values, located at the --set.
  EXPECT_EQ(parse_error(kMinimal, {"flow.shear_rate=-1"}),
            "--set flow.shear_rate=-1: flow.shear_rate = -1 is out of range (accepted: >= 1e-12 and <= 1000000000000)");
  EXPECT_EQ(parse_error(kMinimal, {"integrator.method=rk4"}),
            "--set integrator.method=rk4: integrator.method = \"rk4\" is not accepted (accepted: " + every_method() +
                ")");
  EXPECT_EQ(parse_error(kMinimal, {"flow.shear_rate=fast"}),
            "--set flow.shear_rate=fast: flow.shear_rate = \"fast\" has the wrong type: expected a float (integers "
            "accepted), got a string");

  // An override of the other control key than the file's does not switch the control (issue 12):
  // see tests/io/control_override_test.cpp.
  EXPECT_NE(parse_error(kMinimal, {"flow.stress=2"}).find("does not switch it"), std::string::npos);
}

// Found by tests/fuzz/case_file_fuzz: a bare --set value with invalid UTF-8 was accepted, and
// the to_toml text stored in run.h5 then did not parse back (restart would have failed).
TEST(CaseFile, set_value_that_is_not_utf8_is_an_error_and_valid_text_round_trips) {
  EXPECT_EQ(parse_error(kMinimal, {"name=\xff\x50"}), "--set name=\xff\x50: the value is not valid UTF-8 text");
  EXPECT_EQ(parse_error(kMinimal, {"name=a\xc0\xaf"}), "--set name=a\xc0\xaf: the value is not valid UTF-8 text");  // overlong
  const CaseParameters p = parse_case(kMinimal, "minimal.toml", {"name=phi_0.56_\xce\xb3"});  // "γ" is fine
  EXPECT_EQ(parse_case(to_toml(p), "again.toml").name, p.name);
}

TEST(CaseFile, set_override_of_unknown_key_is_an_error) {
  EXPECT_EQ(parse_error(kMinimal, {"flow.shear_rat=0.1"}),
            "--set flow.shear_rat=0.1: unknown key flow.shear_rat; did you mean shear_rate? (accepted in [flow]: "
            "shear_rate, stress)");
  EXPECT_EQ(parse_error(kMinimal, {"flow.shear_rate"}),
            "--set flow.shear_rate: expected KEY=VALUE with a dotted case-file key, e.g. --set flow.shear_rate=0.1");
  EXPECT_EQ(parse_error(kMinimal, {"=0.1"}).rfind("--set =0.1: expected KEY=VALUE", 0), 0u);
  const std::string section = parse_error(kMinimal, {"flw.shear_rate=0.1"});
  EXPECT_EQ(section.rfind("--set flw.shear_rate=0.1: unknown section [flw]; did you mean [flow]?", 0), 0u) << section;
  EXPECT_EQ(parse_error(kMinimal, {"flow=0.1"}),
            "--set flow=0.1: [flow] is a section; --set takes one of its keys (flow.shear_rate, flow.stress)");
  const std::string top = parse_error(kMinimal, {"shear_rate=0.1"});
  EXPECT_EQ(top.rfind("--set shear_rate=0.1: unknown top-level key shear_rate", 0), 0u) << top;
  const std::string deep = parse_error(kMinimal, {"flow.shear_rate.x=0.1"});
  EXPECT_EQ(deep.rfind("--set flow.shear_rate.x=0.1: unknown key flow.shear_rate.x", 0), 0u) << deep;
}
