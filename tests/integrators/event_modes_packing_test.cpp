// One model for every event mode on a many-body frictional state: BDF step-through (and
// step-through with contact roots) minus exact events must shrink as rtol tightens (issue 13),
// and exact events and LF_DEM's fixed step converge to one limit (issue 24).
// On a thickened packing (n = 64, φ = 0.58, Z ≈ 4). With the squeeze resistance handed over
// smoothly at contact onset (`contact.dashpot_onset` = 0.01) plain step-through converges; with
// LF_DEM's jump there (0) it places each contact start and end up to a step late at the wrong
// approach speed, an error rtol does not control (1-2e-4 at every rtol), and the contact roots
// (`events = "contacts"`) end a step there instead (bench/contact_onset.sh, docs/numerics.md).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "app/app_test_cases.hpp"
#include "oobleck/io/case_file.hpp"
#include "oobleck/run/simulation.hpp"
#include "test_support.hpp"

using namespace oobleck;

namespace {

constexpr const char* kPreshear = R"(name = "preshear"
[system]
n = 64
phi = 0.58
seed = 3
[flow]
shear_rate = 1.0
[contact]
kn = 1e4
mu = 1.0
[integrator]
method = "bdf"
rtol = 1e-3
atol = 1e-6
[run]
strain = 0.3
output_interval = 0.01
checkpoint_interval = 1e6
)";

constexpr const char* kWindow = R"(name = "window"
[system]
configuration = "preshear.h5"
[flow]
shear_rate = 1.0
[contact]
kn = 1e4
mu = 1.0
[integrator]
method = "bdf"
[run]
strain = 0.02
output_interval = 0.0005
checkpoint_interval = 1e6
)";

void write(const std::filesystem::path& file, const char* text) { std::ofstream(file) << text; }

std::vector<double> viscosity(const std::filesystem::path& window, double dashpot_onset, const char* events,
                              double rtol) {
  Simulation run(load_case(window, {fmt::format("contact.dashpot_onset={:g}", dashpot_onset),
                                    fmt::format("integrator.events=\"{}\"", events), fmt::format("integrator.rtol={:g}", rtol),
                                    fmt::format("integrator.atol={:g}", rtol * 1e-3)}),
                 oobleck::testing::in_memory());
  EXPECT_EQ(run.run(), 0);
  return run.record().series.column("viscosity");
}

std::vector<double> viscosity_with(const std::filesystem::path& window, const std::vector<std::string>& overrides) {
  Simulation run(load_case(window, overrides), oobleck::testing::in_memory());
  EXPECT_EQ(run.run(), 0);
  return run.record().series.column("viscosity");
}

double max_relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) d = std::max(d, std::abs(a[k] - b[k]) / std::abs(b[k]));
  return d;
}

// The thickened state, sheared once for both tests.
class PhysicsEventModes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = oobleck::testing::temp_dir("event_modes_packing");
    write(dir_ / "preshear.toml", kPreshear);
    write(dir_ / "window.toml", kWindow);
    SimulationOptions o;
    o.progress = false;
    o.run_file = dir_ / "preshear.h5";
    Simulation preshear(load_case(dir_ / "preshear.toml"), o);
    ASSERT_EQ(preshear.run(), 0);
    ASSERT_GT(preshear.record().series.column("contacts_per_particle").back(), 3) << "the state must be thickened";
  }
  static std::filesystem::path window() { return dir_ / "window.toml"; }
  static inline std::filesystem::path dir_;
};

}  // namespace

TEST_F(PhysicsEventModes, step_through_minus_exact_events_shrinks_with_rtol_on_a_thickened_packing) {
  const std::vector<double> exact = viscosity(window(), 0.01, "exact", 1e-8);
  // Measured on this state (the cone model): 7.2e-5 at rtol 1e-3, 1.7e-5 at 1e-4, 4.2e-6 at 1e-6,
  // then 3-5e-6 down to 1e-8 (the reference itself is 1.6e-6 from exact events at 1e-9). With the
  // relaxed model: 4.0e-5 at 1e-4, 8.7e-6 at 1e-6 (2.0e-4 and 1.2e-4 with dashpot_onset = 0).
  const double loose = max_relative_difference(viscosity(window(), 0.01, "step-through", 1e-3), exact);
  const double tight = max_relative_difference(viscosity(window(), 0.01, "step-through", 1e-6), exact);
  EXPECT_LT(tight, 0.3 * loose) << fmt::format("max |Δη_r|/η_r {:.3g} at rtol 1e-3, {:.3g} at 1e-6", loose, tight);
  EXPECT_LT(tight, 5e-5);
}

TEST_F(PhysicsEventModes, contact_roots_minus_exact_events_shrinks_with_rtol_at_lfdem_contact_onset) {
  const std::vector<double> exact = viscosity(window(), 0, "exact", 1e-8);
  // Measured: 4.5e-5 at rtol 1e-4, 3.0e-6 at 1e-5 (plain step-through 5.1e-4 at 1e-6). At rtol
  // 1e-6 and 1e-7 one event near strain 0.0035 keeps it at 1.5e-5 on this state (on the state of
  // bench/contact_onset.sh it goes on falling: 2.3e-6 at 1e-6, 8.5e-7 at 1e-7).
  const double loose = max_relative_difference(viscosity(window(), 0, "contacts", 1e-4), exact);
  const double tight = max_relative_difference(viscosity(window(), 0, "contacts", 1e-5), exact);
  EXPECT_LT(tight, 0.3 * loose) << fmt::format("max |Δη_r|/η_r {:.3g} at rtol 1e-4, {:.3g} at 1e-5", loose, tight);
  EXPECT_LT(tight, 1e-5);
}

// One model, one limit (docs/model.md): exact events' tight run and LF_DEM's own fixed step at a
// fine disp_max converge to the same η_r on this state; the relaxed sliding model, whose stretch
// lags a moving cone by t_n, converges elsewhere. Measured on the CLI's pre-shear of this state
// (window 0.02, largest row): exact events at rtol 1e-7 2.1e-5, at 1e-8 2.9e-6 (the fixed step at
// disp_max 3e-6 is 1.0e-6 from 1e-5); relaxed, 4.8e-4 (before LF_DEM's dashpot).
TEST_F(PhysicsEventModes, exact_events_and_the_lfdem_fixed_step_share_one_limit_and_the_relaxed_model_does_not) {
  const std::vector<std::string> exact = {"integrator.events=exact", "integrator.rtol=1e-8", "integrator.atol=1e-11"};
  const std::vector<double> fixed_step = viscosity_with(
      window(), {"integrator.method=predictor-corrector", "integrator.scheme=lfdem", "integrator.disp_max=1e-5"});
  const double cone = max_relative_difference(viscosity_with(window(), exact), fixed_step);
  std::vector<std::string> relaxed_exact = exact;
  relaxed_exact.push_back("contact.sliding=relaxed");
  const double relaxed = max_relative_difference(viscosity_with(window(), relaxed_exact), fixed_step);
  EXPECT_LT(cone, 2e-5) << fmt::format("cone {:.3g}, relaxed {:.3g}", cone, relaxed);
  EXPECT_GT(relaxed, 10 * cone) << fmt::format("cone {:.3g}, relaxed {:.3g}", cone, relaxed);
}
