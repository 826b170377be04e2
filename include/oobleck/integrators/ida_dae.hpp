// Adaptive BDF on the index-1 DAE (IDA): unknowns (y, u) with the force balance as
// algebraic rows, F = [y' − g(y, u); R(y) u − F(y)], so no solve per residual and one
// sparse factorization per Newton setup. Not the ODE form (cvode_bdf.hpp).
#pragma once

#include <memory>

#include "oobleck/integrators/sundials_integrator.hpp"

namespace oobleck {

class IdaDae final : public SundialsIntegrator {
 public:
  IdaDae(OdeProblem& problem, const IntegratorParameters& p, double t0);
  ~IdaDae() override;

  void advance(double t_out) override;
  IntegratorStats stats() const override;
  std::string name() const override { return "bdf-dae"; }

 private:
  void create() override;
  void destroy() override;
  void harvest(IntegratorStats& into) const;
  static int residual_callback(double t, N_Vector yy, N_Vector yp, N_Vector rr, void* self);
  static int jacobian_callback(double t, double cj, N_Vector yy, N_Vector yp, N_Vector rr, SUNMatrix, void* self,
                               N_Vector, N_Vector, N_Vector);
  void check(int flag, const char* what);

  std::unique_ptr<sundials::Vector> yy_, yp_, atol_, id_;
  double wall_ = 0;
};

}  // namespace oobleck
