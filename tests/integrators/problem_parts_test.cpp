// Every integrator on a problem that is not a suspension and implements only the parts that
// integrator takes (problem/ode_problem.hpp): the stiff Prothero-Robinson equation
// y' = −λ (y − sin t) + cos t, y(0) = 0, whose solution is sin t for every λ, in ODE and in
// DAE form (u = y' as the algebraic unknown). Orders and stiff step counts against theory.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "oobleck/integrators/backward_euler.hpp"
#include "oobleck/integrators/cvode_bdf.hpp"
#include "oobleck/integrators/fixed_step.hpp"
#include "oobleck/integrators/ida_dae.hpp"

using namespace oobleck;

namespace {

// Prothero-Robinson: no particles, no root functions, no restarts beyond keeping the state.
class ProtheroRobinson final : public OdeRhs,
                               public OdeNewtonSystem,
                               public NewtonRelinearization,
                               public DaeSystem,
                               public StepHooks {
 public:
  explicit ProtheroRobinson(double lambda) : lambda_(lambda) {}

  std::size_t size() const override { return 1; }
  std::vector<double> state() const override { return {y0_}; }
  void rhs(double t, const double* y, double* ydot) override { ydot[0] = slope(t, y[0]); }
  void absolute_tolerances(double atol, double* out) const override { out[0] = atol; }

  bool newton_setup(double, const double*, double gamma, bool) override {
    gamma_ = gamma;
    return true;
  }
  void newton_solve(const double* b, double* z) override { z[0] = b[0] / (1 + gamma_ * lambda_); }  // M = 1 + γλ
  bool newton_stale() const override { return false; }
  void newton_refresh() override {}

  // F = [y' − u; u − slope(t, y)]; IDA's Jacobian ∂F/∂(y, u) + (1/γ) ∂F/∂(y', u') = [[1/γ, −1], [λ, 1]].
  std::size_t algebraic_size() const override { return 1; }
  void algebraic_state(double t, const double* y, double* u) override { u[0] = slope(t, y[0]); }
  void dae_residual(double t, const double* y, const double* yp, const double* u, double* res_y,
                    double* res_u) override {
    res_y[0] = yp[0] - u[0];
    res_u[0] = u[0] - slope(t, y[0]);
  }
  void dae_setup(double, const double*, const double*, double gamma) override { gamma_ = gamma; }
  void dae_solve(const double* b_y, const double* b_u, double* dy, double* du) override {
    const double det = 1 / gamma_ + lambda_;  // of [[1/γ, −1], [λ, 1]]
    dy[0] = (b_y[0] + b_u[0]) / det;
    du[0] = (b_u[0] / gamma_ - lambda_ * b_y[0]) / det;
  }

  void restart(double, const double* y) override { y0_ = y[0]; }

 private:
  double slope(double t, double y) const { return -lambda_ * (y - std::sin(t)) + std::cos(t); }

  double lambda_;
  double y0_ = 0;
  double gamma_ = 0;
};

IntegratorParameters fixed_step(const char* method, double dt) {
  IntegratorParameters p;
  p.method = method;
  p.dt = dt;
  return p;
}

IntegratorParameters adaptive(const char* method, double rtol) {
  IntegratorParameters p;
  p.method = method;
  p.rtol = rtol;
  p.atol = 1e-12;
  p.max_newton_iterations = 4;
  return p;
}

// |y(1) − sin 1| of `integrator`, run to t = 1.
double error_at_one(Integrator& integrator) {
  integrator.advance(1.0);
  EXPECT_DOUBLE_EQ(integrator.time(), 1.0);
  return std::abs(integrator.state()[0] - std::sin(1.0));
}

double explicit_error(ExplicitStepper::Scheme scheme, double dt) {
  ProtheroRobinson problem(1.0);
  ExplicitStepper stepper(problem, problem, fixed_step("euler", dt), 0.0, scheme);
  return error_at_one(stepper);
}

double backward_euler_error(double lambda, double dt) {
  ProtheroRobinson problem(lambda);
  BackwardEuler stepper(SundialsProblem{problem, problem, problem}, problem, fixed_step("backward-euler", dt), 0.0);
  return error_at_one(stepper);
}

}  // namespace

TEST(ProblemParts, explicit_euler_is_first_order_and_predictor_corrector_second) {
  using Scheme = ExplicitStepper::Scheme;
  const double euler = explicit_error(Scheme::euler, 1e-3), euler_half = explicit_error(Scheme::euler, 5e-4);
  const double heun = explicit_error(Scheme::predictor_corrector, 1e-2);
  const double heun_half = explicit_error(Scheme::predictor_corrector, 5e-3);
  EXPECT_NEAR(std::log2(euler / euler_half), 1.0, 0.05);
  EXPECT_NEAR(std::log2(heun / heun_half), 2.0, 0.1);
  EXPECT_LT(heun, 1e-4);
}

TEST(ProblemParts, backward_euler_is_first_order_and_stable_far_beyond_the_explicit_limit) {
  const double coarse = backward_euler_error(1.0, 1e-2), fine = backward_euler_error(1.0, 5e-3);
  EXPECT_NEAR(std::log2(coarse / fine), 1.0, 0.05);
  // λ dt = 1e4: explicit Euler would blow up (|1 − λ dt| > 1); the implicit step stays within
  // O(dt/λ) of sin t (the Prothero-Robinson error of a stiff L-stable method).
  EXPECT_LT(backward_euler_error(1e6, 1e-2), 1e-7);
}

TEST(ProblemParts, cvode_bdf_meets_its_tolerance_on_a_stiff_problem_in_few_steps) {
  ProtheroRobinson problem(1e6);
  CvodeBdf bdf(SundialsProblem{problem, problem, problem}, problem, nullptr, adaptive("bdf", 1e-8), 0.0);
  EXPECT_LT(error_at_one(bdf), 1e-7);
  // An explicit method needs t λ / 2 = 5e5 steps for stability alone.
  EXPECT_LT(bdf.stats().steps, 2000);
  EXPECT_GT(bdf.stats().linear_setups, 0);
}

TEST(ProblemParts, ida_meets_its_tolerance_on_the_dae_form) {
  ProtheroRobinson problem(1e6);
  IdaDae ida(SundialsProblem{problem, problem, problem}, problem, adaptive("bdf-dae", 1e-8), 0.0);
  EXPECT_LT(error_at_one(ida), 1e-7);
  EXPECT_LT(ida.stats().steps, 2000);
}

namespace {

// y' = 1 from y = 0 with one root function g = y − 1/2: the event is at t = 1/2.
class ConstantDrift final : public OdeRhs,
                            public OdeNewtonSystem,
                            public NewtonRelinearization,
                            public RootEvents,
                            public StepHooks {
 public:
  std::size_t size() const override { return 1; }
  std::vector<double> state() const override { return {y0_}; }
  void rhs(double, const double*, double* ydot) override { ydot[0] = 1; }
  void absolute_tolerances(double atol, double* out) const override { out[0] = atol; }
  bool newton_setup(double, const double*, double, bool) override { return true; }
  void newton_solve(const double* b, double* z) override { z[0] = b[0]; }  // ∂f/∂y = 0: M = 1
  bool newton_stale() const override { return false; }
  void newton_refresh() override {}
  int root_count() const override { return 1; }
  void roots(double, const double* y, double* g) override { g[0] = y[0] - 0.5; }
  int handle_roots(double t, double*, const int* which) override {
    event_times.push_back(t);
    event_directions.push_back(which[0]);
    return 1;  // a switch: the integrator re-initializes from restart()
  }
  void restart(double, const double* y) override { y0_ = y[0]; }

  std::vector<double> event_times;
  std::vector<int> event_directions;

 private:
  double y0_ = 0;
};

}  // namespace

TEST(ProblemParts, cvode_bdf_locates_a_root_of_the_events_part_and_restarts_there) {
  ConstantDrift problem;
  CvodeBdf bdf(SundialsProblem{problem, problem, problem}, problem, &problem, adaptive("bdf", 1e-8), 0.0);
  bdf.advance(1.0);
  ASSERT_EQ(problem.event_times.size(), 1u);
  EXPECT_NEAR(problem.event_times[0], 0.5, 1e-10);
  EXPECT_EQ(problem.event_directions[0], 1);  // g increasing
  EXPECT_EQ(bdf.stats().root_events, 1);
  EXPECT_NEAR(bdf.state()[0], 1.0, 1e-10);
}
