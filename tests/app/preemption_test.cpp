// Preemption-safe runs: a signal (SIGTERM/SIGINT) checkpoints the state of the last complete
// step before exit 130, and run.checkpoint_wall checkpoints the state reached every N wall
// seconds without changing the run's own series; a restart from either goes on to within
// a measured tolerance of the uninterrupted series (not bit for bit: the uninterrupted run did not
// re-initialize its integrator there, and without exact events it re-decides stick/slip).
// Signals are raised from the between-steps hook, and once by kill -TERM on the binary.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "oobleck/io/case_file.hpp"
#include "oobleck/run/simulation.hpp"
#include "oobleck/util/errors.hpp"
#include "oobleck/util/interrupt.hpp"
#include "app_test_cases.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace oobleck;

namespace {

// The restart-identity case: fifty spheres at φ = 0.58, contacts forming, sliding and
// breaking over a strain of 0.06, checkpoints every 0.02.
const std::string kDenseCase = oobleck::testing::dense_frictional_case("preemption");

constexpr double kStopAfter = 0.03;  // the hook stops or copies the run at the first step past this strain
// Bounds on the largest relative departure of η_r of a run resumed from a checkpoint at a step
// from the uninterrupted run, over the rows after it (docs/reliability.md). Measured on this
// case (docs/reliability.md): exact events 3.5e-6, contact roots 1.0e-5, stepping through 4.6e-4,
// predictor-corrector 8.1e-5, backward Euler 4e-15. Every method keeps its held contact modes in
// the checkpoint; what differs is the integrator's memory (BDF's order and history, the solvers'
// warm starts), which the uninterrupted run did not restart there.
constexpr double kExactEventsTolerance = 1e-5;
constexpr double kStepThroughTolerance = 5e-3;
constexpr double kOneStepTolerance = 1e-12;  // backward Euler at a fixed dt: nothing but warm starts differ
// A real kill -TERM lands at whatever step the machine reached (no hook). The resumed rows are
// a perturbed trajectory of a chaotic flow: the departure grows with the strain after the
// signal, as that of a run at rtol/10 does, and reaches the size of η_r's own fluctuations
// within ~0.2 of strain (bench/preemption_departure.sh: n = 64 thickened, 1.2e-3 to 1.0e-2 in
// the first 0.05, O(1) after 0.2). So rows are bounded only over the first 0.05 of strain
// after the checkpoint (docs/reliability.md, Preemption). A resume from the wrong state departs
// by O(1) at once.
constexpr double kSignalAnywhereTolerance = 3e-2;
constexpr double kSignalAnywhereSpan = 0.05;

SimulationOptions options_in(const fs::path& dir) {
  SimulationOptions o;
  o.progress = false;
  o.run_file = dir / "run.h5";
  return o;
}

RunRecord run_to_end(const std::vector<std::string>& sets, const fs::path& dir) {
  fs::create_directories(dir);
  Simulation s(parse_case(kDenseCase, dir / "case.toml", sets), options_in(dir));
  EXPECT_EQ(s.run(), 0) << s.record().diagnosis;
  return s.record();
}

RunRecord resume_to_end(const fs::path& dir) {
  auto s = Simulation::resume(dir / "run.h5", std::nullopt, options_in(dir));
  EXPECT_EQ(s->run(), 0) << s->record().diagnosis;
  return s->record();
}

bool at_strain_checkpoint(double strain) {
  const double k = strain / 0.02;
  return std::abs(k - std::round(k)) < 1e-9;
}

// Rows before `from` bit for bit, η_r after it (up to from + span) to `tolerance`; returns the
// largest relative departure there.
double compare_rows(const RunRecord& whole, const RunRecord& resumed, double from, double tolerance,
                    double span = INFINITY) {
  EXPECT_EQ(whole.series.rows(), resumed.series.rows());
  if (whole.series.rows() != resumed.series.rows()) return INFINITY;
  const auto& strain = whole.series.column("strain");
  EXPECT_EQ(strain, resumed.series.column("strain"));
  const auto& a = whole.series.column("viscosity");
  const auto& b = resumed.series.column("viscosity");
  double worst = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double departure = std::abs(a[k] - b[k]) / std::abs(a[k]);
    if (std::getenv("OOBLECK_PRINT_DEPARTURES")) std::printf("  strain %.4f departure %.3g\n", strain[k], departure);
    if (strain[k] <= from) EXPECT_EQ(a[k], b[k]) << "row " << k << " before the checkpoint";
    else if (strain[k] <= from + span) worst = std::max(worst, departure);
  }
  EXPECT_LE(worst, tolerance);
  return worst;
}

struct Method {
  const char* label;
  std::vector<std::string> sets;
  double tolerance;
};

const Method kMethods[] = {
    {"bdf", {}, kStepThroughTolerance},
    {"bdf_exact_events", {"integrator.events=exact"}, kExactEventsTolerance},
    {"bdf_contact_roots", {"integrator.events=contacts"}, kStepThroughTolerance},
    {"backward_euler", {"integrator.method=backward-euler", "integrator.dt=5e-4"}, kOneStepTolerance},
    {"predictor_corrector", {"integrator.method=predictor-corrector", "integrator.disp_max=1e-3"},
     kStepThroughTolerance},
};

}  // namespace

TEST(Preemption, a_signal_checkpoints_the_last_step_and_the_restart_finishes_within_tolerance) {
  for (const Method& m : kMethods) {
    SCOPED_TRACE(m.label);
    const fs::path dir = oobleck::testing::temp_dir(std::string("preemption_signal_") + m.label);
    const RunRecord whole = run_to_end(m.sets, dir / "whole");
    fs::create_directories(dir / "cut");
    SimulationOptions o = options_in(dir / "cut");
    double signalled_at = -1;
    // As SIGTERM's handler does, between two steps: deterministic where a real signal is not.
    Simulation* running = nullptr;
    o.between_steps = [&] {
      if (signalled_at < 0 && running->integrator().time() > kStopAfter) {
        signalled_at = running->integrator().time();
        request_interrupt();
      }
    };
    Simulation hooked(parse_case(kDenseCase, dir / "cut" / "case.toml", m.sets), o);
    running = &hooked;
    const int code = hooked.run();
    clear_interrupt();
    ASSERT_EQ(code, 130);
    const RunRecord partial = read_run_file(dir / "cut" / "run.h5");
    EXPECT_EQ(partial.status, "interrupted");
    ASSERT_TRUE(partial.checkpoint);
    EXPECT_EQ(partial.checkpoint->strain, signalled_at);  // the last complete step, not the last strain checkpoint
    EXPECT_GT(partial.checkpoint->strain, 0.02);
    EXPECT_FALSE(at_strain_checkpoint(partial.checkpoint->strain));
    EXPECT_EQ(partial.checkpoint->rows, partial.series.rows());
    const double departure = compare_rows(whole, resume_to_end(dir / "cut"), partial.checkpoint->strain, m.tolerance);
    std::printf("[ %s ] resumed from the signal at strain %.6g: eta_r departs by %.3g at most\n", m.label,
                signalled_at, departure);
  }
}

TEST(Preemption, wall_clock_checkpoints_leave_the_series_unchanged_and_restart_within_tolerance) {
  const fs::path dir = oobleck::testing::temp_dir("preemption_wall");
  const RunRecord plain = run_to_end({}, dir / "plain");
  // A clock that ticks one second per reading (about one per step): a checkpoint every 40 readings.
  double clock = 0;
  SimulationOptions o = options_in(dir / "walled");
  o.wall_clock = [&] { return clock += 1; };
  fs::create_directories(dir / "walled");
  std::optional<Simulation> walled;
  bool copied = false;
  double copied_at = -1;
  o.between_steps = [&] {  // the file as a kill -9 past strain 0.03 would leave it
    if (!copied && walled->integrator().time() > kStopAfter) {
      copied = true;
      copied_at = walled->integrator().time();
      fs::create_directories(dir / "copy");  // the run folder: run.h5 and its snapshot files
      fs::copy_file(dir / "walled" / "run.h5", dir / "copy" / "run.h5");
      fs::copy(dir / "walled" / "run_snapshots", dir / "copy" / "run_snapshots", fs::copy_options::recursive);
    }
  };
  walled.emplace(parse_case(kDenseCase, dir / "walled" / "case.toml", {"run.checkpoint_wall=40"}), o);
  ASSERT_EQ(walled->run(), 0);
  // Checkpoints without re-initializing the integrator: the run's rows are those of the plain run.
  ASSERT_EQ(plain.series.rows(), walled->record().series.rows());
  for (const OutputQuantity& q : kOutputQuantities)
    if (std::string_view(q.name) != "wall_seconds")
      for (std::size_t k = 0; k < plain.series.rows(); ++k) {
        const double a = plain.series.column(q)[k], b = walled->record().series.column(q)[k];
        if (!(std::isnan(a) && std::isnan(b))) {
          ASSERT_EQ(a, b) << q.name << " row " << k;
        }
      }
  ASSERT_TRUE(copied);
  const RunRecord copy = read_run_file(dir / "copy" / "run.h5");
  ASSERT_TRUE(copy.checkpoint);
  EXPECT_GT(copy.checkpoint->strain, 0.02);  // past the last strain checkpoint
  EXPECT_LT(copy.checkpoint->strain, copied_at);
  EXPECT_FALSE(at_strain_checkpoint(copy.checkpoint->strain));
  const double departure =
      compare_rows(plain, resume_to_end(dir / "copy"), copy.checkpoint->strain, kStepThroughTolerance);
  std::printf("resumed from the wall checkpoint at strain %.6g: eta_r departs by %.3g at most\n",
              copy.checkpoint->strain, departure);
}

TEST(Preemption, checkpoint_wall_must_be_positive) {
  for (const char* bad : {"run.checkpoint_wall=0", "run.checkpoint_wall=-5"}) {
    try {
      parse_case(kDenseCase, "case.toml", {bad});
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("checkpoint_wall"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(parse_case(kDenseCase, "case.toml", {"run.checkpoint_wall=600"}).run.checkpoint_wall, 600.0);
  EXPECT_FALSE(parse_case(kDenseCase, "case.toml").run.checkpoint_wall.has_value());
}

// Found by the hostile pass: run.checkpoint_wall = 1e-9 was accepted (> 0) and the run checkpointed at
// strain 0 forever: the checkpoint due at the first step is not taken there, and was due again at once.
TEST(Preemption, checkpoint_wall_below_a_second_is_refused_and_a_due_checkpoint_waits_for_a_step) {
  for (const char* bad : {"run.checkpoint_wall=1e-9", "run.checkpoint_wall=0.5"}) {
    try {
      parse_case(kDenseCase, "case.toml", {bad});
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("run.checkpoint_wall = "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("(accepted: >= 1"), std::string::npos) << e.what();
    }
  }
  // A clock that jumps 10 s at every reading (a stopped or swapped-out process) makes every poll due.
  const fs::path dir = oobleck::testing::temp_dir("wall_every_poll");
  SimulationOptions o = options_in(dir);
  double clock = 0;
  long polls = 0;
  o.wall_clock = [&] { return clock += 10; };
  o.between_steps = [&] {
    if (++polls > 200000) request_interrupt();  // stuck (the run would never end): stop it
  };
  const fs::path case_file = oobleck::testing::write_smooth_case(dir);
  Simulation s(load_case(case_file, {"run.checkpoint_wall=1", "run.strain=0.02"}), o);
  EXPECT_EQ(s.run(), 0) << polls << " polls";
  clear_interrupt();
  EXPECT_EQ(s.record().status, "finished");
  EXPECT_NEAR(s.record().series.column("strain").back(), 0.02, 1e-12);
}

TEST(Preemption, kill_term_on_the_binary_checkpoints_there_and_restart_records_a_second_segment) {
  const fs::path dir = oobleck::testing::temp_dir("preemption_kill_term");
  const fs::path case_file = dir / "case.toml";
  // One strain checkpoint only (at the start): any later checkpoint is the signal's.
  std::ofstream(case_file) << kDenseCase;
  const std::vector<std::string> sets = {"--set", "run.strain=0.2", "--set", "run.checkpoint_interval=1"};
  std::vector<std::string> whole_args = {"run", case_file.string(), "--out", (dir / "whole").string(), "--quiet"};
  whole_args.insert(whole_args.end(), sets.begin(), sets.end());
  ASSERT_EQ(oobleck::testing::run_binary(whole_args), 0);
  std::vector<std::string> cut_args = {"run", case_file.string(), "--out", (dir / "cut").string(), "--quiet"};
  cut_args.insert(cut_args.end(), sets.begin(), sets.end());
  int pid = 0;
  oobleck::testing::run_binary(cut_args, false, &pid);
  const fs::path cut = dir / "cut" / "run.h5";
  for (int k = 0; k < 400; ++k) {  // rows are in memory only: wait for the first file, then a bit
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    if (fs::exists(cut)) break;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  if (WEXITSTATUS(status) == 0) GTEST_SKIP() << "the run finished before the signal arrived";
  ASSERT_EQ(WEXITSTATUS(status), 130);
  const RunRecord partial = read_run_file(cut);
  EXPECT_EQ(partial.status, "interrupted");
  ASSERT_TRUE(partial.checkpoint);
  EXPECT_GT(partial.checkpoint->strain, 0);  // the signal's, past the only strain checkpoint
  ASSERT_TRUE(partial.provenance);
  ASSERT_EQ(partial.provenance->segments.size(), 1u);
  EXPECT_EQ(partial.provenance->last().status, "interrupted");
  EXPECT_NE(partial.provenance->first().command.find("run.checkpoint_interval=1"), std::string::npos);
  ASSERT_EQ(oobleck::testing::run_binary({"restart", cut.string(), "--quiet"}), 0);
  const RunRecord whole = read_run_file(dir / "whole" / "run.h5");
  const RunRecord resumed = read_run_file(cut);
  EXPECT_EQ(resumed.status, "finished");
  compare_rows(whole, resumed, partial.checkpoint->strain, kSignalAnywhereTolerance, kSignalAnywhereSpan);
  ASSERT_TRUE(resumed.provenance);
  ASSERT_EQ(resumed.provenance->segments.size(), 2u);
  const RunSegment& first = resumed.provenance->segments[0];
  const RunSegment& second = resumed.provenance->segments[1];
  EXPECT_EQ(first.status, "interrupted");
  EXPECT_EQ(second.status, "finished");
  EXPECT_NEAR(second.start_strain, partial.checkpoint->strain - partial.start_strain, 1e-15);
  EXPECT_NEAR(second.end_strain, 0.2, 1e-12);
  EXPECT_NE(second.command.find("restart"), std::string::npos) << second.command;
  EXPECT_FALSE(second.ended.empty());
}
