// Fixed-step integrators on the same right-hand side: explicit Euler and LF_DEM's
// predictor-corrector (Heun), with a fixed dt or LF_DEM's rule dt = disp_max / max speed (by
// default capped by the stiffest contact's stability limit), the Coulomb projection after each
// step, and a watch for the growing oscillation of an unstable step; and LF_DEM's own
// predictor-corrector (scheme lfdem: its contact update after each move, its step rule). Uses
// only the problem's right-hand side and step hooks. Not adaptive error control.
#pragma once

#include "oobleck/integrators/integrator.hpp"
#include "oobleck/integrators/stall_guard.hpp"

namespace oobleck {

class ExplicitStepper final : public Integrator {
 public:
  // lfdem: LF_DEM's predictor-corrector step for step (StepHooks::lfdem_after_predictor).
  enum class Scheme { euler, predictor_corrector, lfdem };
  ExplicitStepper(OdeRhs& ode, StepHooks& steps, const IntegratorParameters& p, double t0, Scheme scheme);

  void advance(double t_out) override;
  void restart() override;
  double time() const override { return t_; }
  const std::vector<double>& state() const override { return y_; }
  IntegratorStats stats() const override { return stats_; }
  double last_step() const override { return last_step_; }
  std::string name() const override { return scheme_ == Scheme::euler ? "euler" : "predictor-corrector"; }

 private:
  // The step at (t_, y_) after its first evaluation, landing on t_out; sets stiffest_ and capped_.
  double step_size(double t_out);
  std::string describe_step_limit(double dt) const;
  void rebuild();  // re-initialize after the problem's pair-list rebuild (the stall counters go on)
  // One LF_DEM step from (t_, y_) toward t_out, evaluations by `eval`; returns its dt.
  template <class Eval>
  double lfdem_step(double t_out, Eval& eval);

  OdeRhs& ode_;
  StepHooks& steps_;
  IntegratorParameters params_;
  Scheme scheme_;
  double t_ = 0, last_step_ = 0;
  std::vector<double> y_, f0_, f1_, y1_, y_before_;
  IntegratorStats stats_;
  StallGuard stall_guard_;
  GrowingOscillation oscillation_;
  ContactRelaxation stiffest_;  // at the last step's start (with the stability cap)
  bool capped_ = false;         // the last step was set by the stability cap
};

// Largest step of LF_DEM's rule (strain units) when the speeds are tiny (dilute systems).
inline constexpr double kMaxAdaptiveStep = 1e-2;
// integrator.stability_cap: dt ≤ kStabilityFraction × the stiffest contact's relaxation time τ.
// Euler and Heun are stable on a relaxing mode for dt < 2τ; the margin of 4 covers a contact
// network stiffer than its stiffest pair alone (docs/numerics.md).
inline constexpr double kStabilityFraction = 0.5;

}  // namespace oobleck
