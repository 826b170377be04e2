// Stall detection every integrator shares: its step count against integrator.max_steps and
// its strain progress over a window of steps against integrator.min_step. Not step control.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "oobleck/integrators/integrator_parameters.hpp"
#include "oobleck/problem/ode_problem.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

class StallGuard {
 public:
  // Steps per window: long enough that the short steps after a re-initialization (or a
  // sliver step onto an output strain) average out, short enough to stop a stall quickly.
  static constexpr long kWindow = 200;

  StallGuard(const IntegratorParameters& p, double t0)
      : max_steps_(p.max_steps), min_step_(p.min_step), window_start_(t0) {}

  // After each step of `method` ending at strain t on the way to t_out: throws SolverError
  // when the run stalled, naming what `describe_limit()` says limits the step (called only then).
  template <class DescribeLimit>
  void after_step(double t, double t_out, const std::string& method, DescribeLimit&& describe_limit) {
    if (const auto why = count_step(t, t_out))
      throw SolverError(fmt::format("{} stalled at strain {:.9g}: {}; the step is limited by {}", method, t, *why,
                                    describe_limit()));
  }
  long steps() const { return steps_; }

 private:
  // The stall reason after one more step ending at t, if it stalled.
  std::optional<std::string> count_step(double t, double t_out);

  long max_steps_;
  double min_step_;
  long steps_ = 0;
  long window_steps_ = 0;
  double window_start_;  // strain at the window's first step
};

// The component with the largest |rate[k]| (strain units), named by the problem: what limits
// a fixed step (LF_DEM's disp_max rule follows the fastest motion).
std::string fastest_component(const OdeRhs& ode, const std::vector<double>& rate);

}  // namespace oobleck
