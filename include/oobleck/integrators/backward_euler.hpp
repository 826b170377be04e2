// Fixed-step backward Euler: each step solved by KINSOL Newton in force-balance form on
// (y, u), G = [y − y_n − dt g(y, u); R(y) u − F(y)], with the problem's sparse Newton
// solve (no R⁻¹ in the residual). Uses the problem's SUNDIALS parts and its DAE system.
// Not adaptive.
#pragma once

#include <memory>

#include "oobleck/integrators/sundials_integrator.hpp"

namespace oobleck {

class BackwardEuler final : public SundialsIntegrator {
 public:
  BackwardEuler(const SundialsProblem& problem, DaeSystem& dae, const IntegratorParameters& p, double t0);

  void advance(double t_out) override;
  IntegratorStats stats() const override;
  std::string name() const override { return "backward-euler"; }

 private:
  void create() override;
  void destroy() override;
  static constexpr int kMaxHalvings = 6;  // a failed step is retried as halves, at most this deep
  // Residual evaluations one KINSol call may make (50 Newton iterations of ~20 each is far
  // above what a converging solve needs). KINSOL 6.4's line search has no cap of its own: its
  // backtracking loop ends only when the step length falls below rlmin, and a step length
  // that underflows to 0 or becomes NaN (a residual overflowing at relaxation_time 1e300, a
  // Newton direction with inf/NaN) never does, so KINSol spun for good. Past this budget the
  // solve is a solver failure (exit 3 with a diagnosis).
  static constexpr long kMaxResidualsPerSolve = 1000;
  void step(double dt, int halvings = 0);
  void settle();  // Coulomb projection after a step, then the velocities of the projected state
  static int residual_callback(N_Vector w, N_Vector g, void* self);
  static int jacobian_callback(N_Vector w, N_Vector g, SUNMatrix, void* self, N_Vector, N_Vector);

  DaeSystem& dae_;
  std::unique_ptr<sundials::Vector> w_, uscale_, fscale_;
  double dt_ = 0;
  double t_out_ = 0;  // the strain advance() is heading for (the stall check's end)
  std::vector<double> u_, y_old_;
  long iterations_done_ = 0, setups_done_ = 0;
  long solve_residuals_ = 0;       // residual evaluations of the current KINSol call
  bool last_residual_finite_ = true;  // for the diagnosis when the budget runs out
};

}  // namespace oobleck
