#include "oobleck/integrators/ida_dae.hpp"

#include <ida/ida.h>

#include <cmath>

#include "oobleck/util/errors.hpp"

namespace oobleck {

IdaDae::IdaDae(const SundialsProblem& problem, DaeSystem& dae, const IntegratorParameters& p, double t0)
    : SundialsStepper(problem, nullptr, p, t0), dae_(dae) {
  create();
}

void IdaDae::create() {
  const std::size_t ny = y_.size(), nu = dae_.algebraic_size(), n = ny + nu;
  yy_ = std::make_unique<sundials::Vector>(n, ctx_);
  yp_ = std::make_unique<sundials::Vector>(n, ctx_);
  atol_ = std::make_unique<sundials::Vector>(n, ctx_);
  id_ = std::make_unique<sundials::Vector>(n, ctx_);
  // Consistent initial values: u from the force balance, y' = g(y, u), u' = 0.
  double* yy = yy_->data();
  double* yp = yp_->data();
  std::copy(y_.begin(), y_.end(), yy);
  steps_.hold_modes(t_, y_.data());  // discrete pair states are switched between steps
  dae_.algebraic_state(t_, y_.data(), yy + ny);
  ode_.rhs(t_, y_.data(), yp);
  std::fill(yp + ny, yp + n, 0.0);
  ode_.absolute_tolerances(params_.atol, atol_->data());
  // Velocities: a velocity error δu moves the state by ~h δu; same absolute scale.
  std::fill(atol_->data() + ny, atol_->data() + n, params_.atol);
  std::fill(id_->data(), id_->data() + ny, 1.0);
  std::fill(id_->data() + ny, id_->data() + n, 0.0);
  mem_ = sundials::SolverMemory::ida(ctx_);
  void* mem = mem_.get();
  require(IDASetErrHandlerFn(mem, error_callback, handler_data()), "IDASetErrHandlerFn");
  require(IDAInit(mem, residual_callback, t_, yy_->get(), yp_->get()), "IDAInit");
  require(IDASetUserData(mem, this), "IDASetUserData");
  require(IDASVtolerances(mem, params_.rtol, atol_->get()), "IDASVtolerances");
  require(IDASetId(mem, id_->get()), "IDASetId");
  require(IDASetSuppressAlg(mem, SUNTRUE), "IDASetSuppressAlg");  // index 1: u is not error-tested
  require(IDASetMaxOrd(mem, params_.max_order), "IDASetMaxOrd");
  require(IDASetMaxNumSteps(mem, params_.max_steps), "IDASetMaxNumSteps");
  require(IDASetMaxConvFails(mem, 50), "IDASetMaxConvFails");
  require(IDASetMaxNonlinIters(mem, params_.max_newton_iterations), "IDASetMaxNonlinIters");
  require(IDASetMaxErrTestFails(mem, 50), "IDASetMaxErrTestFails");
  make_newton_solver([this, ny](const double* b, double* x) { dae_.dae_solve(b, b + ny, x, x + ny); });
  require(IDASetLinearSolver(mem, ls_->solver(), ls_->matrix()), "IDASetLinearSolver");
  require(IDASetJacFn(mem, jacobian_callback), "IDASetJacFn");
}

void IdaDae::harvest(IntegratorStats& s) const {
  void* mem = mem_.get();
  long v = 0;
  require(IDAGetNumSteps(mem, &v), "IDAGetNumSteps"), s.steps += v;
  require(IDAGetNumResEvals(mem, &v), "IDAGetNumResEvals"), s.rhs_evals += v;
  require(IDAGetNumNonlinSolvIters(mem, &v), "IDAGetNumNonlinSolvIters"), s.newton_iters += v;
  require(IDAGetNumNonlinSolvConvFails(mem, &v), "IDAGetNumNonlinSolvConvFails"), s.nonlinear_fails += v;
  require(IDAGetNumErrTestFails(mem, &v), "IDAGetNumErrTestFails"), s.error_test_fails += v;
  require(IDAGetNumLinSolvSetups(mem, &v), "IDAGetNumLinSolvSetups"), s.linear_setups += v;
}

void IdaDae::set_stop_time(double t_stop) { require(IDASetStopTime(mem_.get(), t_stop), "IDASetStopTime"); }

int IdaDae::take_step(double t_out, double& t_reached) {
  return IDASolve(mem_.get(), t_out, &t_reached, yy_->get(), yp_->get(), IDA_ONE_STEP);
}

double IdaDae::last_step_size() const {
  double h = 0;
  require(IDAGetLastStep(mem_.get(), &h), "IDAGetLastStep");
  return h;
}

void IdaDae::weighted_local_errors(std::vector<double>& out) const {
  // The velocities are not error-tested (SetSuppressAlg): their entries are left out.
  sundials::Vector ele(yy_->size(), ctx_), ewt(yy_->size(), ctx_);
  require(IDAGetEstLocalErrors(mem_.get(), ele.get()), "IDAGetEstLocalErrors");
  require(IDAGetErrWeights(mem_.get(), ewt.get()), "IDAGetErrWeights");
  out.resize(y_.size());
  for (std::size_t k = 0; k < y_.size(); ++k) out[k] = std::abs(ele.data()[k] * ewt.data()[k]);
}

int IdaDae::residual_callback(double t, N_Vector yy, N_Vector yp, N_Vector rr, void* self_ptr) {
  auto* self = static_cast<IdaDae*>(self_ptr);
  return self->guarded([&] {
    const std::size_t ny = self->y_.size();
    const double* y = N_VGetArrayPointer(yy);
    double* r = N_VGetArrayPointer(rr);
    self->dae_.dae_residual(t, y, N_VGetArrayPointer(yp), y + ny, r, r + ny);
  });
}

int IdaDae::jacobian_callback(double t, double cj, N_Vector yy, N_Vector, N_Vector, SUNMatrix, void* self_ptr, N_Vector,
                              N_Vector, N_Vector) {
  auto* self = static_cast<IdaDae*>(self_ptr);
  return self->guarded([&] {
    const double* y = N_VGetArrayPointer(yy);
    self->dae_.dae_setup(t, y, y + self->y_.size(), 1.0 / cj);
  });
}

}  // namespace oobleck
