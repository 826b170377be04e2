// Stalls are failures: integrator.max_steps bounds the steps of every integrator, and a mean
// step below integrator.min_step over a window of steps ends the run; both throw SolverError
// with a diagnosis naming the limit, the strain and the component that limits the step.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "integration_fixtures.hpp"
#include "oobleck/integrators/stall_guard.hpp"
#include "oobleck/util/errors.hpp"

using namespace oobleck;
using namespace oobleck::integration_testing;

namespace {

// The pair of the collision test (apart, pressed into frictional contact at strain ≈ 1.6).
Configuration colliding_pair() { return pair_in_box(1.0, 1.4, Vec3(10, 10, 10), Vec3(7.2, 10.1, 10.8)); }

// The SolverError message of advancing to `strain` with `overrides`, or "" if none was thrown.
std::string stall_message(const std::vector<std::string>& overrides, double strain) {
  Integration run(colliding_pair(), case_from(sheared_pair_case(1.0), overrides));
  try {
    run.integrator->advance(strain);
  } catch (const SolverError& e) {
    return e.what();
  }
  return "";
}

const std::vector<std::vector<std::string>> kEveryMethod = {
    {"integrator.method=bdf"},
    {"integrator.method=bdf-dae"},
    {"integrator.method=euler", "integrator.dt=1e-3"},
    {"integrator.method=predictor-corrector"},
    {"integrator.method=backward-euler", "integrator.dt=1e-3"},
};

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(Stall, max_steps_ends_every_integrator_with_a_solver_error_naming_the_limit) {
  for (auto overrides : kEveryMethod) {
    overrides.push_back("integrator.max_steps=5");
    const std::string m = stall_message(overrides, 1.0);
    SCOPED_TRACE(overrides[0]);
    EXPECT_TRUE(contains(m, "stalled at strain")) << m;
    EXPECT_TRUE(contains(m, "integrator.max_steps = 5")) << m;
    EXPECT_TRUE(contains(m, "displacement") || contains(m, "stretch")) << m;
  }
}

TEST(Stall, the_default_limits_leave_every_integrator_running) {
  for (const auto& overrides : kEveryMethod) {
    SCOPED_TRACE(overrides[0]);
    EXPECT_EQ(stall_message(overrides, 0.5), "");
  }
}

TEST(Stall, max_steps_counts_the_steps_of_every_advance_call_and_spares_a_run_that_ends_on_it) {
  // 40 fixed steps in 4 calls of 10: a limit of 40 ends the run exactly on its last step, 39 stops it.
  for (const long max_steps : {40L, 39L}) {
    Integration run(colliding_pair(), case_from(sheared_pair_case(1.0), {"integrator.method=euler", "integrator.dt=1e-3",
                                                                          "integrator.max_steps=" + std::to_string(max_steps)}));
    std::string m;
    try {
      for (int k = 1; k <= 4; ++k) run.integrator->advance(0.01 * k);
    } catch (const SolverError& e) {
      m = e.what();
    }
    if (max_steps == 40) EXPECT_EQ(m, "");
    else EXPECT_TRUE(contains(m, "integrator.max_steps = 39")) << m;
  }
}

TEST(Stall, a_step_floor_trips_the_window_check_of_bdf) {
  const std::string m =
      stall_message({"integrator.method=bdf", "integrator.rtol=1e-10", "integrator.atol=1e-13", "integrator.min_step=0.01"}, 3.0);
  EXPECT_TRUE(contains(m, "stalled at strain")) << m;
  EXPECT_TRUE(contains(m, "integrator.min_step = 0.01")) << m;
  EXPECT_TRUE(contains(m, "weighted local error")) << m;
  EXPECT_TRUE(contains(m, "displacement") || contains(m, "stretch")) << m;
}

TEST(Stall, a_step_floor_trips_the_window_check_of_predictor_corrector_with_disp_max) {
  const std::string m = stall_message({"integrator.method=predictor-corrector", "integrator.min_step=0.01"}, 3.0);
  EXPECT_TRUE(contains(m, "stalled at strain")) << m;
  EXPECT_TRUE(contains(m, "integrator.min_step = 0.01")) << m;
  EXPECT_TRUE(contains(m, "disp_max")) << m;
  EXPECT_TRUE(contains(m, "displacement") || contains(m, "stretch")) << m;
}

TEST(Stall, bursts_of_tiny_steps_after_reinitializations_do_not_trip_the_window_check_but_a_stall_does) {
  IntegratorParameters p;
  p.min_step = 1e-5;
  StallGuard guard(p, 0.0);
  const auto no_limit = [] { return std::string("nothing"); };
  double t = 0;
  // Every 100 steps a re-initialization: 20 steps of 1e-14, then 80 of 1e-3.
  for (int k = 0; k < 10 * StallGuard::kWindow; ++k) {
    t += (k % 100 < 20) ? 1e-14 : 1e-3;
    ASSERT_NO_THROW(guard.after_step(t, 100.0, "test", no_limit)) << "step " << k;
  }
  // Then every step 1e-12: stopped within two windows.
  long taken = 0;
  try {
    for (; taken < 2 * StallGuard::kWindow; ++taken) guard.after_step(t += 1e-12, 100.0, "test", no_limit);
  } catch (const SolverError& e) {
    EXPECT_TRUE(contains(e.what(), "test stalled at strain")) << e.what();
    EXPECT_TRUE(contains(e.what(), "limited by nothing")) << e.what();
  }
  EXPECT_LT(taken, 2 * StallGuard::kWindow);
}

TEST(Stall, no_strain_progress_over_a_wall_window_ends_every_integrator_naming_the_limit) {
  // A window of 1e-9 s ends after every step, and no step advances the strain by 10.
  for (auto overrides : kEveryMethod) {
    overrides.insert(overrides.end(), {"integrator.stall_seconds=1e-9", "integrator.stall_strain=10"});
    const std::string m = stall_message(overrides, 1.0);
    SCOPED_TRACE(overrides[0]);
    EXPECT_TRUE(contains(m, "stalled at strain")) << m;
    EXPECT_TRUE(contains(m, "integrator.stall_strain = 10")) << m;
    EXPECT_TRUE(contains(m, "displacement") || contains(m, "stretch")) << m;
  }
}

TEST(Stall, the_wall_window_measures_progress_on_its_clock_not_on_the_machine) {
  IntegratorParameters p;
  p.stall_seconds = 10;
  p.stall_strain = 1e-3;
  double now = 0;
  StallGuard guard(p, 0.0, [&] { return now += 1.0; });  // one second per step
  const auto no_limit = [] { return std::string("nothing"); };
  double t = 0;
  for (int k = 0; k < 100; ++k) ASSERT_NO_THROW(guard.after_step(t += 2e-4, 100.0, "test", no_limit)) << k;
  // 2e-4 per step: 2e-3 in every 10 s is enough; then 1e-5 per step is not.
  long taken = 0;
  try {
    for (; taken < 30; ++taken) guard.after_step(t += 1e-5, 100.0, "test", no_limit);
  } catch (const SolverError& e) {
    EXPECT_TRUE(contains(e.what(), "in the last 10 s of wall time")) << e.what();
    EXPECT_TRUE(contains(e.what(), "integrator.stall_seconds = 10 s")) << e.what();
  }
  EXPECT_LT(taken, 20);
  EXPECT_GE(taken, 9);
}

TEST(Stall, the_diagnosis_names_the_pair_and_contact_state_of_a_limiting_stretch) {
  // Pressed into frictional contact by strain 1.7: a stretch component names its pair and state.
  Integration run(colliding_pair(), case_from(sheared_pair_case(1.0), {"integrator.method=bdf"}));
  run.integrator->advance(1.7);
  ASSERT_TRUE(run.observe().counts.contacts == 1);
  const std::string name = run.problem->component_name(run.problem->layout().history(0));
  EXPECT_TRUE(contains(name, "of pair 0-1 (touching")) << name;
}
