#include "oobleck/app/job_pool.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <thread>

#include "oobleck/util/interrupt.hpp"
#include "oobleck/util/timer.hpp"

extern char** environ;

namespace oobleck {

namespace fs = std::filesystem;

namespace {

// posix_spawn with stdin from /dev/null and stdout + stderr appended to the log file.
pid_t spawn(const Job& job) {
  if (job.arguments.empty()) return -1;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  const std::string log = job.log_file.empty() ? std::string("/dev/null") : job.log_file.string();
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char*> argv;
  for (const auto& a : job.arguments) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

int exit_code_of(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

struct Running {
  std::size_t index;
  pid_t pid;
  WallTimer timer;
  bool signalled = false;
};

}  // namespace

fs::path current_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path("/proc/self/exe") : p;
}

std::vector<JobOutcome> run_jobs(const std::vector<Job>& jobs, int workers, const JobCallbacks& callbacks) {
  std::vector<JobOutcome> outcomes(jobs.size());
  std::vector<Running> running;
  std::size_t next = 0;
  workers = std::max(1, workers);
  for (;;) {
    const bool stopping = interrupt_requested();
    while (!stopping && next < jobs.size() && static_cast<int>(running.size()) < workers) {
      const std::size_t k = next++;
      outcomes[k].started = true;
      if (callbacks.started) callbacks.started(k);
      const pid_t pid = spawn(jobs[k]);
      if (pid < 0) {
        outcomes[k].exit_code = 127;
        if (callbacks.finished) callbacks.finished(k, outcomes[k]);
        continue;
      }
      running.push_back({k, pid, WallTimer{}, false});
    }
    if (running.empty() && (stopping || next >= jobs.size())) break;
    if (stopping)
      for (auto& r : running)
        if (!r.signalled) kill(r.pid, SIGINT), r.signalled = true;
    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      const pid_t w = waitpid(it->pid, &status, WNOHANG);
      if (w == it->pid || (w < 0 && errno != EINTR)) {
        JobOutcome& o = outcomes[it->index];
        o.exit_code = w == it->pid ? exit_code_of(status) : -1;
        o.wall_seconds = it->timer.seconds();
        const std::size_t k = it->index;
        it = running.erase(it);
        reaped = true;
        if (callbacks.finished) callbacks.finished(k, o);
      } else {
        ++it;
      }
    }
    if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return outcomes;
}

JobOutcome run_job(const Job& job) { return run_jobs({job}, 1).front(); }

}  // namespace oobleck
