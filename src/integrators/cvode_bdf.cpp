#include "oobleck/integrators/cvode_bdf.hpp"

#include <cvode/cvode.h>

#include <cmath>
#include <cstdio>

#include "oobleck/util/errors.hpp"

namespace oobleck {

CvodeBdf::CvodeBdf(const SundialsProblem& problem, OdeNewtonSystem& newton, RootEvents* events,
                   const IntegratorParameters& p, double t0)
    : SundialsStepper(problem, events, p, t0), newton_(newton) {
  create();
}

void CvodeBdf::create() {
  const std::size_t n = y_.size();
  y_vec_ = std::make_unique<sundials::Vector>(n, ctx_);
  atol_vec_ = std::make_unique<sundials::Vector>(n, ctx_);
  std::copy(y_.begin(), y_.end(), y_vec_->data());
  ode_.absolute_tolerances(params_.atol, atol_vec_->data());
  steps_.hold_modes(t_, y_.data());  // discrete pair states are switched between steps
  mem_ = sundials::SolverMemory::cvode_bdf(ctx_);
  void* mem = mem_.get();
  require(CVodeSetErrHandlerFn(mem, error_callback, handler_data()), "CVodeSetErrHandlerFn");
  require(CVodeInit(mem, rhs_callback, t_, y_vec_->get()), "CVodeInit");
  require(CVodeSetUserData(mem, this), "CVodeSetUserData");
  require(CVodeSVtolerances(mem, params_.rtol, atol_vec_->get()), "CVodeSVtolerances");
  require(CVodeSetMaxOrd(mem, params_.max_order), "CVodeSetMaxOrd");
  require(CVodeSetMaxNumSteps(mem, params_.max_steps), "CVodeSetMaxNumSteps");
  require(CVodeSetMaxConvFails(mem, 50), "CVodeSetMaxConvFails");
  require(CVodeSetMaxNonlinIters(mem, params_.max_newton_iterations), "CVodeSetMaxNonlinIters");
  require(CVodeSetMaxErrTestFails(mem, 50), "CVodeSetMaxErrTestFails");
  make_newton_solver([this](const double* b, double* x) { newton_.newton_solve(b, x); });
  require(CVodeSetLinearSolver(mem, ls_->solver(), ls_->matrix()), "CVodeSetLinearSolver");
  require(CVodeSetLinSysFn(mem, linsys_callback), "CVodeSetLinSysFn");
  // Asked at every creation: a rebuilt pair list may bring the first pairs (and roots).
  if (events_ && events_->root_count() > 0)
    require(CVodeRootInit(mem, events_->root_count(), root_callback), "CVodeRootInit");
}

// A contact started or ended (contact roots): the same memory and linear solver, BDF from order 1 at the
// last step's size (CVODE's own first-step estimate would start far smaller).
void CvodeBdf::restart_in_place() {
  harvest(done_);  // CVodeReInit zeroes the counters: keep them
  std::copy(y_.begin(), y_.end(), y_vec_->data());
  void* mem = mem_.get();
  require(CVodeReInit(mem, t_, y_vec_->get()), "CVodeReInit");
  if (last_step_ > 0) require(CVodeSetInitStep(mem, last_step_), "CVodeSetInitStep");
  ++done_.reinits;
}

void CvodeBdf::harvest(IntegratorStats& s) const {
  void* mem = mem_.get();
  long v = 0;
  require(CVodeGetNumSteps(mem, &v), "CVodeGetNumSteps"), s.steps += v;
  require(CVodeGetNumRhsEvals(mem, &v), "CVodeGetNumRhsEvals"), s.rhs_evals += v;
  require(CVodeGetNumNonlinSolvIters(mem, &v), "CVodeGetNumNonlinSolvIters"), s.newton_iters += v;
  require(CVodeGetNumNonlinSolvConvFails(mem, &v), "CVodeGetNumNonlinSolvConvFails"), s.nonlinear_fails += v;
  require(CVodeGetNumErrTestFails(mem, &v), "CVodeGetNumErrTestFails"), s.error_test_fails += v;
  require(CVodeGetNumLinSolvSetups(mem, &v), "CVodeGetNumLinSolvSetups"), s.linear_setups += v;
}

void CvodeBdf::set_stop_time(double t_stop) { require(CVodeSetStopTime(mem_.get(), t_stop), "CVodeSetStopTime"); }

int CvodeBdf::take_step(double t_out, double& t_reached) {
  return CVode(mem_.get(), t_out, y_vec_->get(), &t_reached, CV_ONE_STEP);
}

double CvodeBdf::last_step_size() const {
  double h = 0;
  require(CVodeGetLastStep(mem_.get(), &h), "CVodeGetLastStep");
  return h;
}

bool CvodeBdf::roots_found(int flag, std::vector<int>& which) const {
  if (flag != CV_ROOT_RETURN) return false;
  which.assign(static_cast<std::size_t>(events_->root_count()), 0);
  require(CVodeGetRootInfo(mem_.get(), which.data()), "CVodeGetRootInfo");
  return true;
}

void CvodeBdf::trace_step(double t_reached) const {
  if (!debug_steps_) return;
  void* mem = mem_.get();
  int order = 0;
  long ncf = 0, netf = 0, nni = 0, nsetups = 0;
  require(CVodeGetLastOrder(mem, &order), "CVodeGetLastOrder");
  require(CVodeGetNumNonlinSolvConvFails(mem, &ncf), "CVodeGetNumNonlinSolvConvFails");
  require(CVodeGetNumErrTestFails(mem, &netf), "CVodeGetNumErrTestFails");
  require(CVodeGetNumNonlinSolvIters(mem, &nni), "CVodeGetNumNonlinSolvIters");
  require(CVodeGetNumLinSolvSetups(mem, &nsetups), "CVodeGetNumLinSolvSetups");
  const StepLimit limit = step_limit();
  std::fprintf(stderr, "step t=%.8f h=%.3e q=%d nni=%ld ncf=%ld netf=%ld setups=%ld refresh=%ld err=%.2f at %s\n",
               t_reached, last_step_, order, nni, ncf, netf, nsetups, refreshes_, limit.weighted_error,
               ode_.component_name(limit.component).c_str());
}

void CvodeBdf::weighted_local_errors(std::vector<double>& out) const {
  sundials::Vector ele(y_.size(), ctx_), ewt(y_.size(), ctx_);
  require(CVodeGetEstLocalErrors(mem_.get(), ele.get()), "CVodeGetEstLocalErrors");
  require(CVodeGetErrWeights(mem_.get(), ewt.get()), "CVodeGetErrWeights");
  out.resize(y_.size());
  for (std::size_t k = 0; k < y_.size(); ++k) out[k] = std::abs(ele.data()[k] * ewt.data()[k]);
}

int CvodeBdf::rhs_callback(double t, N_Vector y, N_Vector ydot, void* self_ptr) {
  auto* self = static_cast<CvodeBdf*>(self_ptr);
  return self->guarded([&] { self->ode_.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)); });
}

int CvodeBdf::linsys_callback(double t, N_Vector y, N_Vector, SUNMatrix, booleantype jok, booleantype* jcur,
                              double gamma, void* self_ptr, N_Vector, N_Vector, N_Vector) {
  auto* self = static_cast<CvodeBdf*>(self_ptr);
  return self->guarded([&] {
    // A fresh linearization unless CVODE says the Jacobian is still good and the contact
    // set is unchanged (then only γ is new).
    *jcur = self->newton_.newton_setup(t, N_VGetArrayPointer(y), gamma, jok == SUNTRUE) ? SUNTRUE : SUNFALSE;
  });
}

int CvodeBdf::root_callback(double t, N_Vector y, double* g, void* self_ptr) {
  auto* self = static_cast<CvodeBdf*>(self_ptr);
  try {
    self->events_->roots(t, N_VGetArrayPointer(y), g);
    return 0;
  } catch (...) {  // CVODE has no recoverable root-function failure: every one is rethrown
    self->pending_ = std::current_exception();
    return -1;
  }
}

}  // namespace oobleck
