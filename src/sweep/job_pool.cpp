#include "oobleck/sweep/job_pool.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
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

// fork + exec with stdin from /dev/null and stdout + stderr appended to the log file. The
// worker gets SIGTERM when this process dies, even by kill -9 (PR_SET_PDEATHSIG): an oobleck
// run then writes its checkpoint and exits, instead of running on unwatched. It inherits no
// descriptor beyond 0-2 (a lock held here stays with this process).
pid_t spawn(const Job& job) {
  if (job.arguments.empty()) return -1;
  std::vector<char*> argv;
  for (const auto& a : job.arguments) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string log = job.log_file.empty() ? std::string("/dev/null") : job.log_file.string();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid != 0) return pid;  // the parent: the worker's pid, or -1
  // The worker, until exec: async-signal-safe calls only. Default SIGINT/SIGTERM first, so a
  // signal before exec ends it rather than setting the inherited handler's flag.
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  ::sigaction(SIGINT, &default_action, nullptr);
  ::sigaction(SIGTERM, &default_action, nullptr);
  if (::prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || ::getppid() != parent) ::_exit(127);  // parent already gone
  const int in = ::open("/dev/null", O_RDONLY);
  const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (in < 0 || out < 0 || ::dup2(in, 0) < 0 || ::dup2(out, 1) < 0 || ::dup2(out, 2) < 0) ::_exit(127);
  ::close_range(3, ~0U, 0);  // every other descriptor, whether or not its opener asked for O_CLOEXEC
  ::execve(argv[0], argv.data(), environ);
  ::_exit(127);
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
