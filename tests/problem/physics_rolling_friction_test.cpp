// A short DST run with the rolling-friction law by BDF and by the predictor-corrector:
// the n = 256 thickened state of the golden guard (tests/regression/data: the LF_DEM file
// D3N256VF0.56Bidi1.4_0.5Cubic_7_.dat sheared to 0.3; the file itself has no contacts
// within 0.005), Γ̇ = 1, k_n = 1e5, μ = 1, μ_r = 0.1, strain 0.005. Both finish, contacts
// carry rolling displacements (some at the cap μ_r F_n), the two integrators agree on the
// mean viscosity of the last half (so the fixed-step disp_max rule sees the rolling rate),
// and the checkpoint stores and re-reads the 6-value history per contact.
#include <gtest/gtest.h>

#include <cmath>

#include "oobleck/io/case_file.hpp"
#include "oobleck/run/simulation.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace oobleck;

namespace {

struct RollingRun {
  RunRecord record;
  int touching = 0, rolling = 0, capped = 0;
};

RollingRun run_rolling(const fs::path& conf, const std::string& integrator) {
  const std::string toml = "name = \"rolling\"\n[system]\nconfiguration = \"" + conf.string() +
                           "\"\n[flow]\nshear_rate = 1\n[contact]\nlaw = \"coulomb_rolling\"\nkn = 1e5\nmu = 1\n"
                           "mu_r = 0.1\nkr = 5e4\n[integrator]\n" +
                           integrator +
                           "[run]\nstrain = 0.005\noutput_interval = 0.0005\nsnapshot_interval = 1\n"
                           "checkpoint_interval = 0.0025\n";
  SimulationOptions o;
  o.write_file = false;
  o.progress = false;
  Simulation sim(parse_case(toml, "rolling.toml"), o);
  RollingRun r;
  EXPECT_EQ(sim.run(), 0) << integrator;
  r.record = sim.record();
  // Assemble the final state (the run may end on a pair-list rebuild).
  std::vector<double> y = sim.integrator().state();
  (void)sim.suspension().observe(sim.integrator().time(), y.data());
  const ForceBalance& fb = sim.suspension().force_balance();
  for (std::size_t s = 0; s < fb.terms().size(); ++s) {
    if (!fb.terms()[s].touching) continue;
    ++r.touching;
    r.rolling += Vec3(fb.history(s) + 3).norm() > 0;
    r.capped += fb.terms()[s].contact.rolling_capped;
  }
  return r;
}

double mean_viscosity(const RunRecord& r) {
  const auto& eta = r.series.column("viscosity");
  double sum = 0;
  for (std::size_t k = eta.size() / 2; k < eta.size(); ++k) sum += eta[k];
  return sum / static_cast<double>(eta.size() - eta.size() / 2);
}

}  // namespace

TEST(PhysicsRollingFriction, dst_case_runs_with_bdf_and_predictor_corrector) {
  const fs::path conf = oobleck::testing::source_dir() / "tests" / "regression" / "data" / "n256_thickened.dat";
  const RollingRun bdf = run_rolling(conf, "method = \"bdf\"\nrtol = 1e-3\natol = 1e-6\n");
  const RollingRun pc = run_rolling(conf, "method = \"predictor-corrector\"\ndisp_max = 1e-3\n");
  for (const RollingRun* r : {&bdf, &pc}) {
    const auto& strain = r->record.series.column("strain");
    EXPECT_NEAR(strain.back() - strain.front(), 0.005, 1e-12);
    EXPECT_GT(r->touching, 100);
    EXPECT_GT(r->rolling, r->touching / 2) << "touching pairs must carry rolling displacements";
    EXPECT_GT(r->capped, 0) << "some rolling springs must reach μ_r F_n";
    ASSERT_TRUE(r->record.checkpoint);
    EXPECT_EQ(r->record.checkpoint->history.size, 6u);
    EXPECT_GT(r->record.checkpoint->history.pairs(), 0u);
  }
  const double eta_bdf = mean_viscosity(bdf.record), eta_pc = mean_viscosity(pc.record);
  EXPECT_TRUE(std::isfinite(eta_bdf) && eta_bdf > 1);
  // Measured: 4e-5 apart (1625.38, 1625.44). Before the disp_max rule counted the rolling
  // rate (LF_DEM's dt rule does) the predictor-corrector was 2.7 % low at this disp_max.
  EXPECT_NEAR(eta_pc / eta_bdf, 1.0, 1e-3) << "BDF " << eta_bdf << ", predictor-corrector " << eta_pc;
  // The checkpoint's 6 values per contact survive the run file.
  const fs::path file = oobleck::testing::temp_dir("rolling_checkpoint") / "run.h5";
  write_run_file(file, bdf.record);
  const RunRecord back = read_run_file(file);
  ASSERT_TRUE(back.checkpoint);
  EXPECT_EQ(back.checkpoint->history.size, 6u);
  EXPECT_EQ(back.checkpoint->history.ids, bdf.record.checkpoint->history.ids);
  EXPECT_EQ(back.checkpoint->history.values, bdf.record.checkpoint->history.values);
}
