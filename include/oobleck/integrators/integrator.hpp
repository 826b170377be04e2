// One interface for every time integrator (CVODE BDF, IDA DAE, Euler, predictor-
// corrector, KINSOL backward Euler) and the counters they all report. Not the problem.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "oobleck/problem/ode_problem.hpp"
#include "oobleck/integrators/integrator_parameters.hpp"

namespace oobleck {

struct IntegratorStats {
  long steps = 0, rhs_evals = 0, newton_iters = 0, nonlinear_fails = 0, error_test_fails = 0;
  long linear_setups = 0, newton_refreshes = 0, root_events = 0, reinits = 0, rebuilds = 0;
  double wall_seconds = 0;
  // Where the time went (filled from the problem by the run driver; seconds).
  double assembly_seconds = 0, factorization_seconds = 0, solve_seconds = 0;
  long factorizations = 0, pcg_iterations = 0;
  double newton_setup_seconds = 0, newton_factorization_seconds = 0, newton_solve_seconds = 0;
  long newton_factorizations = 0, gmres_iterations = 0;
  IntegratorStats& operator+=(const IntegratorStats& o);
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  // Integrate to exactly t_out (never past it), restarting at pair-list rebuilds and events.
  virtual void advance(double t_out) = 0;
  // Stop and re-initialize at the current time (the problem restarts too): used at
  // checkpoints so a restarted run follows the same path as an uninterrupted one.
  virtual void restart() = 0;
  virtual double time() const = 0;
  virtual const std::vector<double>& state() const = 0;
  virtual IntegratorStats stats() const = 0;
  virtual double last_step() const = 0;
  virtual std::string name() const = 0;
};

// The integrator named by `p.method`, starting at (t0, problem.state()).
std::unique_ptr<Integrator> make_integrator(const IntegratorParameters& p, OdeProblem& problem, double t0);

}  // namespace oobleck
