// Step-through holds each contact's stick/slip over a step and decides the next from the one
// before (a sliding contact slides on unless its slip reversed). A pair-list rebuild or a
// checkpoint re-initializes the integrator: the held modes must go on through it, or every
// sliding contact whose stretch trails its growing cone (with `contact.sliding = "relaxed"` the
// stretch relaxes onto the cone in t_n, so it ends each step just inside; the cone model keeps
// it on the cone to the integration error, either side) is decided stuck from the geometry,
// and a run's trajectory depends on where it rebuilt and checkpointed.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "integration_fixtures.hpp"

using namespace oobleck;
using namespace oobleck::integration_testing;

namespace {

// The pressed pair of sliding_contact_test.cpp: gap 0.002 at 160° from the flow axis, μ = 0.1.
// The shear presses it (F_n grows: the cone grows) and it slides until its slip reverses.
Configuration pressed_pair() {
  const double distance = 2.4 + 0.002, angle = 160.0 * std::numbers::pi / 180.0;
  return pair_in_box(1.0, 1.4, Vec3(10, 10, 10), Vec3(10 + distance * std::cos(angle), 10, 10 + distance * std::sin(angle)));
}

// Advances the pair under step-through BDF to `strain`, in its sliding phase.
Integration sliding_pair_at(double strain, const char* sliding) {
  Integration run(pressed_pair(), case_from(sheared_pair_case(0.1),
                                            {"integrator.method=bdf", "integrator.rtol=1e-6", "integrator.atol=1e-9",
                                             "integrator.events=step-through", fmt::format("contact.sliding={}", sliding)}));
  run.integrator->advance(strain);
  return run;
}

// |ξ_t| of the pair over its cone at the last evaluation.
double stretch_over_cone(Integration& run) {
  run.observe();
  const auto& balance = run.problem->force_balance();
  const auto& term = balance.terms().at(0);
  const Vec3 xi(balance.history(0));
  const Vec3 ts = xi - term.geometry.normal * term.geometry.normal.dot(xi);
  return ts.norm() / run.problem->settings().model.contact.cone(term.geometry.gap);
}

void expect_sliding_through_re_initialization(Integration& run, double strain) {
  run.integrator->restart();  // what a pair-list rebuild and a checkpoint do
  EXPECT_EQ(run.problem->modes().at(0), ContactMode::held_slip)
      << fmt::format("strain {}: the re-initialization held the sliding contact stuck", strain);
  run.integrator->advance(strain + 0.01);
  EXPECT_EQ(run.problem->modes().at(0), ContactMode::held_slip) << fmt::format("strain {} + 0.01", strain);
}

}  // namespace

TEST(StepThroughRestart, a_sliding_contact_slides_on_through_a_re_initialization) {
  for (double strain : {0.1, 0.3, 0.5}) {
    Integration run = sliding_pair_at(strain, "relaxed");
    ASSERT_EQ(run.problem->modes().at(0), ContactMode::held_slip) << fmt::format("strain {}: sliding", strain);
    // The geometry alone would call it stuck: the stretch relaxes onto the growing cone from inside.
    ASSERT_LT(stretch_over_cone(run), 1.0) << fmt::format("strain {}", strain);
    expect_sliding_through_re_initialization(run, strain);
  }
}

TEST(StepThroughRestart, a_sliding_stretch_of_the_cone_model_stays_on_its_cone_and_slides_on) {
  for (double strain : {0.1, 0.3, 0.5}) {
    Integration run = sliding_pair_at(strain, "cone");
    ASSERT_EQ(run.problem->modes().at(0), ContactMode::held_slip) << fmt::format("strain {}: sliding", strain);
    // On the cone to BDF's error at rtol 1e-6 (measured 2e-5 inside to 5e-5 beyond).
    EXPECT_NEAR(stretch_over_cone(run), 1.0, 1e-4) << fmt::format("strain {}: on the cone", strain);
    expect_sliding_through_re_initialization(run, strain);
  }
}
