// Adaptive, error-controlled BDF (CVODE) with the problem's exact sparse Newton solve,
// stepping through contact events (or locating them with root functions) and restarting
// at pair-list rebuilds. Not the problem's physics.
#pragma once

#include <exception>
#include <memory>

#include "oobleck/integrators/integrator.hpp"
#include "oobleck/integrators/sundials_support.hpp"

namespace oobleck {

class CvodeBdf final : public Integrator {
 public:
  CvodeBdf(OdeProblem& problem, const IntegratorParameters& p, double t0);
  ~CvodeBdf() override;

  void advance(double t_out) override;
  void restart() override;
  double time() const override { return t_; }
  const std::vector<double>& state() const override { return y_; }
  IntegratorStats stats() const override;
  double last_step() const override { return last_step_; }
  std::string name() const override { return "bdf"; }

 private:
  void create();   // CVODE memory for the problem's current state and size
  void destroy();  // accumulate counters, free CVODE memory
  void harvest(IntegratorStats& into) const;
  static int rhs_callback(double t, N_Vector y, N_Vector ydot, void* self);
  static int linsys_callback(double t, N_Vector y, N_Vector fy, SUNMatrix a, booleantype jok, booleantype* jcur,
                             double gamma, void* self, N_Vector, N_Vector, N_Vector);
  static int root_callback(double t, N_Vector y, double* g, void* self);
  static void error_callback(int code, const char* module, const char* function, char* msg, void* self);
  void check(int flag, const char* what);

  OdeProblem& problem_;
  IntegratorParameters params_;
  sundials::Context ctx_;
  std::unique_ptr<sundials::Vector> y_vec_, atol_vec_;
  std::unique_ptr<sundials::ForwardingLinearSolver> ls_;
  void* mem_ = nullptr;
  double t_ = 0, last_step_ = 0;
  std::vector<double> y_;
  IntegratorStats done_;  // counters of CVODE instances already freed
  long refreshes_ = 0;
  std::exception_ptr pending_;
  std::string last_message_;
  double wall_ = 0;
  bool debug_steps_ = false;
};

}  // namespace oobleck
