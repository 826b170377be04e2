#include "oobleck/integrators/stall_guard.hpp"

#include <algorithm>
#include <cmath>

namespace oobleck {

std::optional<std::string> StallGuard::count_step(double t, double t_out) {
  ++steps_;
  if (steps_ >= max_steps_ && t < t_out)
    return fmt::format("integrator.max_steps = {} steps taken, short of strain {:.9g}", max_steps_, t_out);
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

std::string fastest_component(const OdeRhs& ode, const std::vector<double>& rate) {
  if (rate.empty()) return "nothing (no unknowns)";
  std::size_t fastest = 0;
  for (std::size_t k = 1; k < rate.size(); ++k)
    if (std::abs(rate[k]) > std::abs(rate[fastest])) fastest = k;
  return fmt::format("{} (the fastest rate, |dy/dstrain| = {:.3g})", ode.component_name(fastest), std::abs(rate[fastest]));
}

}  // namespace oobleck
