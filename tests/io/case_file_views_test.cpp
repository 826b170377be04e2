// The case as text: to_toml() reads back to the same case, flatten() lists every key in the
// fixed order of interface.md with the field's type.
#include "oobleck/io/case_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "case_file_cases.hpp"
#include "test_support.hpp"

using namespace oobleck;
using namespace oobleck::case_file_testing;
namespace fs = std::filesystem;

TEST(CaseFile, to_toml_round_trips) {
  const fs::path dir = oobleck::testing::temp_dir("case_round_trip");
  write_file(dir / "conf.dat", "\n");
  const auto same = [&](const CaseParameters& a, const CaseParameters& b) {
    EXPECT_EQ(flatten(a), flatten(b));
    EXPECT_EQ(a.flow.control, b.flow.control);
    EXPECT_EQ(a.contact.kt, b.contact.kt);
    EXPECT_EQ(a.integrator.dt, b.integrator.dt);
    EXPECT_EQ(a.system.configuration, b.system.configuration);
    EXPECT_EQ(a.output.dir, b.output.dir);
  };
  // Rate control from a file, dt given, overrides with odd floats and a name needing escapes.
  const CaseParameters a =
      load_case(write_file(dir / "a.toml", interface_example("configuration = \"conf.dat\"\n")),
                {"contact.kt=0.1", "name=weird.name_ok", "hydrodynamics.regularization=0.01234567890123456789",
                 "run.strain=1e300", "integrator.max_steps=7", "output.dir=weird \"dir\"\\ok"});
  const std::string text_a = to_toml(a);
  same(a, parse_case(text_a, dir / "elsewhere" / "stored.toml"));
  const auto body = [](const std::string& t) { return t.substr(t.find("\nname")); };  // after the header
  EXPECT_EQ(body(to_toml(parse_case(text_a, dir / "x.toml"))), body(text_a));

  // Stress control, generated, kt and dt absent.
  const CaseParameters b = parse_case("[system]\nn = 64\nphi = 0.5\nbox = \"slab\"\n[flow]\nstress = 3\n", "b.toml");
  const std::string text_b = to_toml(b);
  const CaseParameters b2 = parse_case(text_b, "other.toml");
  same(b, b2);
  EXPECT_FALSE(b2.contact.kt.has_value());
  EXPECT_FALSE(b2.integrator.dt.has_value());
  EXPECT_EQ(b2.name, "b");
  EXPECT_NE(text_b.find("# kt = 50000.0"), std::string::npos) << text_b;
  EXPECT_NE(text_b.find("# shear_rate ="), std::string::npos) << text_b;
}

TEST(CaseFile, flatten_lists_every_key_in_stable_order) {
  const std::vector<std::string> every_key = {
      "name",
      "system.configuration",
      "system.n",
      "system.phi",
      "system.size_ratio",
      "system.seed",
      "system.box",
      "flow.shear_rate",
      "flow.stress",
      "hydrodynamics.lubrication",
      "hydrodynamics.regularization",
      "hydrodynamics.max_gap",
      "hydrodynamics.cutoff_width",
      "hydrodynamics.stokes_drag",
      "contact.law",
      "contact.kn",
      "contact.kt",
      "contact.mu",
      "contact.relaxation_time",
      "contact.dashpot_onset", "contact.sliding",
      "repulsion.length",
      "integrator.method",
      "integrator.rtol",
      "integrator.atol",
      "integrator.stretch_atol_scale",
      "integrator.events", "integrator.scheme", "integrator.stress_jacobian",
      "integrator.dt",
      "integrator.disp_max",
      "integrator.skin",
      "integrator.linear_solver",
      "integrator.newton_solver",
      "integrator.rhs_tolerance",
      "integrator.newton_tolerance",
      "integrator.max_order",
      "integrator.max_newton_iterations",
      "integrator.slip_passes",
      "integrator.max_steps",
      "integrator.min_step",
      "integrator.stall_seconds",
      "integrator.stall_strain",
      "integrator.stability_cap",
      "run.strain", "run.time", "run.output_interval", "run.snapshot_interval", "run.checkpoint_interval",
      "run.jam_window", "run.jam_rate",
      "output.dir",
  };
  const auto names = [](const CaseParameters& p) {
    std::vector<std::string> out;
    for (const auto& [name, value] : flatten(p)) out.push_back(name);
    return out;
  };
  const auto without = [&](std::vector<std::string> absent) {
    std::vector<std::string> out;
    for (const auto& k : every_key)
      if (std::find(absent.begin(), absent.end(), k) == absent.end()) out.push_back(k);
    return out;
  };
  // Generated, rate control, dt and run.time absent: no flow.stress, integrator.dt, run.time.
  const CaseParameters p = parse_case(kMinimal, "case.toml");
  EXPECT_EQ(names(p), without({"flow.stress", "integrator.dt", "run.time"}));
  // Same order on another case; the values have the field's type.
  const CaseParameters q =
      parse_case("[system]\nn = 8\nphi = 0.2\n[flow]\nstress = 1\n[integrator]\ndt = 1e-3\n", "q.toml");
  EXPECT_EQ(names(q), without({"flow.shear_rate", "run.time"}));
  const auto flat = flatten(q);
  EXPECT_EQ(std::get<long>(*find(flat, "system.n")), 8);
  EXPECT_EQ(std::get<double>(*find(flat, "system.phi")), 0.2);
  EXPECT_EQ(std::get<long>(*find(flat, "system.seed")), 1);
  EXPECT_EQ(std::get<bool>(*find(flat, "hydrodynamics.stokes_drag")), true);
  EXPECT_EQ(std::get<double>(*find(flat, "integrator.dt")), 1e-3);
  EXPECT_EQ(std::get<std::string>(*find(flat, "system.configuration")), "");
  // A configuration file: n and phi are not listed (they come from the file).
  const fs::path dir = oobleck::testing::temp_dir("case_flatten");
  write_file(dir / "c.dat", "\n");
  const CaseParameters r = parse_case("[system]\nconfiguration = \"c.dat\"\n[flow]\nshear_rate = 1\n", dir / "r.toml");
  EXPECT_EQ(names(r), without({"system.n", "system.phi", "flow.stress", "integrator.dt", "run.time"}));
  EXPECT_EQ(std::get<std::string>(*find(flatten(r), "system.configuration")), (dir / "c.dat").string());
}
