// A process-wide "stop requested" flag set by SIGINT/SIGTERM and polled by integrators
// between steps. Not a signal framework.
#pragma once

#include <stdexcept>

namespace oobleck {

struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted by a signal") {}
};

void install_interrupt_handlers();  // SIGINT, SIGTERM
bool interrupt_requested();
void request_interrupt();  // what the handlers do (tests call it directly)
void clear_interrupt();
// Throws Interrupted when a stop was requested.
inline void check_interrupt() {
  if (interrupt_requested()) throw Interrupted();
}

}  // namespace oobleck
