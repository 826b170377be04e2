// What the SUNDIALS-driven integrators (CVODE BDF, IDA DAE, KINSOL backward Euler) share:
// the problem, time and state, a context, the forwarding Newton solver, the way C
// callbacks report failures, and the restart at a pair-list rebuild. Not a method itself.
#pragma once

#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "oobleck/integrators/integrator.hpp"
#include "oobleck/integrators/sundials_support.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

class SundialsIntegrator : public Integrator {
 public:
  double time() const override { return t_; }
  const std::vector<double>& state() const override { return y_; }
  double last_step() const override { return last_step_; }
  // Pair-list rebuild: the problem remaps its state (the length may change), and the
  // SUNDIALS memory is created afresh for it.
  void restart() override;

 protected:
  SundialsIntegrator(OdeProblem& problem, const IntegratorParameters& p, double t0);

  virtual void create() = 0;   // SUNDIALS memory for the problem's current state and size
  virtual void destroy() = 0;  // keep the counters, free the memory
  // New SUNDIALS memory at the current state after the problem restarted (rebuild or a
  // located event): counted as a reinit.
  void reinitialize();

  // Runs `f` inside a SUNDIALS callback: 0 on success, 1 for a recoverable failure (SUNDIALS
  // retries with a smaller step), -1 for anything else, kept for rethrow_pending().
  template <class F>
  int guarded(F&& f) noexcept {
    try {
      f();
      return 0;
    } catch (const RecoverableFailure&) {
      return 1;
    } catch (...) {
      pending_ = std::current_exception();
      return -1;
    }
  }
  // After a SUNDIALS call: the C++ exception a callback stopped with, if any.
  void rethrow_pending();

  // The custom direct linear solver: re-linearize if the contact set changed since the
  // setup, then `solve(b, x)` (the problem's ODE or DAE Newton solve).
  void make_newton_solver(std::function<void(const double* b, double* x)> solve);

  // The error handler for *SetErrHandlerFn with handler_data(): keeps the last message.
  static void error_callback(int code, const char* module, const char* function, char* msg, void* self);
  void* handler_data() { return static_cast<SundialsIntegrator*>(this); }

  OdeProblem& problem_;
  IntegratorParameters params_;
  sundials::Context ctx_;
  std::unique_ptr<sundials::ForwardingLinearSolver> ls_;
  void* mem_ = nullptr;
  double t_ = 0, last_step_ = 0;
  std::vector<double> y_;
  IntegratorStats done_;  // counters of SUNDIALS instances already freed, and the integrator's own
  long refreshes_ = 0;    // Newton re-linearizations inside a solve (contact set changed)
  std::exception_ptr pending_;
  std::string last_message_;
};

}  // namespace oobleck
