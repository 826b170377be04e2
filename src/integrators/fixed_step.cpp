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

void ExplicitStepper::rebuild() {
  steps_.restart(t_, y_.data());
  y_ = ode_.state();
  oscillation_.reset();
  ++stats_.rebuilds;
  ++stats_.reinits;
}

void ExplicitStepper::restart() {
  rebuild();
  stall_guard_.start_segment(t_);
}

double ExplicitStepper::step_size(double t_out) {
  capped_ = false;
  double dt = params_.dt ? *params_.dt
                         : std::min(kMaxAdaptiveStep, params_.disp_max / std::max(steps_.max_relative_speed(), 1e-300));
  if (!params_.dt && params_.stability_cap) {
    stiffest_ = steps_.stiffest_contact();
    const double cap = kStabilityFraction * stiffest_.time;
    if (cap < dt) dt = cap, capped_ = true;
  }
  // Land exactly on the output strain (no sliver step just before it).
  if (t_ + dt > t_out - 1e-9 * dt) dt = t_out - t_;
  return dt;
}

std::string ExplicitStepper::describe_step_limit(double dt) const {
  std::string rule;
  if (params_.dt)
    rule = "the fixed integrator.dt";
  else if (scheme_ == Scheme::lfdem)
    rule = fmt::format("integrator.scheme = \"lfdem\": disp_max = {:.3g} over LF_DEM's step speed {:.3g}",
                       params_.disp_max, steps_.lfdem_step_speed());
  else if (capped_)
    rule = fmt::format("integrator.stability_cap: {} x the relaxation time {:.3g} of {}", kStabilityFraction,
                       stiffest_.time, stiffest_.contact);
  else
    rule = fmt::format("integrator.disp_max = {:.3g} over the largest relative speed {:.3g}", params_.disp_max,
                       steps_.max_relative_speed());
  return fmt::format("{}: step {:.3g}; at its start {}", rule, dt, fastest_component(ode_, f0_));
}

template <class Eval>
double ExplicitStepper::lfdem_step(double t_out, Eval& eval) {
  // LF_DEM re-decides contact and lubrication range at every move: nothing is held.
  steps_.release_modes();
  eval(t_, y_, f0_);  // U⁻ at X(t)
  capped_ = false;
  double dt = params_.dt ? *params_.dt : params_.disp_max / steps_.lfdem_step_speed();
  if (t_ + dt > t_out - 1e-9 * dt) dt = t_out - t_;
  y_before_ = y_;
  const std::size_t n = y_.size();
  y1_.resize(n);
  for (std::size_t k = 0; k < n; ++k) y1_[k] = y_[k] + dt * f0_[k];
  steps_.lfdem_after_predictor(t_, y_before_.data(), t_ + dt, y1_.data());
  eval(t_ + dt, y1_, f1_);  // U⁺ at X'
  for (std::size_t k = 0; k < n; ++k) y_[k] += 0.5 * dt * (f0_[k] + f1_[k]);
  const double t_end = (dt == t_out - t_) ? t_out : t_ + dt;
  steps_.lfdem_after_corrector(t_, y_before_.data(), t_ + dt, y1_.data(), t_end, y_.data());
  t_ = t_end;
  return dt;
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
    if (scheme_ == Scheme::lfdem) {
      last_step_ = lfdem_step(t_out, eval);
      ++stats_.steps;
      stall_guard_.after_step(t_, t_out, name(), [&] { return describe_step_limit(last_step_); });
      if (t_ < t_out && steps_.needs_restart(t_, y_.data())) rebuild();
      continue;
    }
    // The same discrete pair states as the implicit methods: decided at the step start
    // (stick/slip with the slip-reversal test) and held over the step, so every method
    // integrates one model and the cross-checks compare integrators, not friction rules.
    steps_.hold_modes(t_, y_.data());
    eval(t_, y_, f0_);
    const double dt = step_size(t_out);
    y_before_ = y_;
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
    if (const auto k = params_.stability_cap ? oscillation_.after_step(y_before_, y_) : std::nullopt) {
      const ContactRelaxation stiffest = steps_.stiffest_contact();
      throw SolverError(fmt::format(
          "{} unstable at strain {:.9g}: {} alternates in sign with growing amplitude over {} steps (last increment "
          "{:.3g}, step {:.3g}); explicit steps are stable below 2 x the relaxation time {:.3g} of the stiffest "
          "contact, {}",
          name(), t_, ode_.component_name(*k), GrowingOscillation::kSteps, y_[*k] - y_before_[*k], dt, stiffest.time,
          stiffest.contact.empty() ? "none touching" : stiffest.contact));
    }
    stall_guard_.after_step(t_, t_out, name(), [&] { return describe_step_limit(dt); });
    if (t_ < t_out && steps_.needs_restart(t_, y_.data())) rebuild();
  }
  stats_.wall_seconds += timer.seconds();
}

}  // namespace oobleck
