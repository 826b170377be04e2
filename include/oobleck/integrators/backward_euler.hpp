// Fixed-step backward Euler: each step solved by KINSOL Newton in force-balance form on
// (y, u), G = [y − y_n − dt g(y, u); R(y) u − F(y)], with the problem's sparse Newton
// solve (no R⁻¹ in the residual). Not adaptive.
#pragma once

#include <exception>
#include <memory>

#include "oobleck/integrators/integrator.hpp"
#include "oobleck/integrators/sundials_support.hpp"

namespace oobleck {

class BackwardEuler final : public Integrator {
 public:
  BackwardEuler(OdeProblem& problem, const IntegratorParameters& p, double t0);
  ~BackwardEuler() override;

  void advance(double t_out) override;
  void restart() override;
  double time() const override { return t_; }
  const std::vector<double>& state() const override { return y_; }
  IntegratorStats stats() const override;
  double last_step() const override { return last_step_; }
  std::string name() const override { return "backward-euler"; }

 private:
  void create();
  void destroy();
  void step(double dt);
  static int residual_callback(N_Vector w, N_Vector g, void* self);
  static int jacobian_callback(N_Vector w, N_Vector g, SUNMatrix, void* self, N_Vector, N_Vector);
  static void error_callback(int code, const char* module, const char* function, char* msg, void* self);

  OdeProblem& problem_;
  IntegratorParameters params_;
  sundials::Context ctx_;
  std::unique_ptr<sundials::Vector> w_, uscale_, fscale_;
  std::unique_ptr<sundials::ForwardingLinearSolver> ls_;
  void* mem_ = nullptr;
  double t_ = 0, last_step_ = 0, dt_ = 0;
  std::vector<double> y_, u_, y_old_;
  IntegratorStats stats_;
  long iterations_done_ = 0, setups_done_ = 0, refreshes_ = 0;
  std::exception_ptr pending_;
  std::string last_message_;
};

}  // namespace oobleck
