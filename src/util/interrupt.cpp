#include "oobleck/util/interrupt.hpp"

#include <signal.h>

#include <csignal>
#include <utility>

namespace oobleck {

namespace {
volatile std::sig_atomic_t stop_flag = 0;
extern "C" void on_signal(int) { stop_flag = 1; }
std::function<bool()>& step_poll() {
  static std::function<bool()> poll;
  return poll;
}
}  // namespace

void install_interrupt_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // A signal blocked by whoever started us (and pending since) would never arrive: take it now.
  sigset_t stops;
  sigemptyset(&stops);
  sigaddset(&stops, SIGINT);
  sigaddset(&stops, SIGTERM);
  sigprocmask(SIG_UNBLOCK, &stops, nullptr);
}
bool interrupt_requested() { return stop_flag != 0; }
void request_interrupt() { stop_flag = 1; }
void clear_interrupt() { stop_flag = 0; }

void set_step_poll(std::function<bool()> poll) { step_poll() = std::move(poll); }
bool poll_between_steps() {
  const std::function<bool()>& poll = step_poll();
  return poll && poll();
}

}  // namespace oobleck
