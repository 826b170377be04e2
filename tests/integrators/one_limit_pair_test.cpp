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

// The line of centres r = x_j − x_i at each row: friction turns and slides the pair, so r
// carries the sliding law, and unlike the stiff stuck spring's force it is well conditioned
// at a stick/slip switch (a switch 1e-6 of strain apart moves F_t by percents, r by 1e-9).
std::vector<Vec3> separation_series(const std::vector<std::string>& overrides) {
  Integration run(pressed_pair(), case_from(sheared_pair_case(0.1), overrides));
  std::vector<Vec3> rows;
  const int n = static_cast<int>(std::lround(kEndStrain / kRowInterval));
  for (int k = 1; k <= n; ++k) {
    run.integrator->advance(k * kRowInterval);
    run.observe();
    rows.push_back(run.problem->force_balance().terms().at(0).geometry.r);
  }
  return rows;
}

// Largest row difference of r, in units of a1.
double deviation(const std::vector<Vec3>& a, const std::vector<Vec3>& reference) {
  double worst = 0;
  for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, (a[k] - reference[k]).norm());
  return worst;
}

const std::vector<std::string> kExact = {"integrator.method=bdf", "integrator.rtol=1e-9", "integrator.atol=1e-12",
                                         "integrator.events=exact"};

}  // namespace

TEST(OneLimit, every_method_converges_to_the_fixed_steps_sliding_limit_on_a_pressed_pair) {
  const std::vector<Vec3> reference = separation_series(kExact);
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
    const double d = deviation(separation_series(m.overrides), reference);
    RecordProperty(m.what, std::to_string(d));
    std::printf("%-28s %.3e\n", m.what, d);
    EXPECT_LT(d, 5e-5) << m.what;  // measured 4e-8 (the second-order fixed steps) to 1.6e-5 (contact roots)
  }
}
