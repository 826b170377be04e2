// What the SUNDIALS-driven integrators (CVODE BDF, IDA DAE, KINSOL backward Euler) share:
// the problem, time and state, a context and the solver memory, the forwarding Newton
// solver, the way C callbacks report failures, the restart at a pair-list rebuild, and the
// one stepping loop of CVODE and IDA (SundialsStepper). Not a method itself.
#pragma once

#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "oobleck/integrators/integrator.hpp"
#include "oobleck/integrators/stall_guard.hpp"
#include "oobleck/integrators/sundials_support.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

// The parts of a problem every SUNDIALS integrator uses: the state and right-hand side, the
// restarts and held modes between steps, and the re-linearization its Newton solver asks for.
struct SundialsProblem {
  OdeRhs& ode;
  StepHooks& steps;
  NewtonRelinearization& relinearization;
};

class SundialsIntegrator : public Integrator {
 public:
  double time() const override { return t_; }
  const std::vector<double>& state() const override { return y_; }
  double last_step() const override { return last_step_; }
  // A checkpoint: rebuild(), and the stall counters start afresh.
  void restart() override;

 protected:
  SundialsIntegrator(const SundialsProblem& problem, const IntegratorParameters& p, double t0);

  virtual void create() = 0;   // SUNDIALS memory for the problem's current state and size
  virtual void destroy() = 0;  // keep the counters, free the memory
  // New SUNDIALS memory at the current state after the problem restarted (rebuild or a
  // located event): counted as a reinit.
  void reinitialize();
  // Pair-list rebuild: the problem remaps its state (the length may change), and the
  // SUNDIALS memory is created afresh for it.
  void rebuild();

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
  // A set-up or query call of mem_'s package that failed: std::logic_error (a programming error).
  void require(int flag, const char* function) const { mem_.require(flag, function); }

  // The custom direct linear solver: re-linearize if the contact set changed since the
  // setup, then `solve(b, x)` (the problem's ODE or DAE Newton solve).
  void make_newton_solver(std::function<void(const double* b, double* x)> solve);

  // The error handler for *SetErrHandlerFn with handler_data(): keeps the last message.
  static void error_callback(int code, const char* module, const char* function, char* msg, void* self);
  void* handler_data() { return static_cast<SundialsIntegrator*>(this); }

  OdeRhs& ode_;
  StepHooks& steps_;
  NewtonRelinearization& relinearization_;
  IntegratorParameters params_;
  sundials::Context ctx_;
  std::unique_ptr<sundials::ForwardingLinearSolver> ls_;
  sundials::SolverMemory mem_;  // after ls_: freed first (it refers to the linear solver)
  double t_ = 0, last_step_ = 0;
  std::vector<double> y_;
  StallGuard stall_guard_;  // integrator.max_steps, min_step, stall_seconds: since the start or the last checkpoint
  IntegratorStats done_;    // counters of SUNDIALS instances already freed, and the integrator's own
  long refreshes_ = 0;      // Newton re-linearizations inside a solve (contact set changed)
  std::exception_ptr pending_;
  std::string last_message_;
};

// The stepping loop CVODE and IDA share: one internal step at a time with the stop time at
// t_out, then at each step end the located events, the pair-list rebuild check and the
// held modes. Subclasses supply the few calls that differ.
class SundialsStepper : public SundialsIntegrator {
 public:
  ~SundialsStepper() override;
  void advance(double t_out) final;
  IntegratorStats stats() const final;

 protected:
  // `events`: the root functions the package locates (exact events), or nullptr.
  SundialsStepper(const SundialsProblem& problem, RootEvents* events, const IntegratorParameters& p, double t0)
      : SundialsIntegrator(problem, p, t0), events_(events) {}

  virtual void set_stop_time(double t_stop) = 0;
  // One internal step towards t_out: the flag of CVode/IDASolve, the time reached in t_reached.
  virtual int take_step(double t_out, double& t_reached) = 0;
  virtual double last_step_size() const = 0;
  // Restarts at the current state with the current problem (no rebuild), from the last step's
  // size; the default re-initializes.
  virtual void restart_in_place() { reinitialize(); }
  // The differential unknowns after the step (y_.size() values).
  virtual const double* solution() const = 0;
  // True if `flag` says root functions crossed zero; then which[k] is ±1 for those found.
  virtual bool roots_found(int flag, std::vector<int>& which) const = 0;
  virtual void trace_step(double t_reached) const { (void)t_reached; }  // per-step diagnostics
  // |estimated local error x error weight| of the last step, per unknown (y_.size() first).
  virtual void weighted_local_errors(std::vector<double>& out) const = 0;
  // What limits h: the differential unknown with the largest weighted local error of the last step.
  struct StepLimit {
    std::size_t component = 0;
    double weighted_error = 0;
  };
  StepLimit step_limit() const;
  std::string describe_step_limit() const;  // its name (pair and contact state) and error
  // Adds the package's counters of the current instance.
  virtual void harvest(IntegratorStats& into) const = 0;
  // Keeps the counters, then frees the memory and the linear solver.
  void destroy() final;

  RootEvents* events_;
  double wall_ = 0;
  // OOBLECK_DEBUG_STEPS: a line per step, and every counter of each instance when it is freed, on stderr.
  bool debug_steps_ = std::getenv("OOBLECK_DEBUG_STEPS") != nullptr;
};

}  // namespace oobleck
