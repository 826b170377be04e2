#include "oobleck/integrators/stall_guard.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace oobleck {

double StallGuard::steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void StallGuard::start_segment(double t) {
  // The min_step window goes on: checkpoints closer than kWindow steps would never close it.
  steps_ = 0;
  wall_window_strain_ = t;
  wall_window_start_ = clock_();
}

std::optional<std::string> StallGuard::check_wall_window(double t) {
  const double now = clock_(), elapsed = now - wall_window_start_;
  if (elapsed < stall_seconds_) return std::nullopt;
  const double progress = t - wall_window_strain_;
  wall_window_start_ = now;
  wall_window_strain_ = t;
  const double least = stall_strain_ * std::max(1.0, std::abs(t));
  if (progress >= least) return std::nullopt;
  return fmt::format(
      "the strain advanced {:.3g} in the last {:.3g} s of wall time, below integrator.stall_strain = {:.3g} "
      "x max(1, |strain|) per integrator.stall_seconds = {:.3g} s",
      progress, elapsed, stall_strain_, stall_seconds_);
}

std::optional<std::string> StallGuard::count_step(double t, double t_out) {
  ++steps_;
  if (steps_ >= max_steps_ && t < t_out)
    return fmt::format("integrator.max_steps = {} steps taken since the last checkpoint, short of strain {:.9g}", max_steps_, t_out);
  if (auto why = check_wall_window(t)) return why;
  if (++window_steps_ < kWindow) return std::nullopt;
  // Strain progress, not the sum of steps: a located event returns before its step's end.
  const double mean_step = (t - window_start_) / static_cast<double>(kWindow);
  const double floor = min_step_ * std::max(1.0, std::abs(t));
  window_steps_ = 0;
  window_start_ = t;
  if (mean_step >= floor) return std::nullopt;
  return fmt::format("the mean step over the last {} steps, {:.3g}, is below integrator.min_step = {:.3g} x max(1, |strain|)",
                     kWindow, mean_step, min_step_);
}

std::optional<std::size_t> GrowingOscillation::after_step(const std::vector<double>& before,
                                                          const std::vector<double>& after) {
  const std::size_t n = after.size();
  if (before.size() != n) return reset(), std::nullopt;
  if (last_.size() != n) {
    last_.assign(n, 0.0);
    first_.assign(n, 0.0);
    run_.assign(n, 0);
  }
  double largest = 0;
  for (std::size_t k = 0; k < n; ++k) largest = std::max(largest, std::abs(after[k] - before[k]));
  std::optional<std::size_t> worst;
  double worst_increment = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double d = after[k] - before[k], size = std::abs(d);
    if (d * last_[k] < 0 && size > std::abs(last_[k])) {
      if (run_[k]++ == 0) first_[k] = std::abs(last_[k]);
    } else {
      run_[k] = 0;
    }
    last_[k] = d;
    if (run_[k] >= kSteps && size > kGrowth * first_[k] && size > kNoise && size >= kDominance * largest &&
        size > worst_increment) {
      worst = k;
      worst_increment = size;
    }
  }
  return worst;
}

std::string fastest_component(const OdeRhs& ode, const std::vector<double>& rate) {
  if (rate.empty()) return "nothing (no unknowns)";
  std::size_t fastest = 0;
  for (std::size_t k = 1; k < rate.size(); ++k)
    if (std::abs(rate[k]) > std::abs(rate[fastest])) fastest = k;
  return fmt::format("{} (the fastest rate, |dy/dstrain| = {:.3g})", ode.component_name(fastest), std::abs(rate[fastest]));
}

}  // namespace oobleck
