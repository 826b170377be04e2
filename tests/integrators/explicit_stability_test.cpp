// Explicit methods know their stability limit: the stiffest contact's relaxation time matches
// the hand-derived value for one pair (spring against dashpot and drag, tangential spring
// against drag), the disp_max rule is capped at half of it unless integrator.stability_cap =
// false, and a growing step-to-step oscillation ends the run with a diagnosis.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "integration_fixtures.hpp"
#include "oobleck/integrators/fixed_step.hpp"
#include "oobleck/integrators/stall_guard.hpp"
#include "oobleck/util/errors.hpp"

using namespace oobleck;
using namespace oobleck::integration_testing;

namespace {

// Radii 1 and 1.4 overlapping by 0.01, no stretch yet (stuck), no lubrication: drags and the dashpot only.
Configuration pressed_pair() { return pair_in_box(1.0, 1.4, Vec3(10, 10, 10), Vec3(12.39, 10, 10)); }

ContactRelaxation stiffest_after_one_evaluation(const std::vector<std::string>& overrides) {
  Suspension problem(pressed_pair(), settings_from_case(case_from(sheared_pair_case(1.0), overrides)));
  std::vector<double> y = problem.state(), ydot(y.size());
  problem.rhs(0.0, y.data(), ydot.data());
  return problem.stiffest_contact();
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

constexpr double kMeanRadius = 1.2, kReducedRadius = 1.0 * 1.4 / 2.4;

}  // namespace

TEST(StiffestContact, a_stuck_pair_is_limited_by_its_tangential_spring_against_the_drags_by_hand) {
  // Unit tangential force pair with torques a_i n×e, a_j n×e: slip mobility 1/a_i + 1/a_j from
  // translation plus a²/(4a³/3) per sphere from rotation, (7/4)(1/a_i + 1/a_j) = 3 here.
  const double rate = 5e3 * kMeanRadius * 1.75 * (1.0 + 1.0 / 1.4);
  const ContactRelaxation r = stiffest_after_one_evaluation({"hydrodynamics.lubrication=none"});
  EXPECT_NEAR(r.time, 1.0 / rate, 1e-12 / rate);
  EXPECT_TRUE(contains(r.contact, "pair 0-1 (touching, stuck): tangential spring")) << r.contact;
}

TEST(StiffestContact, without_a_tangential_spring_the_normal_spring_against_dashpot_and_drags_limits_by_hand) {
  // k_n ā δ = (ζ_n + a_red) dδ/dt relaxed: τ = (ζ_n + a_red)/(k_n ā) (model.md's isolated-pair
  // time), ζ_n = 8 k_n t_n a_i²a_j²/(a_i+a_j)³ = 1.1343 k_n t_n here (LF_DEM's dashpot).
  const double zeta = 8 * 1e4 * 1e-3 * 1.4 * 1.4 / (2.4 * 2.4 * 2.4);
  const double time = (zeta + kReducedRadius) / (1e4 * kMeanRadius);
  const ContactRelaxation r = stiffest_after_one_evaluation({"hydrodynamics.lubrication=none", "contact.kt=0"});
  EXPECT_NEAR(r.time, time, 1e-12 * time);
  EXPECT_TRUE(contains(r.contact, "normal spring against the dashpot")) << r.contact;
}

TEST(StiffestContact, tangential_lubrication_slows_the_tangential_mode_and_a_pair_apart_has_no_limit) {
  const ContactRelaxation dry = stiffest_after_one_evaluation({"hydrodynamics.lubrication=none"});
  const ContactRelaxation lubricated = stiffest_after_one_evaluation({});
  EXPECT_GT(lubricated.time, dry.time);
  Suspension apart(pair_in_box(1.0, 1.4, Vec3(10, 10, 10), Vec3(13, 10, 10)),
                   settings_from_case(case_from(sheared_pair_case(1.0))));
  std::vector<double> y = apart.state(), ydot(y.size());
  apart.rhs(0.0, y.data(), ydot.data());
  EXPECT_TRUE(std::isinf(apart.stiffest_contact().time));
}

TEST(StabilityCap, caps_the_disp_max_rule_at_half_the_stiffest_relaxation_time_unless_switched_off) {
  const double tau = stiffest_after_one_evaluation({}).time;
  const auto first_steps = [&](const std::vector<std::string>& more) {
    std::vector<std::string> overrides{"integrator.method=predictor-corrector", "integrator.disp_max=1"};
    overrides.insert(overrides.end(), more.begin(), more.end());
    Integration run(pressed_pair(), case_from(sheared_pair_case(1.0), overrides));
    run.integrator->advance(1e-4);
    return std::pair{run.integrator->stats().steps, run.integrator->last_step()};
  };
  // The plain rule: disp_max / speed ≈ 5e-3 > 1e-4, one step onto the output strain.
  EXPECT_EQ(first_steps({"integrator.stability_cap=false"}).first, 1);
  const auto [steps, last] = first_steps({});
  EXPECT_EQ(steps, static_cast<long>(std::ceil(1e-4 / (kStabilityFraction * tau))));
  EXPECT_LE(last, kStabilityFraction * tau * (1 + 1e-12));
  // The step diagnosis names the cap and the pair that sets it.
  Integration run(pressed_pair(),
                  case_from(sheared_pair_case(1.0), {"integrator.method=euler", "integrator.max_steps=2"}));
  try {
    run.integrator->advance(1e-3);
    ADD_FAILURE() << "max_steps = 2 did not stop the run";
  } catch (const SolverError& e) {
    EXPECT_TRUE(contains(e.what(), "integrator.stability_cap: 0.5 x the relaxation time")) << e.what();
    EXPECT_TRUE(contains(e.what(), "pair 0-1 (touching, stuck)")) << e.what();
  }
}

TEST(GrowingOscillation, flags_an_alternating_growing_component_and_spares_decay_drift_and_round_off) {
  const auto steps_until_flagged = [](double factor, double start, double drift) {
    GrowingOscillation watch;
    std::vector<double> y{0.0, 1.0}, before;
    double increment = start;
    for (int k = 1; k <= 40; ++k) {
      before = y;
      y[0] += increment;
      y[1] += drift;
      increment *= factor;
      if (const auto c = watch.after_step(before, y)) return *c == 0 ? k : -k;
    }
    return 0;
  };
  // An unstable explicit step: the increment multiplies by 1 − λdt < −1 each step.
  EXPECT_EQ(steps_until_flagged(-3.0, 1e-6, 1e-4), GrowingOscillation::kSteps + 1);
  EXPECT_EQ(steps_until_flagged(-0.5, 1e-3, 1e-4), 0);  // stable ringing decays
  EXPECT_EQ(steps_until_flagged(3.0, 1e-6, 1e-4), 0);   // growth without alternation is motion
  EXPECT_EQ(steps_until_flagged(-1.5, 1e-30, 0), 0);    // round-off: 1e-30 x 1.5^40 < 1e-12
}

TEST(GrowingOscillation, an_explicit_step_far_beyond_the_tangential_limit_ends_with_a_diagnosis) {
  // μ = 1e3: the cone never caps the stretch; the normal mode (τ ≈ 1e-3) is stable at dt = 4e-4,
  // the tangential one (τ ≈ 2e-5 with lubrication) is not: |1 − dt/τ| ≈ 20 per step.
  Integration run(pressed_pair(), case_from(sheared_pair_case(1e3), {"integrator.method=euler", "integrator.dt=4e-4"}));
  std::string m;
  try {
    run.integrator->advance(0.02);
  } catch (const SolverError& e) {
    m = e.what();
  }
  EXPECT_TRUE(contains(m, "euler unstable at strain")) << m;
  EXPECT_TRUE(contains(m, "alternates in sign with growing amplitude")) << m;
  EXPECT_TRUE(contains(m, "pair 0-1 (touching")) << m;
}
