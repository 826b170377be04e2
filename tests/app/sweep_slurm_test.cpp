// Sweeps as Slurm job arrays, without a Slurm: the [slurm] keys and their errors, the sbatch
// script, `sweep --task I` (one point, a per-run lock, the last task writes the table), the
// script's signal forwarding and self-requeue (run by bash with a stand-in scontrol), the
// shared root lock, and the diagnosis of a worker that exits 2. tests/slurm/ runs a real Slurm.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "app/app_test_cases.hpp"
#include "oobleck/io/output_directory.hpp"
#include "oobleck/sweep/sweep.hpp"
#include "oobleck/util/errors.hpp"
#include "test_support.hpp"

using namespace oobleck;
namespace fs = std::filesystem;

namespace {

// A two-point grid on the smooth case, with the given extra text (e.g. a [slurm] table).
fs::path write_grid(const fs::path& dir, const std::string& extra = "", const std::string& strain = "0.02") {
  oobleck::testing::write_smooth_case(dir);
  std::ofstream(dir / "grid.toml") << "base = \"smooth.toml\"\n[set]\n\"run.strain\" = " << strain
                                   << "\n[grid]\n\"flow.shear_rate\" = [0.5, 1]\n"
                                   << extra;
  return dir / "grid.toml";
}

SweepCommand sweep_of(const fs::path& grid, const fs::path& root) {
  SweepCommand c;
  c.grid_file = grid;
  c.out_root = root;
  c.progress = false;
  c.executable = OOBLECK_BINARY;
  return c;
}

std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SlurmSettings, grid_table_sets_resources_and_bad_values_name_file_line_key_and_range) {
  const fs::path dir = oobleck::testing::temp_dir("slurm_settings");
  const fs::path grid = write_grid(dir,
                                   "[slurm]\npartition = \"short\"\ntime = \"1-02:00\"\nmem = \"2G\"\n"
                                   "cpus_per_task = 2\nthrottle = 8\nsignal_seconds = 120\n");
  const Grid g = load_grid(grid);
  EXPECT_EQ(g.slurm.partition, "short");
  EXPECT_EQ(g.slurm.time, "1-02:00");
  EXPECT_EQ(g.slurm.memory, "2G");
  EXPECT_EQ(g.slurm.cpus_per_task, 2);
  EXPECT_EQ(g.slurm.throttle, 8);
  EXPECT_EQ(g.slurm.signal_seconds, 120);
  EXPECT_EQ(g.slurm.max_requeues, 20);  // the default

  const fs::path plain = write_grid(oobleck::testing::temp_dir("slurm_settings_bad"));  // 5 lines, no [slurm]
  const auto error = [&](const std::string& table) {
    std::ofstream(plain.parent_path() / "bad.toml") << oobleck::testing::read_text(plain) << "\n[slurm]\n" << table;
    return input_error_of([&] { load_grid(plain.parent_path() / "bad.toml"); });
  };
  const std::string throttle = error("throttle = 0\n");
  EXPECT_NE(throttle.find("bad.toml:8: [slurm] throttle = \"0\" is out of range (accepted: a whole number 1 to"),
            std::string::npos)
      << throttle;
  EXPECT_NE(error("time = \"two hours\"\n").find("[slurm] time"), std::string::npos);
  EXPECT_NE(error("mem = \"2 GB\"\n").find("accepted: an sbatch memory"), std::string::npos);
  EXPECT_NE(error("cpus_per_task = 1.5\n").find("[slurm] cpus_per_task"), std::string::npos);
  EXPECT_NE(error("partition = \"a b\"\n").find("[slurm] partition"), std::string::npos);
  EXPECT_NE(error("signal_seconds = 70000\n").find("1 to 65535"), std::string::npos);
  EXPECT_NE(error("qos = \"high\"\n").find("unknown Slurm key (accepted: partition, account, time"), std::string::npos);

  // Command-line values go through the same table, named as options; the signal must precede the limit.
  SweepCommand c = sweep_of(grid, dir / "out");
  c.slurm = true;
  c.slurm_settings = {{"cpus-per-task", "0"}};
  EXPECT_NE(input_error_of([&] { command_sweep(c); }).find("--cpus-per-task = \"0\" is out of range"),
            std::string::npos);
  c.slurm_settings = {{"time", "5"}, {"signal-seconds", "300"}};
  EXPECT_NE(input_error_of([&] { command_sweep(c); }).find("signal_seconds = 300 is not shorter than time"),
            std::string::npos);
  c.slurm = false;
  c.slurm_settings = {{"time", "5"}};
  EXPECT_NE(input_error_of([&] { command_sweep(c); }).find("needs --slurm"), std::string::npos);
}

TEST(SlurmScript, asks_for_one_array_task_per_pending_run_a_signal_and_requeue) {
  EXPECT_EQ(slurm_array_spec({0, 1, 2, 3, 5, 7, 8}, 2), "0-3,5,7-8%2");
  EXPECT_EQ(slurm_array_spec({4}, 0), "4");
  const fs::path dir = oobleck::testing::temp_dir("slurm_script");
  const fs::path grid = write_grid(dir, "[slurm]\nthrottle = 3\ntime = \"30\"\npartition = \"p1\"\n");
  SweepCommand c = sweep_of(grid, dir / "out");
  c.slurm = true;
  c.slurm_settings = {{"mem", "800M"}};
  ASSERT_EQ(command_sweep(c), 0);
  const std::string script = oobleck::testing::read_text(dir / "out" / "slurm" / "grid.sbatch");
  for (const char* line : {"#SBATCH --array=0-1%3\n", "#SBATCH --time=30\n", "#SBATCH --mem=800M\n",
                           "#SBATCH --partition=p1\n", "#SBATCH --cpus-per-task=1\n", "#SBATCH --signal=B:TERM@300\n",
                           "#SBATCH --requeue\n", "--task \"$SLURM_ARRAY_TASK_ID\"",
                           "element=\"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\"", "scontrol requeue \"$element\""})
    EXPECT_NE(script.find(line), std::string::npos) << line << " not in\n" << script;

  // With the first point finished, a new script asks for the second only.
  c.slurm = false;
  c.task = 0;
  ASSERT_EQ(command_sweep(c), 0);
  c.task.reset();
  c.slurm = true;
  ASSERT_EQ(command_sweep(c), 0);
  EXPECT_NE(oobleck::testing::read_text(dir / "out" / "slurm" / "grid.sbatch").find("--array=1%3\n"),
            std::string::npos);
}

TEST(SweepTask, runs_one_point_under_a_per_run_lock_and_the_last_task_writes_the_table) {
  const fs::path dir = oobleck::testing::temp_dir("sweep_task");
  const fs::path grid = write_grid(dir);
  const fs::path root = dir / "out";
  SweepCommand c = sweep_of(grid, root);
  c.task = 1;
  EXPECT_EQ(command_sweep(c), 0);
  EXPECT_TRUE(fs::exists(root / "shear_rate1" / "run.h5"));
  EXPECT_FALSE(fs::exists(root / "shear_rate0.5" / "run.h5"));  // task 1 runs point 1 only
  EXPECT_FALSE(fs::exists(root / "sweep.csv"));                 // point 0 is still to run
  {
    // Another task of point 0 (a second submission) holds its folder: this one is refused.
    fs::create_directories(root / "shear_rate0.5");
    const ExclusiveLock other(run_folder_lock_file(root / "shear_rate0.5"), "test");
    c.task = 0;
    EXPECT_NE(input_error_of([&] { command_sweep(c); }).find("is in use by another oobleck process"),
              std::string::npos);
    // A local sweep of the root is refused while array tasks share it, and the other way round.
    const SharedLock tasks(root / ".oobleck-batch.lock", "test");
    SweepCommand local = sweep_of(grid, root);
    EXPECT_NE(input_error_of([&] { command_sweep(local); }).find("shared by Slurm array tasks"), std::string::npos);
  }
  c.task = 0;
  EXPECT_EQ(command_sweep(c), 0);
  const std::string table = oobleck::testing::read_text(root / "sweep.csv");  // the last task wrote it
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 3) << table;
  EXPECT_EQ(table.find("missing"), std::string::npos) << table;
  c.task = 1;  // finished: nothing to do
  EXPECT_EQ(command_sweep(c), 0);
  c.task = 2;
  EXPECT_NE(input_error_of([&] { command_sweep(c); }).find("--task 2: the grid"), std::string::npos);
}

namespace {

// Runs the sweep's sbatch script with bash as Slurm would for array element 77_1, with stand-ins
// for squeue (reporting `job_state`) and scontrol (recording its arguments), and sends the batch
// shell SIGTERM once the run has written its file. The shell's exit status; scontrol's arguments.
std::pair<int, std::string> signalled_script(const fs::path& dir, const std::string& job_state) {
  const fs::path root = dir / "out";
  SweepCommand c = sweep_of(write_grid(dir, "", "2000"), root);  // long enough to be signalled mid-run
  c.slurm = true;
  if (command_sweep(c) != 0) return {-1, ""};
  fs::create_directories(dir / "bin");
  std::ofstream(dir / "bin" / "scontrol") << "#!/bin/sh\necho \"$@\" >> " << (dir / "scontrol.txt").string() << "\n";
  std::ofstream(dir / "bin" / "squeue") << "#!/bin/sh\necho " << job_state << "\n";
  fs::permissions(dir / "bin" / "scontrol", fs::perms::owner_all);
  fs::permissions(dir / "bin" / "squeue", fs::perms::owner_all);
  const std::string path = (dir / "bin").string() + ":" + std::getenv("PATH");
  const std::string script = (root / "slurm" / "grid.sbatch").string();
  const pid_t bash = ::fork();
  if (bash == 0) {
    ::setenv("PATH", path.c_str(), 1);
    ::setenv("SLURM_ARRAY_TASK_ID", "1", 1);
    ::setenv("SLURM_ARRAY_JOB_ID", "77", 1);
    ::execl("/bin/bash", "bash", script.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const fs::path run = root / "shear_rate1" / "run.h5";
  for (int k = 0; k < 600 && !fs::exists(run); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ::kill(bash, SIGTERM);  // what Slurm's --signal=B:TERM@... does: the batch shell only
  int status = 0;
  ::waitpid(bash, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, oobleck::testing::read_text(dir / "scontrol.txt")};
}

}  // namespace

TEST(SlurmScript, forwards_the_signal_to_the_task_and_requeues_its_array_element_at_exit_130) {
  const fs::path dir = oobleck::testing::temp_dir("slurm_script_signal");
  const auto [code, scontrol] = signalled_script(dir, "RUNNING");
  EXPECT_EQ(code, 0);  // requeued
  EXPECT_EQ(scontrol, "requeue 77_1\n");
  const fs::path run = dir / "out" / "shear_rate1" / "run.h5";
  ASSERT_TRUE(fs::exists(run)) << "the task wrote no run file in 30 s";
  const RunRecord r = read_run_file(run);
  EXPECT_EQ(r.status, "interrupted");
  ASSERT_TRUE(r.checkpoint.has_value());
  EXPECT_NE(oobleck::testing::read_text(run.parent_path() / "log.txt").find("end: interrupted"), std::string::npos);
}

TEST(SlurmScript, an_scancel_is_not_undone_by_a_requeue) {
  // scancel sends SIGTERM too, with the job COMPLETING: the task checkpoints and stays cancelled.
  const fs::path dir = oobleck::testing::temp_dir("slurm_script_cancel");
  const auto [code, scontrol] = signalled_script(dir, "COMPLETING");
  EXPECT_EQ(code, 130);
  EXPECT_EQ(scontrol, "");
  EXPECT_EQ(read_run_file(dir / "out" / "shear_rate1" / "run.h5").status, "interrupted");
}

TEST(Sweep, a_worker_refusing_its_input_leaves_a_missing_row_with_the_reason) {
  const fs::path dir = oobleck::testing::temp_dir("sweep_exit2");
  const fs::path grid = write_grid(dir);
  const fs::path root = dir / "out";
  fs::create_directories(root / "shear_rate0.5");
  SweepCommand c = sweep_of(grid, root);
  c.jobs = 1;
  {
    // Another writer holds the run file of point 0: its worker exits 2 before writing anything.
    const ExclusiveLock writer(run_lock_file(root / "shear_rate0.5" / "run.h5"), "test");
    EXPECT_EQ(command_sweep(c), 3);
  }
  const std::string table = oobleck::testing::read_text(root / "sweep.csv");
  const auto row = table.substr(table.find("\nshear_rate0.5,"));
  EXPECT_NE(row.find(",missing,"), std::string::npos) << table;
  EXPECT_NE(row.find("failed (exit 2)"), std::string::npos) << table;
  EXPECT_NE(row.find("is in use by another oobleck process"), std::string::npos) << table;
  // Once it runs, the row is the run's and the old reason is gone.
  EXPECT_EQ(command_sweep(c), 0);
  const std::string again = oobleck::testing::read_text(root / "sweep.csv");
  EXPECT_EQ(again.find("exit 2"), std::string::npos) << again;
}
