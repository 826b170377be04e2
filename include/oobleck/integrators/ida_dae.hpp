// Adaptive BDF on the index-1 DAE (IDA): unknowns (y, u) with the force balance as
// algebraic rows, F = [y' − g(y, u); R(y) u − F(y)], so no solve per residual and one
// sparse factorization per Newton setup. Not the ODE form (cvode_bdf.hpp).
#pragma once

#include <exception>
#include <memory>

#include "oobleck/integrators/integrator.hpp"
#include "oobleck/integrators/sundials_support.hpp"

namespace oobleck {

class IdaDae final : public Integrator {
 public:
  IdaDae(OdeProblem& problem, const IntegratorParameters& p, double t0);
  ~IdaDae() override;

  void advance(double t_out) override;
  void restart() override;
  double time() const override { return t_; }
  const std::vector<double>& state() const override { return y_; }
  IntegratorStats stats() const override;
  double last_step() const override { return last_step_; }
  std::string name() const override { return "bdf-dae"; }

 private:
  void create();
  void destroy();
  void harvest(IntegratorStats& into) const;
  static int residual_callback(double t, N_Vector yy, N_Vector yp, N_Vector rr, void* self);
  static int jacobian_callback(double t, double cj, N_Vector yy, N_Vector yp, N_Vector rr, SUNMatrix, void* self,
                               N_Vector, N_Vector, N_Vector);
  static void error_callback(int code, const char* module, const char* function, char* msg, void* self);
  void check(int flag, const char* what);

  OdeProblem& problem_;
  IntegratorParameters params_;
  sundials::Context ctx_;
  std::unique_ptr<sundials::Vector> yy_, yp_, atol_, id_;
  std::unique_ptr<sundials::ForwardingLinearSolver> ls_;
  void* mem_ = nullptr;
  double t_ = 0, last_step_ = 0;
  std::vector<double> y_;
  IntegratorStats done_;
  long refreshes_ = 0;
  std::exception_ptr pending_;
  std::string last_message_;
  double wall_ = 0;
};

}  // namespace oobleck
