// The sbatch script of `sweep --slurm` from hostile paths (blanks, quotes, $(...), backticks, ;, #,
// %): it passes bash -n, sbatch's reader sees every directive whole (down to --requeue), and run
// by bash with stand-ins for sbatch, scontrol, squeue and oobleck on PATH it runs oobleck with the
// intended arguments and nothing else (no canary file appears). A control character (a newline
// would end a line and run the rest) is refused with exit 2 naming the path, before any script.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "app/app_test_cases.hpp"
#include "app/sbatch_reader.hpp"
#include "oobleck/sweep/sweep.hpp"
#include "oobleck/util/errors.hpp"
#include "test_support.hpp"

using namespace oobleck;
namespace fs = std::filesystem;

namespace {

// Everything a shell or sbatch might act on, but no / (a folder name) and no control character.
const std::string kHostile = "a b'c\"d$(touch CANARY)`touch CANARY`;touch CANARY&|<>*?~{}!#x%A";

// Stand-ins on PATH: sbatch records its arguments (NUL-separated) and prints a job id; scontrol and
// squeue record theirs; the fake oobleck (in a hostile folder) records its own and exits 0.
struct Stubs {
  fs::path bin, exe, log;
};

Stubs write_stubs(const fs::path& dir) {
  Stubs s{dir / "bin", dir / ("e " + kHostile + "\\z") / "fake-oobleck", dir / "calls"};
  fs::create_directories(s.bin);
  fs::create_directories(s.exe.parent_path());
  fs::create_directories(s.log);
  const auto stub = [](const fs::path& file, const std::string& name, const std::string& after) {
    std::ofstream(file) << "#!/bin/sh\nprintf '%s\\0' \"$@\" > \"$OOBLECK_STUB_LOG/" << name << "\"\n" << after;
    fs::permissions(file, fs::perms::owner_all);
  };
  stub(s.bin / "sbatch", "sbatch", "echo 4242\n");
  stub(s.bin / "scontrol", "scontrol", "");
  stub(s.bin / "squeue", "squeue", "echo RUNNING\n");
  stub(s.exe, "oobleck", "exit 0\n");
  return s;
}

std::vector<std::string> recorded(const fs::path& file) {
  const std::string text = oobleck::testing::read_text(file);
  std::vector<std::string> args;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = text.find('\0', at);
    args.push_back(text.substr(at, end - at));
    at = end + 1;
  }
  return args;
}

// Runs argv (no shell) in `cwd` with the stubs first on PATH; the exit code (-1: a signal).
int run_program(const std::vector<std::string>& argv, const fs::path& cwd, const Stubs& s) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string path = s.bin.string() + ":/usr/bin:/bin";
    ::setenv("PATH", path.c_str(), 1);
    ::setenv("OOBLECK_STUB_LOG", s.log.c_str(), 1);
    ::setenv("SLURM_ARRAY_TASK_ID", "1", 1);
    ::setenv("SLURM_ARRAY_JOB_ID", "77", 1);
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A canary anywhere under `dir` (the stubs' cwd and the hostile folders are all inside it).
bool canary_under(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename() == "CANARY") return true;
  return false;
}

fs::path write_grid(const fs::path& dir, const std::string& top = "") {
  fs::create_directories(dir);
  oobleck::testing::write_smooth_case(dir);
  std::ofstream(dir / "grid.toml") << top << "base = \"smooth.toml\"\n[grid]\n\"flow.shear_rate\" = [0.5, 1]\n";
  return dir / "grid.toml";
}

SweepCommand slurm_sweep(const fs::path& grid, const fs::path& root, const fs::path& exe) {
  SweepCommand c;
  c.grid_file = grid;
  c.out_root = root;
  c.progress = false;
  c.executable = exe;
  c.slurm = true;
  return c;
}

std::string input_error_of(const SweepCommand& c) {
  try {
    command_sweep(c);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SlurmScriptHostile, quotes_every_path_for_bash_and_sbatch_and_runs_only_oobleck) {
  const fs::path dir = oobleck::testing::temp_dir("slurm_hostile");
  const Stubs stubs = write_stubs(dir);
  const fs::path grid = write_grid(dir / ("g " + kHostile + "\\y"));
  const fs::path root = dir / ("o " + kHostile);  // a backslash here is refused (below)
  SweepCommand c = slurm_sweep(grid, root, stubs.exe);
  c.submit = true;
  const std::string old_path = std::getenv("PATH");
  ::setenv("PATH", (stubs.bin.string() + ":" + old_path).c_str(), 1);  // --submit's sbatch is the stand-in
  ::setenv("OOBLECK_STUB_LOG", stubs.log.c_str(), 1);
  const int code = command_sweep(c);
  ::setenv("PATH", old_path.c_str(), 1);
  ASSERT_EQ(code, 0);
  const fs::path script = root / "slurm" / "grid.sbatch";
  EXPECT_EQ(recorded(stubs.log / "sbatch"), (std::vector<std::string>{"--parsable", script.string()}));

  EXPECT_EQ(run_program({"/bin/bash", "-n", script.string()}, dir, stubs), 0);
  const std::string text = oobleck::testing::read_text(script);
  std::string pattern;  // Slurm expands % in --output: the root's own are doubled
  for (const char ch : root.string()) pattern += ch == '%' ? std::string("%%") : std::string(1, ch);
  const auto directives = oobleck::testing::sbatch_directives(text);
  ASSERT_TRUE(directives.has_value()) << text;
  EXPECT_EQ(*directives, (std::vector<std::string>{"--job-name=oobleck-grid", "--array=0-1",
                                                   "--output=" + pattern + "/slurm/%A_%a.out", "--open-mode=append",
                                                   "--cpus-per-task=1", "--signal=B:TERM@300", "--requeue"}))
      << text;

  fs::create_directories(dir / "cwd");
  EXPECT_EQ(run_program({"/bin/bash", script.string()}, dir / "cwd", stubs), 0);
  EXPECT_EQ(recorded(stubs.log / "oobleck"),
            (std::vector<std::string>{"sweep", grid.string(), "--out", root.string(), "--task", "1", "--skip-fraction",
                                      "0.5", "--blocks", "8"}));
  EXPECT_FALSE(fs::exists(stubs.log / "scontrol"));  // exit 0: no requeue
  EXPECT_FALSE(canary_under(dir)) << text;
}

TEST(SlurmScriptHostile, a_control_character_in_a_path_is_exit_2_naming_it_and_writes_no_script) {
  const fs::path dir = oobleck::testing::temp_dir("slurm_control");
  const Stubs stubs = write_stubs(dir);
  const fs::path grid = write_grid(dir / "plain");
  const std::string injected = "x\ntouch CANARY\n#";
  // What each refusal names, and the script it must not leave behind (run if it does: the injection).
  const auto refused = [&](const SweepCommand& c, const std::string& names) {
    const std::string error = input_error_of(c);
    EXPECT_NE(error.find(names), std::string::npos) << error;
    EXPECT_NE(error.find("\\u000A"), std::string::npos) << error;  // shown, not printed as a line break
    EXPECT_NE(error.find("accepted: any characters but the control characters"), std::string::npos) << error;
    const fs::path script = fs::path(c.out_root) / "slurm" / "grid.sbatch";
    if (fs::exists(script)) {
      ADD_FAILURE() << "a script was written: " << script;
      fs::create_directories(dir / "cwd");
      run_program({"/bin/bash", script.string()}, dir / "cwd", stubs);
    }
    EXPECT_FALSE(canary_under(dir)) << names;
  };
  refused(slurm_sweep(grid, dir / ("o" + injected), stubs.exe), "the output root");
  refused(slurm_sweep(write_grid(dir / ("g" + injected)), dir / "out1", stubs.exe), "the grid file's path");
  const fs::path exe = dir / ("e" + injected) / "fake-oobleck";
  fs::create_directories(exe.parent_path());
  fs::copy_file(stubs.exe, exe);
  refused(slurm_sweep(grid, dir / "out2", exe), "the oobleck executable's path");

  // The grid's own out: its file and line.
  const fs::path with_out = write_grid(dir / "with_out", "out = \"o\\ntouch CANARY\"\n");
  const std::string error = input_error_of(slurm_sweep(with_out, "", stubs.exe));
  EXPECT_NE(error.find("grid.toml:1: out \""), std::string::npos) << error;
  EXPECT_FALSE(canary_under(dir));

  // Through the binary: exit 2.
  EXPECT_EQ(
      oobleck::testing::run_binary({"sweep", grid.string(), "--slurm", "--out", (dir / ("o" + injected)).string()}), 2);
  EXPECT_FALSE(fs::exists(dir / ("o" + injected) / "slurm" / "grid.sbatch"));
}

TEST(SlurmScriptHostile, values_sbatch_would_misread_in_a_directive_are_refused) {
  const fs::path dir = oobleck::testing::temp_dir("slurm_directive");
  const Stubs stubs = write_stubs(dir);
  const fs::path grid = write_grid(dir / "plain");
  // A backslash makes Slurm take --output literally (every task in one file, %A_%a unexpanded).
  std::string error = input_error_of(slurm_sweep(grid, dir / "o\\x", stubs.exe));
  EXPECT_NE(error.find("holds a backslash"), std::string::npos) << error;
  // "hetjob" or "packjob" anywhere in an #SBATCH line starts another job for Slurm up to 20.11.
  error = input_error_of(slurm_sweep(grid, dir / "my_HetJob_runs", stubs.exe));
  EXPECT_NE(error.find("\"hetjob\" or \"packjob\""), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(dir / "my_HetJob_runs" / "slurm" / "grid.sbatch"));
}
