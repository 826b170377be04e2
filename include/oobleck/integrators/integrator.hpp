// One interface for every time integrator (CVODE BDF, IDA DAE, Euler, predictor-
// corrector, KINSOL backward Euler); the counters they report are in integrator_stats.hpp. Not the problem.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "oobleck/integrators/integrator_parameters.hpp"
#include "oobleck/integrators/integrator_stats.hpp"
#include "oobleck/problem/ode_problem.hpp"

namespace oobleck {

class Integrator {
 public:
  virtual ~Integrator() = default;
  // Integrate to exactly t_out (never past it), restarting at pair-list rebuilds and events.
  virtual void advance(double t_out) = 0;
  // Stop and re-initialize at the current time (the problem restarts too, and the stall
  // counters start afresh): used at checkpoints so a run resumed from one follows the same
  // path as an uninterrupted one.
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
