// One model, one limit: on a pair pressed by the shear with a small friction coefficient (its
// cone grows and shrinks with F_n while it slides, sticks after the slip reverses, and slides
// back), every integrator converges to the same sliding law — the sweeping process that the
// fixed steps' projection discretizes (docs/model.md). (On this pair the relaxed model's lag
// changes no force: a sliding force is capped whatever the stretch's norm. The many-body state
// of event_modes_packing_test.cpp tells the two models apart.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "integration_fixtures.hpp"

using namespace oobleck;
using namespace oobleck::integration_testing;

namespace {

constexpr double kRowInterval = 0.01;
constexpr double kEndStrain = 2.5;

Configuration pressed_pair() {
  const double distance = 2.4 + 0.002, angle = 160.0 * std::numbers::pi / 180.0;
  return pair_in_box(1.0, 1.4, Vec3(10, 10, 10),
                     Vec3(10 + distance * std::cos(angle), 10, 10 + distance * std::sin(angle)));
}

// The signed tangential force (along ŷ × n: the pair stays in the flow-gradient plane) at each row.
std::vector<double> tangential_series(const std::vector<std::string>& overrides) {
  Integration run(pressed_pair(), case_from(sheared_pair_case(0.1), overrides));
  std::vector<double> rows;
  const int n = static_cast<int>(std::lround(kEndStrain / kRowInterval));
  for (int k = 1; k <= n; ++k) {
    run.integrator->advance(k * kRowInterval);
    run.observe();
    const auto& terms = run.problem->force_balance().terms();
    const auto& c = terms.at(0).contact;
    rows.push_back(terms[0].touching ? c.tangential_force.dot(Vec3::UnitY().cross(terms[0].geometry.normal)) : 0.0);
  }
  return rows;
}

// Largest row difference relative to the largest |F_t| of the reference, from strain 0.05:
// step-through places the contact start (strain ≈ 0.025) up to a step late at the squeeze
// resistance's jump, its known floor (docs/numerics.md), which the first touching row shows.
double deviation(const std::vector<double>& a, const std::vector<double>& reference) {
  double scale = 0, worst = 0;
  for (double v : reference) scale = std::max(scale, std::abs(v));
  for (std::size_t k = std::lround(0.05 / kRowInterval) - 1; k < a.size(); ++k)
    worst = std::max(worst, std::abs(a[k] - reference[k]));
  return worst / scale;
}

const std::vector<std::string> kExact = {"integrator.method=bdf", "integrator.rtol=1e-9", "integrator.atol=1e-12",
                                         "integrator.events=exact"};

}  // namespace

TEST(OneLimit, every_method_converges_to_the_fixed_steps_sliding_limit_on_a_pressed_pair) {
  const std::vector<double> reference = tangential_series(kExact);
  struct Method {
    const char* what;
    std::vector<std::string> overrides;
  };
  const Method methods[] = {
      {"bdf step-through", {"integrator.method=bdf", "integrator.rtol=1e-9", "integrator.atol=1e-12"}},
      {"bdf contact roots",
       {"integrator.method=bdf", "integrator.rtol=1e-9", "integrator.atol=1e-12", "integrator.events=contacts"}},
      {"bdf-dae", {"integrator.method=bdf-dae", "integrator.rtol=1e-9", "integrator.atol=1e-12"}},
      {"predictor-corrector", {"integrator.method=predictor-corrector", "integrator.dt=1e-5"}},
      {"predictor-corrector lfdem",
       {"integrator.method=predictor-corrector", "integrator.scheme=lfdem", "integrator.disp_max=1e-5"}},
      {"euler", {"integrator.method=euler", "integrator.dt=1e-5"}},
      {"backward-euler", {"integrator.method=backward-euler", "integrator.dt=1e-5"}},
  };
  for (const Method& m : methods) {
    const double d = deviation(tangential_series(m.overrides), reference);
    RecordProperty(m.what, std::to_string(d));
    std::printf("%-28s %.3e\n", m.what, d);
    EXPECT_LT(d, 3e-4) << m.what;  // measured 1.9e-6 (second order) to 1.4e-4 (first order, dt 1e-5)
  }
}
