#include "oobleck/integrators/fixed_step.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "oobleck/util/errors.hpp"
#include "oobleck/util/interrupt.hpp"
#include "oobleck/util/timer.hpp"

namespace oobleck {

ExplicitStepper::ExplicitStepper(OdeRhs& ode, StepHooks& steps, const IntegratorParameters& p, double t0, Scheme scheme)
    : ode_(ode), steps_(steps), params_(p), scheme_(scheme), t_(t0), y_(ode.state()), stall_guard_(p, t0) {}

void ExplicitStepper::restart() {
  steps_.restart(t_, y_.data());
  y_ = ode_.state();
  ++stats_.rebuilds;
  ++stats_.reinits;
}

void ExplicitStepper::advance(double t_out) {
  WallTimer timer;
  auto eval = [&](double t, const std::vector<double>& y, std::vector<double>& f) {
    f.resize(y.size());
    try {
      ode_.rhs(t, y.data(), f.data());
    } catch (const RecoverableFailure& e) {
      throw SolverError(fmt::format("{} at strain {:.6g}: {}", name(), t, e.what()));
    }
    ++stats_.rhs_evals;
  };
  while (t_ < t_out) {
    check_interrupt();
    // The same discrete pair states as the implicit methods: decided at the step start
    // (stick/slip with the slip-reversal test) and held over the step, so every method
    // integrates one model and the cross-checks compare integrators, not friction rules.
    steps_.hold_modes(t_, y_.data());
    eval(t_, y_, f0_);
    double dt = params_.dt ? *params_.dt
                           : std::min(kMaxAdaptiveStep, params_.disp_max / std::max(steps_.max_relative_speed(), 1e-300));
    // Land exactly on the output strain (no sliver step just before it).
    if (t_ + dt > t_out - 1e-9 * dt) dt = t_out - t_;
    const std::size_t n = y_.size();
    if (scheme_ == Scheme::euler) {
      for (std::size_t k = 0; k < n; ++k) y_[k] += dt * f0_[k];
    } else {
      y1_.resize(n);
      for (std::size_t k = 0; k < n; ++k) y1_[k] = y_[k] + dt * f0_[k];
      steps_.project(t_ + dt, y1_.data());
      eval(t_ + dt, y1_, f1_);
      for (std::size_t k = 0; k < n; ++k) y_[k] += 0.5 * dt * (f0_[k] + f1_[k]);
    }
    t_ = (dt == t_out - t_) ? t_out : t_ + dt;
    steps_.project(t_, y_.data());
    last_step_ = dt;
    ++stats_.steps;
    stall_guard_.after_step(t_, t_out, name(), [&] {
      const std::string rule = params_.dt ? "the fixed integrator.dt"
                                          : fmt::format("integrator.disp_max = {:.3g} over the largest relative speed {:.3g}",
                                                        params_.disp_max, steps_.max_relative_speed());
      return fmt::format("{}: step {:.3g}; at its start {}", rule, dt, fastest_component(ode_, f0_));
    });
    if (t_ < t_out && steps_.needs_restart(t_, y_.data())) restart();
  }
  stats_.wall_seconds += timer.seconds();
}

}  // namespace oobleck
