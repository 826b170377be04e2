// The local worker pool: exit codes, at most K processes at a time, log files, and no new
// job once an interrupt was requested.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <sstream>

#include "oobleck/sweep/job_pool.hpp"
#include "oobleck/util/interrupt.hpp"
#include "test_support.hpp"

using namespace oobleck;
namespace fs = std::filesystem;

namespace {

Job shell(const std::string& script, const fs::path& log = {}) { return {"sh", {"/bin/sh", "-c", script}, log}; }

}  // namespace

TEST(JobPool, reports_each_exit_code_and_appends_output_to_the_log) {
  const fs::path dir = oobleck::testing::temp_dir("job_pool_codes");
  const fs::path log = dir / "log.txt";
  std::ofstream(log) << "before\n";
  const auto out = run_jobs({shell("echo hello; exit 0", log), shell("echo oops >&2; exit 3", log), shell("kill -9 $$")}, 2);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_TRUE(out[0].started);
  EXPECT_EQ(out[0].exit_code, 0);
  EXPECT_EQ(out[1].exit_code, 3);
  EXPECT_EQ(out[2].exit_code, 128 + 9);
  const std::string text = oobleck::testing::read_text(log);
  EXPECT_NE(text.find("before"), std::string::npos);
  EXPECT_NE(text.find("hello"), std::string::npos);
  EXPECT_NE(text.find("oops"), std::string::npos);
}

TEST(JobPool, runs_at_most_k_processes_at_once) {
  const fs::path dir = oobleck::testing::temp_dir("job_pool_k");
  // Each job records the number of jobs running when it starts (marker files).
  std::vector<Job> jobs;
  for (int k = 0; k < 4; ++k)
    jobs.push_back(shell("touch " + (dir / ("run" + std::to_string(k))).string() + "; ls " + dir.string() +
                         " | grep -c run > " + (dir / ("seen" + std::to_string(k))).string() + "; sleep 0.3; rm " +
                         (dir / ("run" + std::to_string(k))).string()));
  int concurrent = 0, most = 0;
  JobCallbacks cb;
  cb.started = [&](std::size_t) { most = std::max(most, ++concurrent); };
  cb.finished = [&](std::size_t, const JobOutcome&) { --concurrent; };
  const auto t0 = std::chrono::steady_clock::now();
  const auto out = run_jobs(jobs, 2, cb);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(most, 2);
  for (const auto& o : out) EXPECT_EQ(o.exit_code, 0);
  EXPECT_GT(seconds, 0.55);  // two waves of 0.3 s
  EXPECT_LT(seconds, 3.0);
  for (int k = 0; k < 4; ++k) EXPECT_LE(std::stoi(oobleck::testing::read_text(dir / ("seen" + std::to_string(k)))), 2);
}

TEST(JobPool, starts_nothing_after_an_interrupt_request) {
  request_interrupt();
  const auto out = run_jobs({shell("exit 0"), shell("exit 0")}, 1);
  clear_interrupt();
  ASSERT_EQ(out.size(), 2u);
  EXPECT_FALSE(out[0].started);
  EXPECT_FALSE(out[1].started);
}

TEST(JobPool, a_missing_program_exits_127) {
  const auto out = run_job({"missing", {"/nonexistent/program"}, {}});
  EXPECT_EQ(out.exit_code, 127);
}
