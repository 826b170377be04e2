// Every failure is recorded (issue 27, item 5): an exception of any kind after run.h5 exists
// marks it failed with a diagnosis; intervals a run cannot honour are bad input (exit 2), not
// solver failures; a stop signal from the first instruction of main is exit 130.
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "app_test_cases.hpp"
#include "bounded_outcome.hpp"
#include "oobleck/io/case_file.hpp"
#include "oobleck/io/run_record.hpp"
#include "oobleck/run/simulation.hpp"
#include "oobleck/util/errors.hpp"
#include "test_support.hpp"

extern char** environ;

using namespace oobleck;
namespace fs = std::filesystem;
using oobleck::testing::run_binary;

namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string case_error(const fs::path& file, const std::vector<std::string>& sets) {
  try {
    load_case(file, sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// The binary started with SIGTERM blocked, then sent SIGTERM at once: it is pending when main begins.
int exit_code_of_a_pending_sigterm(const std::vector<std::string>& args) {
  std::vector<std::string> words = {OOBLECK_BINARY};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t blocked;
  sigemptyset(&blocked);
  sigaddset(&blocked, SIGTERM);
  posix_spawnattr_setsigmask(&attributes, &blocked);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK);
  pid_t child = 0;
  const int spawned = posix_spawn(&child, argv[0], nullptr, &attributes, argv.data(), environ);
  posix_spawnattr_destroy(&attributes);
  if (spawned != 0) return -2;
  ::kill(child, SIGTERM);
  int status = 0;
  ::waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

// Found on main: UMFPACK's numeric failure (backward Euler at relaxation_time 1e-300) exited 3
// with "error: UMFPACK numeric failed (1)" and left run.h5 `running` with no diagnosis.
TEST(FailureRecords, a_linear_solver_failure_marks_the_run_failed_with_its_diagnosis) {
  const fs::path dir = oobleck::testing::temp_dir("failure_records_umfpack");
  std::ofstream(dir / "dense.toml") << oobleck::testing::dense_frictional_case("dense");
  const fs::path out = dir / "out";
  EXPECT_EQ(run_binary({"run", (dir / "dense.toml").string(), "--quiet", "--out", out.string(), "--set",
                        "contact.relaxation_time=1e-300", "--set", "integrator.method=backward-euler", "--set",
                        "integrator.dt=1e-3"}),
            3);
  const RunRecord r = read_run_file(out / "run.h5");
  EXPECT_EQ(r.status, "failed");
  EXPECT_TRUE(contains(r.diagnosis, "UMFPACK")) << r.diagnosis;
  // --quiet hides the progress line, not why the run stopped (it printed nothing; found on main).
  const std::string command = fmt::format(
      "'{}' run '{}' --quiet --force --out '{}' --set contact.relaxation_time=1e-300 --set "
      "integrator.method=backward-euler --set integrator.dt=1e-3 2> '{}'",
      OOBLECK_BINARY, (dir / "dense.toml").string(), out.string(), (dir / "stderr.txt").string());
  EXPECT_EQ(WEXITSTATUS(std::system(command.c_str())), 3);
  const std::string printed = oobleck::testing::read_text(dir / "stderr.txt");
  EXPECT_TRUE(contains(printed, "oobleck: solver failure: UMFPACK")) << printed;
}

// Found on hardening2: backward Euler at contact.relaxation_time = 1e300 (a dense case) ran
// for 40 minutes past SIGTERM. The dashpot overflowed, the residual went non-finite, and KINSOL
// 6.4's line search (no cap of its own: it ends when the step length drops below rlmin, never
// for a NaN or underflowed one) spun inside one KINSol call, where neither the stop flag nor the
// stall guard was looked at. The key now ends at 1e12 (exit 2 naming the range) ...
TEST(FailureRecords, a_relaxation_time_beyond_1e12_is_exit_2_naming_the_range) {
  const fs::path dir = oobleck::testing::temp_dir("failure_records_relaxation_range");
  std::ofstream(dir / "dense.toml") << oobleck::testing::dense_frictional_case("dense");
  for (const std::string bad : {"1e300", "1e100", "1.1e12", "0"}) {
    const std::string e = case_error(dir / "dense.toml", {"contact.relaxation_time=" + bad});
    EXPECT_TRUE(contains(e, "contact.relaxation_time = ") && contains(e, "(accepted: > 0 and <= 1000000000000"))
        << e;
  }
  EXPECT_EQ(case_error(dir / "dense.toml", {"contact.relaxation_time=1e12"}), "no error");
}

// ... and the loop itself is bounded: the same parameters set past the reader (as a library
// caller can) end in 0.4 s as a solver failure with a checkpoint and a diagnosis, not a hang
// (the old code: "hang", killed after 5 s).
TEST(FailureRecords, a_kinsol_solve_that_never_ends_is_a_solver_failure_not_a_hang) {
  const fs::path dir = oobleck::testing::temp_dir("failure_records_kinsol_spin");
  std::ofstream(dir / "dense.toml") << oobleck::testing::dense_frictional_case("dense");
  CaseParameters p = load_case(dir / "dense.toml", {"integrator.method=backward-euler", "integrator.dt=1e-3"});
  p.contact.relaxation_time = 1e300;
  const std::string outcome = oobleck::testing::bounded_outcome([&] {
    SimulationOptions o;
    o.run_file = dir / "run.h5";
    o.progress = false;
    const int code = Simulation(p, o).run();
    const RunRecord r = read_run_file(dir / "run.h5");
    // The way out of the child: an InputError's message is the outcome.
    throw InputError(fmt::format("exit {}, {}, checkpoint {}: {}", code, r.status, r.checkpoint.has_value(), r.diagnosis));
  });
  EXPECT_TRUE(contains(outcome, "input error: exit 3, failed, checkpoint true: ")) << outcome;
  EXPECT_TRUE(contains(outcome, "residual evaluations in one solve")) << outcome;
}

// Any other exception escaping a step (here from the between-steps hook) is recorded the same way.
TEST(FailureRecords, any_exception_after_the_run_file_exists_is_recorded_as_failed) {
  const fs::path dir = oobleck::testing::temp_dir("failure_records_any");
  const CaseParameters p = load_case(oobleck::testing::write_smooth_case(dir));
  SimulationOptions o;
  o.run_file = dir / "run.h5";
  o.progress = false;
  int steps = 0;
  o.between_steps = [&] {
    if (++steps == 5) throw std::runtime_error("a library said no");
  };
  Simulation sim(p, o);
  EXPECT_EQ(sim.run(), 3);
  const RunRecord r = read_run_file(dir / "run.h5");
  EXPECT_EQ(r.status, "failed");
  EXPECT_TRUE(contains(r.diagnosis, "a library said no")) << r.diagnosis;
  ASSERT_TRUE(r.checkpoint.has_value());  // the one at the start: restart can try again
}

// Found on main: output_interval = 1e-310 (and 1e-12) were read, then failed as a solver stall or
// CVODE's "tstop behind t" (exit 3). The intervals now start at 1e-6.
TEST(FailureRecords, an_interval_below_a_millionth_is_exit_2_naming_the_key_and_range) {
  const fs::path dir = oobleck::testing::temp_dir("failure_records_interval");
  const fs::path file = oobleck::testing::write_smooth_case(dir);
  for (const std::string key : {"output_interval", "snapshot_interval", "checkpoint_interval"}) {
    for (const std::string bad : {"1e-310", "1e-12", "0"}) {
      const std::string e = case_error(file, {"run." + key + "=" + bad});
      EXPECT_TRUE(contains(e, "run." + key + " = ") && contains(e, "(accepted: >= 1e-06")) << e;
    }
    EXPECT_EQ(case_error(file, {"run." + key + "=1e-6"}), "no error");
  }
  EXPECT_EQ(run_binary({"run", file.string(), "--quiet", "--out", (dir / "out").string(), "--set",
                        "run.output_interval=1e-310"}),
            2);
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// Found on main: SIGTERM in the first ~50 ms (before the handler, installed after parsing) exited
// 143; a SIGTERM blocked by the parent never arrived (the run went on to exit 0).
TEST(FailureRecords, a_stop_signal_pending_when_main_starts_exits_130_with_nothing_written) {
  const fs::path dir = oobleck::testing::temp_dir("failure_records_signal");
  const fs::path file = oobleck::testing::write_smooth_case(dir);
  EXPECT_EQ(exit_code_of_a_pending_sigterm({"run", file.string(), "--quiet", "--out", (dir / "out").string()}), 130);
  EXPECT_FALSE(fs::exists(dir / "out" / "run.h5"));
  EXPECT_EQ(exit_code_of_a_pending_sigterm({"evaluate", file.string()}), 130);
}
