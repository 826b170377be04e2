// One contact model for both event modes: a contact that starts again after a brief
// separation starts unstretched with step-through as with exact events (the stretch the
// state still carries is an offset, not a force), and step-through's difference from exact
// events shrinks as rtol tightens.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "integration_fixtures.hpp"

using namespace oobleck;
using namespace oobleck::integration_testing;

namespace {

constexpr double kAi = 1.0, kAj = 1.4;

// The pair on the compressional axis of u = γ̇ z x̂, its gap 1e-4 ā: it has just separated, and
// the shear presses it back into contact at a strain of 1.08e-3 (t_n = 1e-3: the tangential
// stretch it carries, 2e-4 along the in-plane tangent, has decayed to ~1/3 by then). That
// stretch is what a contact that has just opened leaves in the state (it decays on t_n).
Configuration reopened_pair() {
  const Vec3 axis = Vec3(-1, 0, 1).normalized();
  const double gap = 1e-4 * 0.5 * (kAi + kAj);
  const Vec3 pi(10, 10, 10);
  return pair_in_box(kAi, kAj, pi, pi + (kAi + kAj + gap) * axis);
}

ContactHistory carried_stretch() {
  ContactHistory h;
  h.size = 3;
  const Vec3 stretch = 2e-4 * Vec3(1, 0, 1).normalized();
  h.add(pair_id(0, 1, 2), stretch.data());
  return h;
}

struct ContactSeries {
  std::vector<double> tangential_force;  // |F_t| every row (0 while apart)
  std::vector<double> normal_force;
  double onset = -1;                // strain of the first touching row
  double tangential_at_onset = -1;  // |F_t| there
};

constexpr double kRow = 2e-5;
constexpr int kRows = 400;  // a strain of 0.008: the contact forms, sticks and loads up

ContactSeries run_recontact(const std::vector<std::string>& overrides) {
  const CaseParameters c = case_from(sheared_pair_case(1.0), overrides);
  Suspension problem(reopened_pair(), settings_from_case(c), carried_stretch());
  auto integrator = make_integrator(c.integrator, problem, problem.initial_variable());
  ContactSeries out;
  for (int k = 1; k <= kRows; ++k) {
    const double t = problem.initial_variable() + k * kRow;
    integrator->advance(t);
    problem.observe(t, integrator->state().data());
    double ft = 0, fn = 0;
    for (const auto& term : problem.force_balance().terms())
      if (term.touching) ft = term.contact.tangential_force.norm(), fn = term.contact.normal_force;
    if (fn > 0 && out.onset < 0) out.onset = k * kRow, out.tangential_at_onset = ft;
    out.tangential_force.push_back(ft);
    out.normal_force.push_back(fn);
  }
  return out;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::abs(a[k] - b[k]));
  return d;
}

double max_of(const std::vector<double>& a) { return *std::max_element(a.begin(), a.end()); }

std::vector<std::string> bdf(double rtol, const char* events) {
  return {"integrator.method=bdf", fmt::format("integrator.rtol={:g}", rtol),
          fmt::format("integrator.atol={:g}", rtol * 1e-3), std::string("integrator.events=") + events};
}

}  // namespace

TEST(EventModeRecontact, a_contact_that_starts_again_after_a_brief_separation_starts_unstretched) {
  const ContactSeries exact = run_recontact(bdf(1e-8, "exact"));
  const ContactSeries step = run_recontact(bdf(1e-8, "step-through"));
  ASSERT_GT(exact.onset, 0) << "the shear must press the pair back into contact";
  ASSERT_GT(step.onset, 0);
  EXPECT_NEAR(step.onset, exact.onset, 1.5 * kRow);
  // A fresh contact's spring starts from zero: at the first touching row exact events have
  // |F_t| = 2.2e-5 (the slip of that row), against a peak of 3.1e-3 over the window. Carrying
  // the old stretch gave 1.1e-2 there (capped at μ F_n, it slides at once) and differed from
  // exact events by up to 0.35 over the window, at every rtol (measured before the change).
  const double peak = max_of(exact.tangential_force);
  EXPECT_LT(exact.tangential_at_onset, 0.05 * peak) << "exact events zero the history at contact start";
  EXPECT_NEAR(step.tangential_at_onset, exact.tangential_at_onset, 0.05 * peak)
      << "step-through carried the stretch of the last contact into this one";
  // And the whole loading of the contact is the same model.
  EXPECT_LT(max_difference(step.tangential_force, exact.tangential_force), 0.05 * peak)
      << fmt::format("peak |F_t| {:.4g}", peak);
}

// The difference between the event modes is the lag of step-through's switches (up to one
// step): it must shrink with rtol (measured max |ΔF_t| 4.2e-3, 1.9e-4, 2.2e-5), where the
// carried stretch kept it at 0.40, 0.35, 0.35.
TEST(EventModeRecontact, step_through_minus_exact_events_shrinks_with_rtol) {
  std::vector<double> differences;
  for (double rtol : {1e-4, 1e-6, 1e-8}) {
    const ContactSeries exact = run_recontact(bdf(rtol, "exact"));
    const ContactSeries step = run_recontact(bdf(rtol, "step-through"));
    differences.push_back(max_difference(step.tangential_force, exact.tangential_force));
  }
  for (std::size_t k = 1; k < differences.size(); ++k)
    EXPECT_LT(differences[k], 0.5 * differences[k - 1]) << fmt::format(
        "max |ΔF_t| {:.3g}, {:.3g}, {:.3g} at rtol 1e-4, 1e-6, 1e-8", differences[0], differences[1], differences[2]);
}
