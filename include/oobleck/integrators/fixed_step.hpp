// Fixed-step integrators on the same right-hand side: explicit Euler and LF_DEM's
// predictor-corrector (Heun), with a fixed dt or LF_DEM's rule dt = disp_max / max speed,
// and the Coulomb projection after each step. Uses only the problem's right-hand side and
// step hooks. Not adaptive error control.
#pragma once

#include "oobleck/integrators/integrator.hpp"
#include "oobleck/integrators/stall_guard.hpp"

namespace oobleck {

class ExplicitStepper final : public Integrator {
 public:
  enum class Scheme { euler, predictor_corrector };
  ExplicitStepper(OdeRhs& ode, StepHooks& steps, const IntegratorParameters& p, double t0, Scheme scheme);

  void advance(double t_out) override;
  void restart() override;
  double time() const override { return t_; }
  const std::vector<double>& state() const override { return y_; }
  IntegratorStats stats() const override { return stats_; }
  double last_step() const override { return last_step_; }
  std::string name() const override { return scheme_ == Scheme::euler ? "euler" : "predictor-corrector"; }

 private:
  OdeRhs& ode_;
  StepHooks& steps_;
  IntegratorParameters params_;
  Scheme scheme_;
  double t_ = 0, last_step_ = 0;
  std::vector<double> y_, f0_, f1_, y1_;
  IntegratorStats stats_;
  StallGuard stall_guard_;
};

// Largest step of LF_DEM's rule (strain units) when the speeds are tiny (dilute systems).
inline constexpr double kMaxAdaptiveStep = 1e-2;

}  // namespace oobleck
