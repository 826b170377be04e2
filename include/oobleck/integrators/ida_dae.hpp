// Adaptive BDF on the index-1 DAE (IDA): unknowns (y, u) with the force balance as
// algebraic rows, F = [y' − g(y, u); R(y) u − F(y)], so no solve per residual and one
// sparse factorization per Newton setup. Uses the problem's SUNDIALS parts and its DAE
// system; no root functions. Not the ODE form (cvode_bdf.hpp).
#pragma once

#include <memory>

#include "oobleck/integrators/sundials_integrator.hpp"

namespace oobleck {

class IdaDae final : public SundialsStepper {
 public:
  IdaDae(const SundialsProblem& problem, DaeSystem& dae, const IntegratorParameters& p, double t0);

  std::string name() const override { return "bdf-dae"; }

 private:
  void create() override;
  void set_stop_time(double t_stop) override;
  int take_step(double t_out, double& t_reached) override;
  double last_step_size() const override;
  const double* solution() const override { return yy_->data(); }
  bool roots_found(int, std::vector<int>&) const override { return false; }  // no root functions (exact events: bdf)
  void weighted_local_errors(std::vector<double>& out) const override;
  void harvest(IntegratorStats& into) const override;
  static int residual_callback(double t, N_Vector yy, N_Vector yp, N_Vector rr, void* self);
  static int jacobian_callback(double t, double cj, N_Vector yy, N_Vector yp, N_Vector rr, SUNMatrix, void* self,
                               N_Vector, N_Vector, N_Vector);

  DaeSystem& dae_;
  std::unique_ptr<sundials::Vector> yy_, yp_, atol_, id_;
};

}  // namespace oobleck
