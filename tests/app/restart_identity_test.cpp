// Every checkpoint is a true restart point: a run resumed from a checkpoint (after an ordinary
// stop there, or after a stall past it restarted with a larger limit) writes, bit for bit,
// the rows the uninterrupted run writes after that checkpoint, for every integrator and every
// event mode; and the stall counters start afresh at each checkpoint.
#include <gtest/gtest.h>

#include <cmath>

#include "oobleck/io/case_file.hpp"
#include "oobleck/run/simulation.hpp"
#include "app_test_cases.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace oobleck;

namespace {

// Fifty spheres at φ = 0.58 with soft friction: contacts form, slide and break within a strain
// of 0.04, and the pair list rebuilt at the checkpoint of strain 0.04 has as many pairs as
// the one before it, but other pairs (the case the stale Newton block handles got wrong).
const std::string kDenseCase = oobleck::testing::dense_frictional_case("restart_identity");

constexpr double kSplit = 0.04;  // a checkpoint of the uninterrupted run

SimulationOptions options_in(const fs::path& dir) {
  SimulationOptions o;
  o.progress = false;
  o.run_file = dir / "run.h5";
  return o;
}

RunRecord run_to_end(const std::vector<std::string>& sets, const fs::path& dir, int expected_exit = 0) {
  fs::create_directories(dir);
  Simulation s(parse_case(kDenseCase, dir / "case.toml", sets), options_in(dir));
  EXPECT_EQ(s.run(), expected_exit) << s.record().diagnosis;
  return s.record();
}

RunRecord resume_to_end(const fs::path& dir, const std::vector<std::string>& overrides = {}) {
  auto s = Simulation::resume(dir / "run.h5", 0.06, options_in(dir), overrides);
  EXPECT_EQ(s->run(), 0) << s->record().diagnosis;
  return s->record();
}

// Every column but the wall time, bit for bit, from the first row on.
void expect_identical_rows(const RunRecord& whole, const RunRecord& resumed) {
  ASSERT_EQ(whole.series.rows(), resumed.series.rows());
  for (const OutputQuantity& q : kOutputQuantities) {
    if (std::string_view(q.name) == "wall_seconds") continue;
    const auto& a = whole.series.column(q);
    const auto& b = resumed.series.column(q);
    for (std::size_t k = 0; k < a.size(); ++k)
      if (a[k] != b[k] && !(std::isnan(a[k]) && std::isnan(b[k]))) {
        ADD_FAILURE() << q.name << " differs first at strain " << whole.series.column("strain")[k] << ": " << a[k]
                      << " against " << b[k] << " (relative " << std::abs(a[k] - b[k]) / std::abs(a[k]) << ")";
        break;
      }
  }
}

// The largest step count of one checkpoint interval of `whole`: a max_steps just below it
// stalls the run inside that interval, past the checkpoints before it.
long most_steps_between_checkpoints(const RunRecord& whole) {
  const auto& strain = whole.series.column("strain");
  const auto& steps = whole.series.column("steps");
  long most = 0;
  double at_checkpoint = steps[0];
  for (std::size_t k = 1; k < strain.size(); ++k) {
    const double intervals = (strain[k] - strain[0]) / 0.02;
    if (std::abs(intervals - std::round(intervals)) > 1e-9) continue;
    most = std::max(most, static_cast<long>(steps[k] - at_checkpoint));
    at_checkpoint = steps[k];
  }
  return most;
}

struct Method {
  const char* label;
  std::vector<std::string> sets;
};
// gtest prints the parameter after each test's name (ctest lists it): the label, not its bytes.
inline void PrintTo(const Method& m, std::ostream* os) { *os << m.label; }


// Stress control (flow.stress = 1) repeats its rows too (bdf, with and without exact events,
// and the predictor-corrector, measured through the binary), but this case takes 20-40 s per
// run under it: too slow for the unit tests.
const Method kMethods[] = {
    {"bdf", {}},
    {"bdf_default_solves", {"integrator.rhs_tolerance=0", "integrator.newton_tolerance=0"}},
    {"bdf_exact_events", {"integrator.events=exact"}},
    {"bdf_contact_roots", {"integrator.events=contacts"}},
    {"bdf_dae", {"integrator.method=bdf-dae"}},
    {"backward_euler", {"integrator.method=backward-euler", "integrator.dt=5e-4"}},
    {"predictor_corrector", {"integrator.method=predictor-corrector", "integrator.disp_max=1e-3"}},
    {"euler", {"integrator.method=euler", "integrator.dt=1e-4"}},
};

}  // namespace

// One test per integrator, so ctest spreads them over the cores and names the one that differs.
class RestartIdentity : public ::testing::TestWithParam<Method> {};

TEST_P(RestartIdentity, a_run_resumed_from_a_checkpoint_repeats_the_uninterrupted_rows_bit_for_bit) {
  const Method& m = GetParam();
  const fs::path dir = oobleck::testing::temp_dir(std::string("restart_identity_") + m.label);
  const RunRecord whole = run_to_end(m.sets, dir / "whole");
  std::vector<std::string> to_split = m.sets;
  to_split.push_back("run.strain=" + std::to_string(kSplit));
  run_to_end(to_split, dir / "split");
  expect_identical_rows(whole, resume_to_end(dir / "split"));
}

TEST_P(RestartIdentity, a_run_stalled_past_a_checkpoint_and_restarted_with_a_larger_limit_repeats_the_uninterrupted_rows) {
  const Method& m = GetParam();
  const fs::path dir = oobleck::testing::temp_dir(std::string("restart_identity_stall_") + m.label);
  const RunRecord whole = run_to_end(m.sets, dir / "whole");
  std::vector<std::string> stalling = m.sets;
  stalling.push_back("integrator.max_steps=" + std::to_string(most_steps_between_checkpoints(whole) - 1));
  const RunRecord stalled = run_to_end(stalling, dir / "stalled", 3);
  ASSERT_EQ(stalled.status, "failed");
  EXPECT_NE(stalled.diagnosis.find("integrator.max_steps"), std::string::npos) << stalled.diagnosis;
  expect_identical_rows(whole, resume_to_end(dir / "stalled", {"integrator.max_steps=100000000"}));
}

INSTANTIATE_TEST_SUITE_P(EveryIntegrator, RestartIdentity, ::testing::ValuesIn(kMethods),
                         [](const ::testing::TestParamInfo<Method>& info) { return std::string(info.param.label); });

TEST(RestartIdentityLimits, max_steps_counts_the_steps_since_the_last_checkpoint) {
  // 600 fixed steps of 1e-4: one checkpoint interval of 0.06 needs all of them, three of 0.02
  // need 200 each; a limit of 250 stops the first run only (a resumed run could not count the
  // steps before its checkpoint otherwise than from it).
  const fs::path dir = oobleck::testing::temp_dir("restart_identity_max_steps");
  const std::vector<std::string> euler = {"integrator.method=euler", "integrator.dt=1e-4", "integrator.max_steps=250"};
  std::vector<std::string> one_interval = euler;
  one_interval.push_back("run.checkpoint_interval=0.06");
  const RunRecord stalled = run_to_end(one_interval, dir / "one", 3);
  EXPECT_NE(stalled.diagnosis.find("integrator.max_steps = 250 steps taken since the last checkpoint"),
            std::string::npos)
      << stalled.diagnosis;
  const RunRecord finished = run_to_end(euler, dir / "three");
  EXPECT_EQ(finished.status, "finished");
}
