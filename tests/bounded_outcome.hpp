// Runs a reader in a child process with a time and memory limit, so a reader that would hang or
// fill memory fails its test instead of hanging it (or the machine). Not a sandbox.
#pragma once

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <string>
#include <thread>

#include "oobleck/util/errors.hpp"

namespace oobleck::testing {

// What `load` does in a child process given 5 s and 512 MiB more address space than it has:
// "input error: MESSAGE", "read", "hang" (killed after 5 s), or "died" (another exception, a signal).
inline std::string bounded_outcome(const std::function<void()>& load) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) return "no pipe";
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(pipe_fds[0]);
    long pages = 0;
    std::ifstream("/proc/self/statm") >> pages;
    const rlim_t bytes = static_cast<rlim_t>(pages) * ::sysconf(_SC_PAGESIZE) + (rlim_t{512} << 20);
    const rlimit limit{bytes, bytes};
    ::setrlimit(RLIMIT_AS, &limit);
    std::string result = "read";
    try {
      load();
    } catch (const InputError& e) {
      result = std::string("input error: ") + e.what();
    } catch (...) {
      result = "died";
    }
    if (::write(pipe_fds[1], result.data(), result.size()) < 0) ::_exit(2);
    ::_exit(0);
  }
  ::close(pipe_fds[1]);
  int status = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (::waitpid(child, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > end) {
      ::kill(child, SIGKILL);
      ::waitpid(child, &status, 0);
      ::close(pipe_fds[0]);
      return "hang";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::string result;
  char buffer[4096];
  for (ssize_t got; (got = ::read(pipe_fds[0], buffer, sizeof buffer)) > 0;) result.append(buffer, got);
  ::close(pipe_fds[0]);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? result : "died";
}

}  // namespace oobleck::testing
