// Rules between keys and the ends of ranges that keep a case meaningful (issue 11): a cross-key
// error names file:line of the offending key and the accepted combination; a width beyond the
// pair range, a flow scale whose stress overflows and an n beyond memory are refused.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "case_file_cases.hpp"
#include "oobleck/io/case_file.hpp"

using namespace oobleck;
using namespace oobleck::case_file_testing;

namespace {

// A generated rate-controlled case with `lines` as its [integrator] section (lines 6 on).
std::string with_integrator(const std::string& lines) {
  return "[system]\nn = 64\nphi = 0.4\n[flow]\nshear_rate = 1\n[integrator]\n" + lines + "\n";
}

}  // namespace

TEST(CaseFileCrossKeys, integrator_conflicts_name_the_line_of_the_offending_key_and_what_is_accepted) {
  EXPECT_EQ(parse_error(with_integrator("rtol = 1e-4\nmethod = \"backward-euler\"")),
            "case.toml:8: integrator.method = \"backward-euler\" needs integrator.dt (a fixed strain step)");
  EXPECT_EQ(parse_error(with_integrator("method = \"euler\"\nevents = \"exact\"")),
            "case.toml:8: integrator.events = \"exact\" needs a method that locates events (accepted: bdf); "
            "integrator.method = \"euler\" steps through them");
  std::string stress = with_integrator("method = \"bdf-dae\"");
  stress.replace(stress.find("shear_rate = 1"), 14, "stress = 1");
  EXPECT_EQ(parse_error(stress),
            "case.toml:7: integrator.method = \"bdf-dae\" integrates the DAE form, which supports rate control only "
            "(flow.shear_rate); under stress control use one of bdf, euler, predictor-corrector");
  // The offending key given by --set is located there; the accepted combination parses.
  EXPECT_EQ(parse_error(with_integrator("dt = 1e-4"),
                        {"integrator.method=backward-euler", "integrator.dt=2e-4", "integrator.events=exact"}),
            "--set integrator.events=exact: integrator.events = \"exact\" needs a method that locates events "
            "(accepted: bdf); integrator.method = \"backward-euler\" steps through them");
  EXPECT_EQ(parse_case(with_integrator("method = \"backward-euler\"\ndt = 1e-4"), "case.toml").integrator.method,
            "backward-euler");
}

// Found on main at 2da53fb: cutoff_width 1 > max_gap 0.5 was accepted, and eta_r fell 13.8 -> 2.25.
TEST(CaseFileCrossKeys, a_taper_wider_than_the_pair_range_is_refused_at_the_line_that_makes_it) {
  EXPECT_EQ(parse_error(minimal_with("hydrodynamics", "cutoff_width = 0.6")),
            "case.toml:8: hydrodynamics.cutoff_width = 0.6 exceeds hydrodynamics.max_gap = 0.5: the taper of the pair "
            "range would reach below contact (accepted: cutoff_width <= max_gap)");
  // max_gap below the default width (0.05): max_gap's line.
  EXPECT_EQ(parse_error(minimal_with("hydrodynamics", "max_gap = 0.01"))
                .rfind("case.toml:8: hydrodynamics.cutoff_width "
                       "= 0.05 exceeds hydrodynamics.max_gap = 0.01",
                       0),
            0u);
  EXPECT_EQ(parse_error(kMinimal, {"hydrodynamics.cutoff_width=1"})
                .rfind("--set hydrodynamics.cutoff_width=1: hydrodynamics.cutoff_width = 1 exceeds", 0),
            0u);
  // The whole range as the taper, and no taper, are accepted.
  EXPECT_EQ(parse_case(minimal_with("hydrodynamics", "cutoff_width = 0.5"), "c.toml").hydrodynamics.cutoff_width, 0.5);
  EXPECT_EQ(
      parse_case(minimal_with("hydrodynamics", "max_gap = 0.01\ncutoff_width = 0"), "c.toml").hydrodynamics.max_gap,
      0.01);
}

// Found on main at 2da53fb: shear_rate 1e308 "finished" with an infinite stress, and 5e-324
// aborted (non-finite velocities).
TEST(CaseFileCrossKeys, a_flow_scale_whose_stress_would_overflow_or_vanish_is_out_of_range) {
  EXPECT_EQ(parse_error(kMinimal, {"flow.shear_rate=1e308"}),
            "--set flow.shear_rate=1e308: flow.shear_rate = 1e+308 is out of range (accepted: >= 1e-12 and <= "
            "1000000000000)");
  EXPECT_EQ(parse_error("[system]\nn = 64\nphi = 0.4\n[flow]\nstress = 1e13\n"),
            "case.toml:5: flow.stress = 10000000000000 is out of range (accepted: >= 1e-12 and <= 1000000000000)");
  EXPECT_EQ(parse_error(kMinimal, {"flow.shear_rate=5e-324"}),
            "--set flow.shear_rate=5e-324: flow.shear_rate = 5e-324 is out of range (accepted: >= 1e-12 and <= "
            "1000000000000)");
  EXPECT_EQ(parse_case(kMinimal, "c.toml", {"flow.shear_rate=1e12"}).flow.shear_rate, 1e12);
  EXPECT_EQ(parse_case(kMinimal, "c.toml", {"flow.shear_rate=1e-12"}).flow.shear_rate, 1e-12);
}

// Found on main at 2da53fb: n = 123456789 died with std::bad_alloc (exit 3).
TEST(CaseFileCrossKeys, a_particle_count_beyond_memory_is_out_of_range) {
  EXPECT_EQ(parse_error("[system]\nn = 123456789\nphi = 0.4\n[flow]\nshear_rate = 1\n"),
            "case.toml:2: system.n = 123456789 is out of range (accepted: 2 to 100000)");
  EXPECT_EQ(parse_case(kMinimal, "c.toml", {"system.n=100000"}).system.n, 100000);
}

// Found here: size_ratio 3 at n = 12 gave round(12 / 28) = 0 large spheres, a monodisperse run.
TEST(CaseFileCrossKeys, a_generated_bidisperse_case_without_a_large_sphere_is_refused) {
  EXPECT_EQ(parse_error("[system]\nn = 12\nphi = 0.3\nsize_ratio = 3\n[flow]\nshear_rate = 1\n"),
            "case.toml:4: system.size_ratio = 3 with system.n = 12 generates no large sphere (round(n / (1 + "
            "size_ratio^3)) = 0): the case would be monodisperse (accepted: system.n >= 14 at this size_ratio, or "
            "size_ratio = 1)");
  EXPECT_EQ(parse_case("[system]\nn = 14\nphi = 0.3\nsize_ratio = 3\n[flow]\nshear_rate = 1\n", "c.toml").system.n, 14);
  EXPECT_EQ(parse_case("[system]\nn = 2\nphi = 0.3\nsize_ratio = 1\n[flow]\nshear_rate = 1\n", "c.toml").system.n, 2);
}
