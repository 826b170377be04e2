// Adaptive, error-controlled BDF (CVODE) with the problem's exact sparse Newton solve,
// stepping through contact events (or locating them with root functions) and restarting
// at pair-list rebuilds. Uses the problem's SUNDIALS parts, its ODE Newton system and, for
// exact events, its root functions. Not the problem's physics.
#pragma once

#include <memory>
#include <string>

#include "oobleck/integrators/sundials_integrator.hpp"

namespace oobleck {

class CvodeBdf final : public SundialsStepper {
 public:
  // `events`: root functions to locate when it has any (integrator.events = exact), or nullptr.
  CvodeBdf(const SundialsProblem& problem, OdeNewtonSystem& newton, RootEvents* events, const IntegratorParameters& p,
           double t0);

  std::string name() const override { return "bdf"; }

 private:
  void create() override;
  void set_stop_time(double t_stop) override;
  int take_step(double t_out, double& t_reached) override;
  double last_step_size() const override;
  void restart_in_place() override;
  const double* solution() const override { return y_vec_->data(); }
  bool roots_found(int flag, std::vector<int>& which) const override;
  void trace_step(double t_reached) const override;
  void weighted_local_errors(std::vector<double>& out) const override;
  void harvest(IntegratorStats& into) const override;
  static int rhs_callback(double t, N_Vector y, N_Vector ydot, void* self);
  static int linsys_callback(double t, N_Vector y, N_Vector fy, SUNMatrix a, booleantype jok, booleantype* jcur,
                             double gamma, void* self, N_Vector, N_Vector, N_Vector);
  static int root_callback(double t, N_Vector y, double* g, void* self);

  OdeNewtonSystem& newton_;
  std::unique_ptr<sundials::Vector> y_vec_, atol_vec_;
};

}  // namespace oobleck
