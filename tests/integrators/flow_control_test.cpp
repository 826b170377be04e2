// Rate and stress control through whole runs. Stress control: the shear rate is solved with
// the velocities so the measured σ̃ equals the target at every row. Rate control: BDF at
// rtol 1e-7 and predictor-corrector at a small step from the same LF_DEM configuration
// (n = 200, φ = 0.45) give the same η_r series.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "oobleck/app/simulation.hpp"
#include "oobleck/io/case_file.hpp"
#include "test_support.hpp"

using namespace oobleck;

namespace {

const RunRecord& run_in_memory(Simulation& s) {
  EXPECT_EQ(s.run(), 0);
  return s.record();
}

SimulationOptions in_memory() {
  SimulationOptions o;
  o.progress = false;
  o.write_file = false;
  return o;
}

const char* kStressControlled = R"(name = "stress-control"
[system]
n = 48
phi = 0.52
seed = 11
[flow]
stress = 0.8
[contact]
kn = 2e4
mu = 1
[run]
strain = 0.05
output_interval = 0.0025
)";

void expect_stress_on_target(const std::vector<std::string>& keys) {
  const CaseParameters p = parse_case(kStressControlled, "stress_control.toml", keys);
  Simulation s(p, in_memory());
  const RunRecord& r = run_in_memory(s);
  const auto& stress = r.series.column("stress");
  const auto& rate = r.series.column("shear_rate");
  ASSERT_GE(stress.size(), 20u);
  for (std::size_t k = 0; k < stress.size(); ++k) {
    EXPECT_NEAR(stress[k], 0.8, 0.8 * 1e-8) << keys[0] << ": row " << k;
    EXPECT_GT(rate[k], 0) << "row " << k;
  }
  // The rate is free: it changes as the microstructure does.
  EXPECT_NE(rate.front(), rate.back());
}

}  // namespace

TEST(StressControl, bdf_holds_the_measured_stress_on_target_at_every_row) {
  expect_stress_on_target({"integrator.method=bdf", "integrator.rtol=1e-5"});
}

TEST(StressControl, predictor_corrector_holds_the_measured_stress_on_target_at_every_row) {
  // The springs act at the actual rate, 1/η_r of the reference: k_n η_r ≈ 5e5 here, far
  // beyond an explicit step of 5e-5 (the rate went negative). Softer springs, a shorter run.
  expect_stress_on_target({"integrator.method=predictor-corrector", "integrator.dt=2e-5", "contact.kn=500",
                           "run.strain=0.02", "run.output_interval=0.001"});
}

TEST(RateControl, bdf_and_predictor_corrector_agree_on_eta_from_an_lfdem_configuration) {
  const auto file = oobleck::testing::lfdem_file("D3N200VF0.45Bidi1.4_0.5Cubic_1.dat");
  if (file.empty()) GTEST_SKIP() << "../shared/data/lfdem is absent: no LF_DEM configuration to start from";
  const std::string text = "name = \"lfdem-200\"\n[system]\nconfiguration = \"" + file.string() +
                           "\"\n[flow]\nshear_rate = 1.0\n[contact]\nkn = 1e4\nmu = 1\n"
                           "[run]\nstrain = 0.01\noutput_interval = 0.001\n";
  Simulation bdf(parse_case(text, "lfdem_200.toml", {"integrator.method=bdf", "integrator.rtol=1e-7", "integrator.atol=1e-10"}),
                 in_memory());
  Simulation pc(parse_case(text, "lfdem_200.toml", {"integrator.method=predictor-corrector", "integrator.dt=1e-4"}),
                in_memory());
  const auto& a = run_in_memory(bdf).series.column("viscosity");
  const auto& b = run_in_memory(pc).series.column("viscosity");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GE(a.size(), 10u);
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(b[k], a[k], 1e-4 * a[k]) << "row " << k;
}
