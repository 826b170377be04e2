// Local worker processes: runs a list of commands, at most K at a time, each writing its
// output to a log file, and forwards an interrupt (SIGINT/SIGTERM) to the running ones.
// Not a cluster scheduler, and it knows nothing about runs or case files (sweep/sweep.hpp).
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace oobleck {

struct Job {
  std::string label;                   // for messages
  std::vector<std::string> arguments;  // arguments[0] is the program (an absolute path)
  std::filesystem::path log_file;      // stdout and stderr are appended here (empty: /dev/null)
};

struct JobOutcome {
  bool started = false;   // false: not launched (an interrupt came first)
  int exit_code = -1;     // the process's exit code; 128 + signal if it was killed; 127 if it could not start
  double wall_seconds = 0;
};

// Called in the parent as jobs start and finish (index into the job list).
struct JobCallbacks {
  std::function<void(std::size_t)> started;
  std::function<void(std::size_t, const JobOutcome&)> finished;
};

// Runs every job with at most `workers` (≥ 1) processes at a time, in list order, and
// returns when all have ended. When interrupt_requested() becomes true, no new job starts,
// the running ones receive SIGINT once (an oobleck run then writes its checkpoint and exits
// with 130), and the call returns when they have exited. If the calling thread dies (even by
// kill -9), the running jobs get SIGTERM (PR_SET_PDEATHSIG); they inherit no descriptor but
// stdin (/dev/null), stdout and stderr (the log).
std::vector<JobOutcome> run_jobs(const std::vector<Job>& jobs, int workers, const JobCallbacks& callbacks = {});

// The absolute path of the running executable (/proc/self/exe).
std::filesystem::path current_executable();

// Runs one command to completion (same conventions as a Job); returns its outcome.
JobOutcome run_job(const Job& job);

}  // namespace oobleck
