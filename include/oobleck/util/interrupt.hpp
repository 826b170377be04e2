// A process-wide "stop requested" flag set by SIGINT/SIGTERM, and a between-steps poll (the
// running simulation's wall-clock checkpoints), both checked by integrators between steps.
// Not a signal framework.
#pragma once

#include <functional>
#include <stdexcept>

namespace oobleck {

struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted by a signal") {}
};

// Thrown between two steps when the poll says a checkpoint is due. Not an error: the
// integrator is at the end of its last complete step, and calling advance() again goes on
// exactly as if nothing had been thrown (every call site of check_interrupt is at the top of
// its stepping loop).
struct CheckpointDue {};

void install_interrupt_handlers();  // SIGINT, SIGTERM
bool interrupt_requested();
void request_interrupt();  // what the handlers do (tests call it directly)
void clear_interrupt();

// The between-steps poll: one per process (the running Simulation installs it, an empty one
// removes it); it returns true when a checkpoint is due.
void set_step_poll(std::function<bool()> poll);
bool poll_between_steps();

// Throws Interrupted when a stop was requested, else CheckpointDue when the poll says so.
inline void check_interrupt() {
  const bool checkpoint_due = poll_between_steps();  // first: a test's poll may request the stop
  if (interrupt_requested()) throw Interrupted();
  if (checkpoint_due) throw CheckpointDue();
}

}  // namespace oobleck
