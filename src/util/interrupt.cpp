#include "oobleck/util/interrupt.hpp"

#include <atomic>
#include <csignal>

namespace oobleck {

namespace {
volatile std::sig_atomic_t stop_flag = 0;
extern "C" void on_signal(int) { stop_flag = 1; }
}  // namespace

void install_interrupt_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}
bool interrupt_requested() { return stop_flag != 0; }
void request_interrupt() { stop_flag = 1; }
void clear_interrupt() { stop_flag = 0; }

}  // namespace oobleck
