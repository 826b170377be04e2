// What runs write, and where, when they are given hostile names, share a folder, are killed,
// or meet a full disk (the real binary, as a user runs it). docs/reliability.md, "Output safety".
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <thread>

#include "app/app_test_cases.hpp"
#include "oobleck/cli/commands.hpp"
#include "oobleck/io/output_directory.hpp"
#include "oobleck/io/run_record.hpp"
#include "oobleck/sweep/sweep.hpp"
#include "oobleck/util/errors.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using oobleck::testing::run_binary;

namespace {

// Polls `done` every 10 ms for at most `seconds`; whether it became true.
bool wait_for(const std::function<bool()>& done, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// The exit code of the binary under a file-size limit (RLIMIT_FSIZE, SIGXFSZ ignored): writes
// past it fail with EFBIG, the path a full disk's ENOSPC takes. -1: killed by a signal.
int run_binary_with_file_size_limit(rlim_t bytes, const std::vector<std::string>& args) {
  const pid_t child = fork();
  if (child == 0) {
    signal(SIGXFSZ, SIG_IGN);  // inherited through exec
    const rlimit limit{bytes, bytes};
    setrlimit(RLIMIT_FSIZE, &limit);
    const int code = run_binary(args);
    _exit(code < 0 ? 255 : code);
  }
  int status = 0;
  waitpid(child, &status, 0);
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return code == 255 ? -1 : code;
}

// Whether nobody holds the run file's lock (a worker still running would).
bool run_lock_is_free(const fs::path& run_file) {
  const int fd = open(oobleck::run_lock_file(run_file).c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return false;
  const bool free = flock(fd, LOCK_EX | LOCK_NB) == 0;
  close(fd);
  return free;
}

pid_t dead_pid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  waitpid(pid, nullptr, 0);
  return pid;
}

std::size_t entries_in(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

}  // namespace

TEST(OutputSafety, a_name_or_sweep_label_that_leaves_the_output_root_is_exit_2_and_writes_nothing) {
  const fs::path dir = oobleck::testing::temp_dir("unsafe_names");
  const fs::path case_file = oobleck::testing::write_smooth_case(dir);
  // Without --out a run goes to out/<name> under the working folder: out/../escape is ./escape.
  fs::create_directories(dir / "work");
  const fs::path cwd = fs::current_path();
  fs::current_path(dir / "work");
  const int by_name = run_binary({"run", case_file.string(), "--set", "name=../../escape", "--quiet"});
  fs::current_path(cwd);
  EXPECT_EQ(by_name, 2);
  EXPECT_FALSE(fs::exists(dir / "escape"));

  std::ofstream(dir / "grid.toml") << "base = \"smooth.toml\"\n[grid]\n\"flow.shear_rate\" = [1]\n[labels]\n"
                                      "\"flow.shear_rate\" = \"../x\"\n";
  EXPECT_EQ(run_binary({"sweep", (dir / "grid.toml").string(), "--out", (dir / "root").string(), "--quiet"}), 2);
  EXPECT_FALSE(fs::exists(dir / "x1"));
  try {
    oobleck::load_grid(dir / "grid.toml");
    ADD_FAILURE() << "the label ../x was accepted";
  } catch (const oobleck::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grid.toml:5: [labels] flow.shear_rate = \"../x\" is not a safe folder name"),
              std::string::npos)
        << e.what();
  }
}

TEST(OutputSafety, a_second_run_or_restart_into_a_run_in_progress_is_refused_naming_its_pid) {
  const fs::path dir = oobleck::testing::temp_dir("concurrent_runs");
  const fs::path case_file = oobleck::testing::write_smooth_case(dir);
  const fs::path out = dir / "out", run_file = out / "run.h5";
  pid_t first = 0;  // long enough to be running throughout: interrupted below
  run_binary({"run", case_file.string(), "--set", "run.strain=1e4", "--out", out.string(), "--quiet"}, false, &first);
  ASSERT_TRUE(wait_for([&] { return fs::exists(run_file); }, 60));

  const std::string holder = "pid " + std::to_string(first);
  oobleck::RunCommand run;  // in-process, to read the message
  run.case_file = case_file;
  run.overrides = {"run.strain=0.01"};
  run.out_dir = out;
  run.force = true;
  run.progress = false;
  try {
    oobleck::command_run(run);
    ADD_FAILURE() << "a second run into the folder of a running one went ahead";
  } catch (const oobleck::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("in use by another oobleck process (" + holder), std::string::npos)
        << e.what();
  }
  const oobleck::RunRecord so_far = oobleck::read_run_file(run_file);
  oobleck::RestartCommand restart;
  restart.run_file = run_file;
  restart.strain = so_far.checkpoint->strain - so_far.start_strain + 0.01;
  restart.progress = false;
  try {
    oobleck::command_restart(restart);
    ADD_FAILURE() << "a restart of a running run went ahead";
  } catch (const oobleck::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(holder), std::string::npos) << e.what();
  }
  EXPECT_EQ(
      run_binary({"run", case_file.string(), "--set", "run.strain=0.01", "--out", out.string(), "--force", "--quiet"}),
      2);

  kill(first, SIGINT);
  int status = 0;
  waitpid(first, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const oobleck::RunRecord kept = oobleck::read_run_file(run_file);  // the first run's, not lost
  EXPECT_EQ(kept.status, "interrupted");
  EXPECT_EQ(kept.end_strain - kept.start_strain, 1e4);
}

TEST(OutputSafety, a_sweep_killed_by_sigkill_takes_its_workers_along_and_a_rerun_resumes_and_finishes) {
  const fs::path dir = oobleck::testing::temp_dir("killed_sweep");
  oobleck::testing::write_smooth_case(dir);
  const auto write_grid = [&](const std::string& strain) {
    std::ofstream(dir / "grid.toml") << "base = \"smooth.toml\"\n[set]\n\"run.strain\" = " << strain
                                     << "\n[grid]\n\"flow.shear_rate\" = [1]\n";
  };
  write_grid("1e4");  // runs until stopped
  const fs::path root = dir / "root", run_file = root / "shear_rate1" / "run.h5";
  const std::vector<std::string> sweep = {"sweep",  (dir / "grid.toml").string(), "--out", root.string(), "--jobs", "1",
                                          "--quiet"};
  pid_t parent = 0;
  run_binary(sweep, false, &parent);
  ASSERT_TRUE(wait_for([&] { return fs::exists(run_file); }, 60));
  kill(parent, SIGKILL);
  waitpid(parent, nullptr, 0);

  // The worker gets SIGTERM as its parent dies, writes its checkpoint and lets go of the lock.
  const bool released = wait_for([&] { return run_lock_is_free(run_file); }, 30);
  if (!released)
    if (const auto worker = oobleck::lock_holder(oobleck::run_lock_file(run_file))) kill(*worker, SIGKILL);
  ASSERT_TRUE(released) << "the worker still runs after its sweep was killed";
  const oobleck::RunRecord stopped = oobleck::read_run_file(run_file);
  EXPECT_EQ(stopped.status, "interrupted");
  ASSERT_TRUE(stopped.checkpoint.has_value());

  write_grid(oobleck::toml_value_text(stopped.checkpoint->strain - stopped.start_strain + 0.02));
  EXPECT_EQ(run_binary(sweep), 0);  // neither the batch lock nor the run's is held by anyone now
  EXPECT_EQ(oobleck::read_run_file(run_file).status, "finished");
}

TEST(OutputSafety, run_and_restart_remove_the_temporaries_a_killed_writer_left_and_say_so) {
  const fs::path dir = oobleck::testing::temp_dir("stale_run_temporaries");
  const fs::path case_file = oobleck::testing::write_smooth_case(dir);
  const fs::path out = dir / "out";
  fs::create_directories(out);
  const auto leave_stale = [&] {
    const fs::path stale = out / ("run.h5.tmp" + std::to_string(dead_pid()));
    std::ofstream(stale) << "half a run file";
    return stale;
  };
  const fs::path before_run = leave_stale();
  oobleck::RunCommand run;
  run.case_file = case_file;
  run.out_dir = out;
  run.progress = false;
  testing::internal::CaptureStderr();
  EXPECT_EQ(oobleck::command_run(run), 0);
  std::string said = testing::internal::GetCapturedStderr();
  EXPECT_FALSE(fs::exists(before_run));
  EXPECT_NE(said.find("removed " + before_run.string()), std::string::npos) << said;

  const fs::path before_restart = leave_stale();
  oobleck::RestartCommand restart;
  restart.run_file = out / "run.h5";
  restart.strain = 0.12;
  restart.progress = false;
  testing::internal::CaptureStderr();
  EXPECT_EQ(oobleck::command_restart(restart), 0);
  said = testing::internal::GetCapturedStderr();
  EXPECT_FALSE(fs::exists(before_restart));
  EXPECT_NE(said.find("removed " + before_restart.string()), std::string::npos) << said;
  EXPECT_EQ(entries_in(out), 3u);  // run.h5, run_snapshots/ and .run.h5.lock
}

TEST(OutputSafety, a_full_disk_is_exit_3_keeping_the_last_whole_run_file_and_restart_finishes_it) {
  const fs::path dir = oobleck::testing::temp_dir("disk_full");
  // A snapshot and a checkpoint every row: the file grows at every save.
  const fs::path case_file =
      oobleck::testing::write_smooth_case(dir, "snapshot_interval = 0.01\ncheckpoint_interval = 0.01\n");
  // Rows every 0.0005: run.h5 grows by its series (the snapshots go to their own files).
  const std::string rows = "run.output_interval=0.0005";
  ASSERT_EQ(run_binary({"run", case_file.string(), "--set", rows, "--out", (dir / "whole").string(), "--quiet"}), 0);
  ASSERT_EQ(run_binary({"run", case_file.string(), "--set", "run.strain=0.01", "--set", rows, "--out",
                        (dir / "short").string(), "--quiet"}),
            0);
  const auto whole = fs::file_size(dir / "whole" / "run.h5"), short_run = fs::file_size(dir / "short" / "run.h5");
  ASSERT_GT(whole, short_run + 4096);
  const rlim_t limit = (whole + short_run) / 2;  // the first saves fit, the last ones do not

  const fs::path cut = dir / "cut" / "run.h5";
  EXPECT_EQ(run_binary_with_file_size_limit(
                limit, {"run", case_file.string(), "--set", rows, "--out", cut.parent_path().string(), "--quiet"}),
            3)
      << "-1: killed by a signal (before the fix: SIGSEGV in HDF5's atexit after the error)";
  const oobleck::RunRecord kept = oobleck::read_run_file(cut);
  EXPECT_EQ(kept.status, "running");  // the last save that fitted
  ASSERT_TRUE(kept.checkpoint.has_value());
  const oobleck::RunRecord reference = oobleck::read_run_file(dir / "whole" / "run.h5");
  EXPECT_LT(kept.series.rows(), reference.series.rows());
  EXPECT_LE(fs::file_size(cut), limit);
  // run.h5, run_snapshots/ and .run.h5.lock: no run.h5.tmp<pid> left, nor a snapshot's.
  EXPECT_EQ(entries_in(cut.parent_path()), 3u);
  for (const auto& entry : fs::directory_iterator(cut.parent_path() / "run_snapshots"))
    EXPECT_EQ(entry.path().extension(), ".h5") << entry.path();

  EXPECT_EQ(run_binary({"restart", cut.string(), "--quiet"}), 0);
  const oobleck::RunRecord finished = oobleck::read_run_file(cut);
  EXPECT_EQ(finished.status, "finished");
  EXPECT_EQ(finished.series.rows(), reference.series.rows());
}
