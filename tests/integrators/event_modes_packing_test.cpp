// One model for both event modes on a many-body frictional state: BDF step-through minus exact
// events must shrink as rtol tightens (issue 13). On a thickened packing (n = 64, φ = 0.58,
// Z ≈ 4) with the squeeze resistance handed over smoothly at contact onset
// (`contact.dashpot_onset` = 0.01). With LF_DEM's jump there (0) step-through places each onset
// up to a step late at the wrong approach speed, an error rtol does not control, and the
// difference stays ~5e-4 at every rtol (bench/contact_onset.sh, docs/numerics.md).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "app/app_test_cases.hpp"
#include "oobleck/app/simulation.hpp"
#include "oobleck/io/case_file.hpp"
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
dashpot_onset = 0.01
[integrator]
method = "bdf"
[run]
strain = 0.02
output_interval = 0.0005
checkpoint_interval = 1e6
)";

void write(const std::filesystem::path& file, const char* text) { std::ofstream(file) << text; }

std::vector<double> viscosity(const std::filesystem::path& window, const char* events, double rtol) {
  Simulation run(load_case(window, {fmt::format("integrator.events=\"{}\"", events), fmt::format("integrator.rtol={:g}", rtol),
                                    fmt::format("integrator.atol={:g}", rtol * 1e-3)}),
                 oobleck::testing::in_memory());
  EXPECT_EQ(run.run(), 0);
  return run.record().series.column("viscosity");
}

double max_relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) d = std::max(d, std::abs(a[k] - b[k]) / std::abs(b[k]));
  return d;
}

}  // namespace

TEST(PhysicsEventModes, step_through_minus_exact_events_shrinks_with_rtol_on_a_thickened_packing) {
  const auto dir = oobleck::testing::temp_dir("event_modes_packing");
  write(dir / "preshear.toml", kPreshear);
  write(dir / "window.toml", kWindow);
  SimulationOptions o;
  o.progress = false;
  o.run_file = dir / "preshear.h5";
  Simulation preshear(load_case(dir / "preshear.toml"), o);
  ASSERT_EQ(preshear.run(), 0);
  ASSERT_GT(preshear.record().series.column("contacts_per_particle").back(), 3) << "the state must be thickened";

  const std::vector<double> exact = viscosity(dir / "window.toml", "exact", 1e-8);
  // Measured: 1.3e-4 at rtol 1e-4, 9.7e-6 at 1e-6 (4.6e-4 and 5.6e-4 with dashpot_onset = 0).
  const double loose = max_relative_difference(viscosity(dir / "window.toml", "step-through", 1e-4), exact);
  const double tight = max_relative_difference(viscosity(dir / "window.toml", "step-through", 1e-6), exact);
  EXPECT_LT(tight, 0.3 * loose) << fmt::format("max |Δη_r|/η_r {:.3g} at rtol 1e-4, {:.3g} at 1e-6", loose, tight);
  EXPECT_LT(tight, 5e-5);
}
