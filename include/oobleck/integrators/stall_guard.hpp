// Stall detection every integrator shares (its step count since the run's start or the last
// checkpoint against integrator.max_steps, its strain progress over a window of steps against
// integrator.min_step and over a window of wall seconds against integrator.stall_strain), and
// the explicit methods' instability watch. Not step control.
#pragma once

#include <cstddef>
#include <functional>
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

  // Seconds on a monotonic clock; tests inject their own so no check depends on machine speed.
  using Clock = std::function<double()>;
  static double steady_seconds();

  StallGuard(const IntegratorParameters& p, double t0, Clock clock = steady_seconds)
      : max_steps_(p.max_steps),
        min_step_(p.min_step),
        stall_seconds_(p.stall_seconds),
        stall_strain_(p.stall_strain),
        window_start_(t0),
        clock_(std::move(clock)),
        wall_window_start_(clock_()),
        wall_window_strain_(t0) {}

  // After each step of `method` ending at strain t on the way to t_out: throws SolverError
  // when the run stalled, naming what `describe_limit()` says limits the step (called only then).
  template <class DescribeLimit>
  void after_step(double t, double t_out, const std::string& method, DescribeLimit&& describe_limit) {
    if (const auto why = count_step(t, t_out))
      throw SolverError(fmt::format("{} stalled at strain {:.9g}: {}; the step is limited by {}", method, t, *why,
                                    describe_limit()));
  }
  long steps() const { return steps_; }
  // A checkpoint at strain t: the max_steps count and the wall window start afresh, as in a
  // run resumed from it (the min_step window goes on: close checkpoints would never close it).
  void start_segment(double t);

 private:
  // The stall reason after one more step ending at t, if it stalled.
  std::optional<std::string> count_step(double t, double t_out);
  std::optional<std::string> check_wall_window(double t);

  long max_steps_;
  double min_step_;
  long steps_ = 0;
  long window_steps_ = 0;
  double stall_seconds_, stall_strain_;
  double window_start_;  // strain at the window's first step
  Clock clock_;
  double wall_window_start_, wall_window_strain_;  // clock and strain where the wall window began
};

// An explicit step beyond its stability limit makes a stiff component (an overlap, a stretch)
// alternate in sign from step to step with growing amplitude; no physical motion of these
// overdamped (inertia-free) equations does that.
class GrowingOscillation {
 public:
  static constexpr int kSteps = 8;         // consecutive alternating increments, each larger than the last
  static constexpr double kGrowth = 10;    // and the last kGrowth times the first of the run
  static constexpr double kNoise = 1e-12;  // a1: increments below this are round-off, not an instability
  // and at least this fraction of the step's largest increment: a blow-up dominates the step,
  // while stick/slip chatter of a small component (measured 3e-8 against 1e-4 steps on the
  // two-sphere collision at dt = 1e-4) is bounded by the cone.
  static constexpr double kDominance = 0.1;

  // After one step from `before` to `after`: the component oscillating with growing amplitude
  // (the largest, if several), if any. A change of size (a restart) starts afresh.
  std::optional<std::size_t> after_step(const std::vector<double>& before, const std::vector<double>& after);
  void reset() { last_.clear(); }

 private:
  std::vector<double> last_, first_;  // per component: the last increment, the first of its run
  std::vector<int> run_;              // per component: alternating, growing increments in a row
};

// The component with the largest |rate[k]| (strain units), named by the problem: what limits
// a fixed step (LF_DEM's disp_max rule follows the fastest motion).
std::string fastest_component(const OdeRhs& ode, const std::vector<double>& rate);

}  // namespace oobleck
