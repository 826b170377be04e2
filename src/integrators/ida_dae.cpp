#include "oobleck/integrators/ida_dae.hpp"

#include <ida/ida.h>

#include <fmt/format.h>

#include "oobleck/util/errors.hpp"
#include "oobleck/util/interrupt.hpp"
#include "oobleck/util/timer.hpp"

namespace oobleck {

IdaDae::IdaDae(OdeProblem& problem, const IntegratorParameters& p, double t0)
    : SundialsIntegrator(problem, p, t0) {
  if (problem.root_count() > 0) throw InputError("integrator.events = exact needs integrator.method = bdf");
  create();
}

IdaDae::~IdaDae() { destroy(); }

void IdaDae::check(int flag, const char* what) {
  if (flag < 0) throw SolverError(fmt::format("IDA {} failed ({}): {}", what, IDAGetReturnFlagName(flag), last_message_));
}

void IdaDae::create() {
  const std::size_t ny = y_.size(), nu = problem_.algebraic_size(), n = ny + nu;
  yy_ = std::make_unique<sundials::Vector>(n, ctx_);
  yp_ = std::make_unique<sundials::Vector>(n, ctx_);
  atol_ = std::make_unique<sundials::Vector>(n, ctx_);
  id_ = std::make_unique<sundials::Vector>(n, ctx_);
  // Consistent initial values: u from the force balance, y' = g(y, u), u' = 0.
  double* yy = yy_->data();
  double* yp = yp_->data();
  std::copy(y_.begin(), y_.end(), yy);
  problem_.hold_modes(t_, y_.data());  // discrete pair states are switched between steps
  problem_.algebraic_state(t_, y_.data(), yy + ny);
  problem_.rhs(t_, y_.data(), yp);
  std::fill(yp + ny, yp + n, 0.0);
  problem_.absolute_tolerances(params_.atol, atol_->data());
  // Velocities: a velocity error δu moves the state by ~h δu; same absolute scale.
  std::fill(atol_->data() + ny, atol_->data() + n, params_.atol);
  std::fill(id_->data(), id_->data() + ny, 1.0);
  std::fill(id_->data() + ny, id_->data() + n, 0.0);
  mem_ = IDACreate(ctx_);
  if (!mem_) throw SolverError("IDACreate failed");
  check(IDASetErrHandlerFn(mem_, error_callback, handler_data()), "SetErrHandlerFn");
  check(IDAInit(mem_, residual_callback, t_, yy_->get(), yp_->get()), "Init");
  check(IDASetUserData(mem_, this), "SetUserData");
  check(IDASVtolerances(mem_, params_.rtol, atol_->get()), "SVtolerances");
  check(IDASetId(mem_, id_->get()), "SetId");
  check(IDASetSuppressAlg(mem_, SUNTRUE), "SetSuppressAlg");  // index 1: u is not error-tested
  check(IDASetMaxOrd(mem_, params_.max_order), "SetMaxOrd");
  check(IDASetMaxNumSteps(mem_, params_.max_steps), "SetMaxNumSteps");
  check(IDASetMaxConvFails(mem_, 50), "SetMaxConvFails");
  check(IDASetMaxNonlinIters(mem_, params_.max_newton_iterations), "SetMaxNonlinIters");
  check(IDASetMaxErrTestFails(mem_, 50), "SetMaxErrTestFails");
  make_newton_solver([this, ny](const double* b, double* x) { problem_.dae_solve(b, b + ny, x, x + ny); });
  check(IDASetLinearSolver(mem_, ls_->solver(), ls_->matrix()), "SetLinearSolver");
  check(IDASetJacFn(mem_, jacobian_callback), "SetJacFn");
}

void IdaDae::harvest(IntegratorStats& s) const {
  if (!mem_) return;
  long v = 0;
  IDAGetNumSteps(mem_, &v), s.steps += v;
  IDAGetNumResEvals(mem_, &v), s.rhs_evals += v;
  IDAGetNumNonlinSolvIters(mem_, &v), s.newton_iters += v;
  IDAGetNumNonlinSolvConvFails(mem_, &v), s.nonlinear_fails += v;
  IDAGetNumErrTestFails(mem_, &v), s.error_test_fails += v;
  IDAGetNumLinSolvSetups(mem_, &v), s.linear_setups += v;
}

void IdaDae::destroy() {
  harvest(done_);
  if (mem_) IDAFree(&mem_);
  mem_ = nullptr;
  ls_.reset();
}

IntegratorStats IdaDae::stats() const {
  IntegratorStats s = done_;
  harvest(s);
  s.newton_refreshes = refreshes_;
  s.linear_setups += refreshes_;
  s.wall_seconds = wall_;
  return s;
}

void IdaDae::advance(double t_out) {
  WallTimer timer;
  while (t_ < t_out) {
    check_interrupt();
    check(IDASetStopTime(mem_, t_out), "SetStopTime");
    double t_reached = t_;
    const int flag = IDASolve(mem_, t_out, &t_reached, yy_->get(), yp_->get(), IDA_ONE_STEP);
    rethrow_pending();
    check(flag, "step");
    IDAGetLastStep(mem_, &last_step_);
    t_ = t_reached;
    std::copy(yy_->data(), yy_->data() + y_.size(), y_.begin());
    if (t_ < t_out && problem_.needs_restart(t_, y_.data())) {
      restart();
    } else {
      problem_.hold_modes(t_, y_.data());
    }
  }
  wall_ += timer.seconds();
}

int IdaDae::residual_callback(double t, N_Vector yy, N_Vector yp, N_Vector rr, void* self_ptr) {
  auto* self = static_cast<IdaDae*>(self_ptr);
  return self->guarded([&] {
    const std::size_t ny = self->y_.size();
    const double* y = N_VGetArrayPointer(yy);
    double* r = N_VGetArrayPointer(rr);
    self->problem_.dae_residual(t, y, N_VGetArrayPointer(yp), y + ny, r, r + ny);
  });
}

int IdaDae::jacobian_callback(double t, double cj, N_Vector yy, N_Vector, N_Vector, SUNMatrix, void* self_ptr,
                              N_Vector, N_Vector, N_Vector) {
  auto* self = static_cast<IdaDae*>(self_ptr);
  return self->guarded([&] {
    const double* y = N_VGetArrayPointer(yy);
    self->problem_.dae_setup(t, y, y + self->y_.size(), 1.0 / cj);
  });
}

}  // namespace oobleck
