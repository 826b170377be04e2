// Rate and stress control through whole runs. Stress control: rate control at the shear rate
// it found gives the target σ̃ back, and predictor-corrector follows BDF's strain series. Rate
// control: BDF at rtol 1e-7 and predictor-corrector at a small step from the same LF_DEM
// configuration (n = 200, φ = 0.45) give the same η_r series.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "integration_fixtures.hpp"
#include "app/app_test_cases.hpp"
#include "oobleck/io/case_file.hpp"
#include "oobleck/run/simulation.hpp"
#include "test_support.hpp"

using namespace oobleck;

namespace {

const RunRecord& run_in_memory(Simulation& s) {
  EXPECT_EQ(s.run(), 0);
  return s.record();
}

using oobleck::testing::in_memory;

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

}  // namespace

// Stress control picks Γ̇ from the affine split U = Γ̇ U_H + U_F. A different path to the same
// numbers: rate control at the Γ̇ it found, on its configuration and contact stretches, with
// the same physical springs and dashpot (k_n, k_t scale with the reference rate: k·σ̃ = k'·Γ̇;
// the dashpot ζ_n = k_n ā t_n fixes k·t), must give σ̃ back and the same velocities. Checked at
// three times of a BDF run, where the rate differs; both problems solve R exactly
// (rhs_tolerance = 0), so they agree to round-off (measured: σ̃ to 6e-16, U to 4e-15).
TEST(StressControl, rate_control_at_the_rate_found_gives_the_target_stress_and_the_same_velocities) {
  using namespace oobleck::integration_testing;
  const double target = 0.8, kn = 2e4, relaxation = 1e-3;
  const CaseParameters stress_case = parse_case(kStressControlled, "stress_control.toml",
                                                {"integrator.method=bdf", "integrator.rtol=1e-5",
                                                 "integrator.rhs_tolerance=0", "contact.relaxation_time=1e-3"});
  Integration run(initial_configuration(stress_case), stress_case);
  std::vector<double> rates;
  for (double time : {0.2, 0.4, 0.6}) {  // units 1/σ̃ (the independent variable): strain ≈ 0.01, 0.02, 0.03
    SCOPED_TRACE(time);
    run.integrator->advance(time);
    const Observation held = run.observe();
    const double strain = held.strain;
    const double found = held.shear_rate * target;  // Γ̇ = (γ̇/σ̃) σ̃
    rates.push_back(found);
    ASSERT_GT(held.counts.contacts, 0) << "no contact: the springs would not be tested";

    const double scale = target / found;  // hydrodynamic units at Γ̇ instead of σ̃
    // The same case under rate control: --set changes a control's value but never switches it.
    std::string rate_text = kStressControlled;
    rate_text.replace(rate_text.find("stress = 0.8"), 12, "shear_rate = 1");
    CaseParameters rate_case =
        parse_case(rate_text, "rate_control.toml",
                   {fmt::format("flow.shear_rate={:.17g}", found), fmt::format("contact.kn={:.17g}", kn * scale),
                    fmt::format("contact.kt={:.17g}", 0.5 * kn * scale),
                    fmt::format("contact.relaxation_time={:.17g}", relaxation / scale), "integrator.rhs_tolerance=0"});
    Suspension rate_problem(run.configuration(), settings_from_case(rate_case),
                            run.problem->contact_history(run.state().data()));
    const Observation o = rate_problem.observe(strain, rate_problem.state().data());
    EXPECT_NEAR(o.rheology.viscosity * found, target, 1e-12 * target) << "σ̃ = η_r Γ̇ of the rate-controlled problem";
    EXPECT_EQ(o.counts.contacts, held.counts.contacts);
    // Velocities in units a1 γ̇_ref: U/σ̃ under stress control, U/Γ̇ under rate control.
    const Eigen::VectorXd u_stress = run.problem->last_velocities() / held.shear_rate;
    const Eigen::VectorXd& u_rate = rate_problem.last_velocities();
    EXPECT_LT((u_stress - u_rate).lpNorm<Eigen::Infinity>(), 1e-12 * u_rate.lpNorm<Eigen::Infinity>());
  }
  EXPECT_GT(std::abs(rates.back() / rates.front() - 1), 1e-3) << "the rate should change with the microstructure";
}

// A different integrator on the same stress-controlled problem: the strain ∫ γ̇ dt of
// predictor-corrector follows BDF's. The rate jumps by up to 10 % when a contact forms, and a
// fixed step (4e-4 of time, 2e-5 of strain) meets that switch up to one step late, so the
// strain may be off by ~0.1 · 2e-5 over the ~0.02 done: tolerance 1e-3 relative.
TEST(StressControl, predictor_corrector_follows_the_bdf_strain) {
  // Explicit steps need soft springs (k_n = 2e4 is far beyond them). Rows every 0.02 of time
  // (γ̇/γ̇_ref ≈ 0.05).
  const std::vector<std::string> soft = {"contact.kn=500", "run.time=0.4", "run.output_interval=0.02"};
  auto run_with = [&](std::vector<std::string> keys) {
    keys.insert(keys.end(), soft.begin(), soft.end());
    Simulation s(parse_case(kStressControlled, "stress_control.toml", keys), in_memory());
    return run_in_memory(s).series;
  };
  const auto bdf = run_with({"integrator.method=bdf", "integrator.rtol=1e-8", "integrator.atol=1e-11"});
  const auto pc = run_with({"integrator.method=predictor-corrector", "integrator.dt=4e-4"});
  const auto &strain_bdf = bdf.column("strain"), &strain_pc = pc.column("strain");
  ASSERT_EQ(strain_bdf.size(), strain_pc.size());
  ASSERT_GE(strain_bdf.size(), 20u);
  for (std::size_t k = 1; k < strain_bdf.size(); ++k) {
    EXPECT_EQ(pc.column("time")[k], bdf.column("time")[k]) << "rows at the same times, row " << k;
    EXPECT_NEAR(strain_pc[k], strain_bdf[k], 1e-3 * std::abs(strain_bdf[k])) << "row " << k;
  }
  const auto& rate = bdf.column("shear_rate");
  EXPECT_GT(std::abs(rate.back() / rate.front() - 1), 1e-2);  // the rate is free: it changes with the microstructure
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
