// Adaptive, error-controlled BDF (CVODE) with the problem's exact sparse Newton solve,
// stepping through contact events (or locating them with root functions) and restarting
// at pair-list rebuilds. Not the problem's physics.
#pragma once

#include <memory>
#include <string>

#include "oobleck/integrators/sundials_integrator.hpp"

namespace oobleck {

class CvodeBdf final : public SundialsIntegrator {
 public:
  CvodeBdf(OdeProblem& problem, const IntegratorParameters& p, double t0);
  ~CvodeBdf() override;

  void advance(double t_out) override;
  IntegratorStats stats() const override;
  std::string name() const override { return "bdf"; }

 private:
  void create() override;
  void destroy() override;
  void harvest(IntegratorStats& into) const;
  static int rhs_callback(double t, N_Vector y, N_Vector ydot, void* self);
  static int linsys_callback(double t, N_Vector y, N_Vector fy, SUNMatrix a, booleantype jok, booleantype* jcur,
                             double gamma, void* self, N_Vector, N_Vector, N_Vector);
  static int root_callback(double t, N_Vector y, double* g, void* self);
  void check(int flag, const char* what);

  std::unique_ptr<sundials::Vector> y_vec_, atol_vec_;
  double wall_ = 0;
  bool debug_steps_ = false;
};

}  // namespace oobleck
