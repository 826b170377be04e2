// What the sweep and the restart say about how runs ended: per-run end texts (finished,
// checkpointed at strain X, no checkpoint, not started), logs that start only for started runs
// and end with the end status, the ETA of a restarted segment, a restart of a finished run,
// and the --dry-run --json plan.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/app_test_cases.hpp"
#include "oobleck/run/simulation.hpp"
#include "oobleck/sweep/sweep.hpp"
#include "oobleck/util/interrupt.hpp"
#include "test_support.hpp"

using namespace oobleck;
namespace fs = std::filesystem;

namespace {

// A two-run grid of the smooth case, strain 0.02.
fs::path write_grid(const fs::path& dir) {
  oobleck::testing::write_smooth_case(dir);
  std::ofstream(dir / "grid.toml")
      << "base = \"smooth.toml\"\n[set]\n\"run.strain\" = 0.02\n[grid]\n\"contact.mu\" = [1, 0.1]\n";
  return dir / "grid.toml";
}

SweepCommand quiet_sweep(const fs::path& dir) {
  SweepCommand c;
  c.grid_file = write_grid(dir);
  c.out_root = dir / "out";
  c.jobs = 1;
  c.progress = false;
  c.executable = OOBLECK_BINARY;
  return c;
}

// Runs a shell command; returns its exit code and what it wrote to stdout and stderr.
int shell(const std::string& command, const fs::path& dir, std::string& out, std::string& err) {
  const int status =
      std::system((command + " > " + (dir / "o.txt").string() + " 2> " + (dir / "e.txt").string()).c_str());
  out = oobleck::testing::read_text(dir / "o.txt");
  err = oobleck::testing::read_text(dir / "e.txt");
  return WEXITSTATUS(status);
}

struct CoutCapture {
  std::ostringstream text;
  std::streambuf* old = std::cout.rdbuf(text.rdbuf());
  ~CoutCapture() { std::cout.rdbuf(old); }
};

}  // namespace

TEST(RunEnds, say_what_the_run_file_holds_not_what_was_hoped) {
  const fs::path dir = oobleck::testing::temp_dir("run_ends");
  const fs::path run = dir / "run";
  ASSERT_EQ(oobleck::testing::run_binary({"run", oobleck::testing::write_smooth_case(dir).string(), "--set",
                                          "run.strain=0.02", "--out", run.string(), "--quiet"}),
            0);
  EXPECT_EQ(run_end_text(run, 0), "finished at strain 0.02");
  RunRecord r = read_run_file(run / "run.h5");
  r.status = "interrupted";
  r.checkpoint->strain = r.checkpoint->configuration.strain = r.start_strain + 0.01;  // the file keeps one strain
  write_run_file(run / "run.h5", r);
  const std::string interrupted = run_end_text(run, 130);
  EXPECT_NE(interrupted.find("checkpointed at strain 0.01"), std::string::npos) << interrupted;
  r.checkpoint.reset();
  write_run_file(run / "run.h5", r);
  EXPECT_NE(run_end_text(run, 130).find("no checkpoint written"), std::string::npos) << run_end_text(run, 130);
  EXPECT_EQ(run_end_text(dir / "absent", 130), "interrupted at strain 0; no checkpoint written");
  // A file the reader refuses: the end says why (it used to say "failed (exit 0) ...: " and nothing).
  { std::ofstream(run / "run.h5", std::ios::trunc) << "not hdf5"; }
  const std::string refused = run_end_text(run, 0);
  EXPECT_NE(refused.find("failed (exit 0)"), std::string::npos) << refused;
  EXPECT_NE(refused.find("run.h5"), std::string::npos) << refused;
}

TEST(RunEnds, logs_end_with_the_status_and_runs_never_started_leave_none) {
  const fs::path dir = oobleck::testing::temp_dir("run_end_logs");
  SweepCommand c = quiet_sweep(dir);
  {
    CoutCapture out;
    EXPECT_EQ(command_sweep(c), 0);
  }
  const std::string log = oobleck::testing::read_text(dir / "out" / "mu1" / "log.txt");
  EXPECT_NE(log.find(" start: new"), std::string::npos) << log;
  const std::string last = log.substr(log.rfind("== "));
  EXPECT_NE(last.find(" end: finished at strain 0.02"), std::string::npos) << log;

  // An interrupt before any worker starts: nothing is started, no log, and the sweep says so.
  const fs::path fresh = oobleck::testing::temp_dir("run_end_interrupted");
  c = quiet_sweep(fresh);
  request_interrupt();
  CoutCapture out;
  const int code = command_sweep(c);
  clear_interrupt();
  EXPECT_EQ(code, 130);
  EXPECT_FALSE(fs::exists(fresh / "out" / "mu1" / "log.txt"));
  const std::string said = out.text.str();
  EXPECT_NE(said.find("mu1: not started"), std::string::npos) << said;
  EXPECT_NE(said.find("mu0.1: not started"), std::string::npos) << said;
  EXPECT_EQ(said.find("checkpoint written"), std::string::npos) << said;
}

TEST(RunEnds, eta_of_a_restart_uses_the_pace_of_its_own_segment) {
  // Restarted at strain 0.5 of 1: 0.1 done in 10 s leaves 0.4 at that pace (40 s), not the
  // 6.7 s that the fraction of the whole run (0.6) over this segment's clock would say.
  EXPECT_DOUBLE_EQ(remaining_wall_seconds(0.5, 0.6, 1.0, 10.0), 40.0);
  EXPECT_DOUBLE_EQ(remaining_wall_seconds(0.5, 0.5, 1.0, 3.0), 0.0);
  EXPECT_DOUBLE_EQ(remaining_wall_seconds(0.0, 1.0, 1.0, 3.0), 0.0);
}

TEST(RunEnds, restart_of_a_finished_run_says_there_is_nothing_to_do) {
  const fs::path dir = oobleck::testing::temp_dir("restart_finished");
  const fs::path run = dir / "run";
  ASSERT_EQ(oobleck::testing::run_binary({"run", oobleck::testing::write_smooth_case(dir).string(), "--set",
                                          "run.strain=0.02", "--out", run.string(), "--quiet"}),
            0);
  const auto written = fs::last_write_time(run / "run.h5");
  std::string out, err;
  const std::string restart = std::string(OOBLECK_BINARY) + " restart " + (run / "run.h5").string() + " --quiet";
  EXPECT_EQ(shell(restart, dir, out, err), 0);
  EXPECT_NE(err.find("finished at strain 0.02: nothing to do; `oobleck restart " + (run / "run.h5").string() +
                     " --strain S` runs it further"),
            std::string::npos)
      << err;
  EXPECT_EQ(fs::last_write_time(run / "run.h5"), written);  // not rewritten
  EXPECT_EQ(shell(restart + " --json", dir, out, err), 0);
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j.at("status"), "finished");
  EXPECT_NE(j.at("note").get<std::string>().find("nothing to do"), std::string::npos);
}

TEST(RunEnds, dry_run_json_lists_the_planned_runs) {
  const fs::path dir = oobleck::testing::temp_dir("dry_run_json");
  SweepCommand c = quiet_sweep(dir);
  ASSERT_EQ(oobleck::testing::run_binary({"run", (dir / "smooth.toml").string(), "--set", "run.strain=0.02", "--set",
                                          "contact.mu=1", "--set", "name=\"mu1\"", "--out",
                                          (dir / "out" / "mu1").string(), "--quiet"}),
            0);
  c.dry_run = true;
  c.json = true;
  CoutCapture out;
  ASSERT_EQ(command_sweep(c), 0);
  const nlohmann::json j = nlohmann::json::parse(out.text.str());
  ASSERT_EQ(j.at("runs").size(), 2u);
  const nlohmann::json& done = j["runs"][0];
  EXPECT_EQ(done.at("name"), "mu1");
  EXPECT_EQ(done.at("status"), "finished");
  EXPECT_EQ(done.at("folder"), fs::absolute(dir / "out" / "mu1").lexically_normal().string());
  EXPECT_EQ(j["runs"][1].at("status"), "pending");
  EXPECT_EQ(j["runs"][1].at("overrides").at(0), "run.strain=0.02");
  EXPECT_FALSE(fs::exists(dir / "out" / "mu0.1"));
}
