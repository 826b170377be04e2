#include "oobleck/integrators/cvode_bdf.hpp"

#include <cvode/cvode.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <fmt/format.h>

#include "oobleck/util/errors.hpp"
#include "oobleck/util/interrupt.hpp"
#include "oobleck/util/timer.hpp"

namespace oobleck {

CvodeBdf::CvodeBdf(OdeProblem& problem, const IntegratorParameters& p, double t0)
    : SundialsIntegrator(problem, p, t0) {
  debug_steps_ = std::getenv("OOBLECK_DEBUG_STEPS") != nullptr;  // per-step trace on stderr
  create();
}

CvodeBdf::~CvodeBdf() { destroy(); }

void CvodeBdf::check(int flag, const char* what) {
  if (flag < 0) throw SolverError(fmt::format("CVODE {} failed ({}): {}", what, CVodeGetReturnFlagName(flag), last_message_));
}

void CvodeBdf::create() {
  const std::size_t n = y_.size();
  y_vec_ = std::make_unique<sundials::Vector>(n, ctx_);
  atol_vec_ = std::make_unique<sundials::Vector>(n, ctx_);
  std::copy(y_.begin(), y_.end(), y_vec_->data());
  problem_.absolute_tolerances(params_.atol, atol_vec_->data());
  problem_.hold_modes(t_, y_.data());  // discrete pair states are switched between steps
  mem_ = CVodeCreate(CV_BDF, ctx_);
  if (!mem_) throw SolverError("CVodeCreate failed");
  check(CVodeSetErrHandlerFn(mem_, error_callback, handler_data()), "SetErrHandlerFn");
  check(CVodeInit(mem_, rhs_callback, t_, y_vec_->get()), "Init");
  check(CVodeSetUserData(mem_, this), "SetUserData");
  check(CVodeSVtolerances(mem_, params_.rtol, atol_vec_->get()), "SVtolerances");
  check(CVodeSetMaxOrd(mem_, params_.max_order), "SetMaxOrd");
  check(CVodeSetMaxNumSteps(mem_, params_.max_steps), "SetMaxNumSteps");
  check(CVodeSetMaxConvFails(mem_, 50), "SetMaxConvFails");
  check(CVodeSetMaxNonlinIters(mem_, params_.max_newton_iterations), "SetMaxNonlinIters");
  check(CVodeSetMaxErrTestFails(mem_, 50), "SetMaxErrTestFails");
  make_newton_solver([this](const double* b, double* x) { problem_.newton_solve(b, x); });
  check(CVodeSetLinearSolver(mem_, ls_->solver(), ls_->matrix()), "SetLinearSolver");
  check(CVodeSetLinSysFn(mem_, linsys_callback), "SetLinSysFn");
  if (problem_.root_count() > 0) check(CVodeRootInit(mem_, problem_.root_count(), root_callback), "RootInit");
}

void CvodeBdf::harvest(IntegratorStats& s) const {
  if (!mem_) return;
  long v = 0;
  CVodeGetNumSteps(mem_, &v), s.steps += v;
  CVodeGetNumRhsEvals(mem_, &v), s.rhs_evals += v;
  CVodeGetNumNonlinSolvIters(mem_, &v), s.newton_iters += v;
  CVodeGetNumNonlinSolvConvFails(mem_, &v), s.nonlinear_fails += v;
  CVodeGetNumErrTestFails(mem_, &v), s.error_test_fails += v;
  CVodeGetNumLinSolvSetups(mem_, &v), s.linear_setups += v;
}

void CvodeBdf::destroy() {
  harvest(done_);  // CVodeReInit/CVodeFree zero the counters: keep them
  if (mem_) CVodeFree(&mem_);
  mem_ = nullptr;
  ls_.reset();
}

IntegratorStats CvodeBdf::stats() const {
  IntegratorStats s = done_;
  harvest(s);
  s.newton_refreshes = refreshes_;
  s.linear_setups += refreshes_;
  s.wall_seconds = wall_;
  return s;
}

void CvodeBdf::advance(double t_out) {
  WallTimer timer;
  while (t_ < t_out) {
    check_interrupt();
    check(CVodeSetStopTime(mem_, t_out), "SetStopTime");  // set per segment: there is no ClearStopTime
    double t_reached = t_;
    const int flag = CVode(mem_, t_out, y_vec_->get(), &t_reached, CV_ONE_STEP);
    rethrow_pending();
    check(flag, "step");
    CVodeGetLastStep(mem_, &last_step_);
    if (debug_steps_) {
      int order = 0;
      long ncf = 0, netf = 0, nni = 0, nsetups = 0;
      CVodeGetLastOrder(mem_, &order);
      CVodeGetNumNonlinSolvConvFails(mem_, &ncf);
      CVodeGetNumErrTestFails(mem_, &netf);
      CVodeGetNumNonlinSolvIters(mem_, &nni);
      CVodeGetNumLinSolvSetups(mem_, &nsetups);
      // The component with the largest weighted local error estimate: what limits h.
      sundials::Vector ele(y_.size(), ctx_), ewt(y_.size(), ctx_);
      CVodeGetEstLocalErrors(mem_, ele.get());
      CVodeGetErrWeights(mem_, ewt.get());
      std::size_t worst = 0;
      double worst_error = -1;
      for (std::size_t k = 0; k < y_.size(); ++k)
        if (const double e = std::abs(ele.data()[k] * ewt.data()[k]); e > worst_error) worst_error = e, worst = k;
      std::fprintf(stderr, "step t=%.8f h=%.3e q=%d nni=%ld ncf=%ld netf=%ld setups=%ld refresh=%ld err=%.2f at %s\n",
                   t_reached, last_step_, order, nni, ncf, netf, nsetups, refreshes_, worst_error,
                   problem_.component_name(worst).c_str());
    }
    t_ = t_reached;
    std::copy(y_vec_->data(), y_vec_->data() + y_.size(), y_.begin());
    if (flag == CV_ROOT_RETURN) {
      std::vector<int> which(problem_.root_count());
      CVodeGetRootInfo(mem_, which.data());
      ++done_.root_events;
      if (problem_.handle_roots(t_, y_.data(), which.data()) > 0) {
        reinitialize();  // the contact state switched (and stretches may have jumped): start afresh
      }
      continue;
    }
    if (t_ < t_out && problem_.needs_restart(t_, y_.data())) {
      restart();
    } else {
      problem_.hold_modes(t_, y_.data());  // the new contact and range states, from this step end
    }
  }
  wall_ += timer.seconds();
}

int CvodeBdf::rhs_callback(double t, N_Vector y, N_Vector ydot, void* self_ptr) {
  auto* self = static_cast<CvodeBdf*>(self_ptr);
  return self->guarded([&] { self->problem_.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)); });
}

int CvodeBdf::linsys_callback(double t, N_Vector y, N_Vector, SUNMatrix, booleantype jok, booleantype* jcur,
                              double gamma, void* self_ptr, N_Vector, N_Vector, N_Vector) {
  auto* self = static_cast<CvodeBdf*>(self_ptr);
  return self->guarded([&] {
    // A fresh linearization unless CVODE says the Jacobian is still good and the contact
    // set is unchanged (then only γ is new).
    *jcur = self->problem_.newton_setup(t, N_VGetArrayPointer(y), gamma, jok == SUNTRUE) ? SUNTRUE : SUNFALSE;
  });
}

int CvodeBdf::root_callback(double t, N_Vector y, double* g, void* self_ptr) {
  auto* self = static_cast<CvodeBdf*>(self_ptr);
  try {
    self->problem_.roots(t, N_VGetArrayPointer(y), g);
    return 0;
  } catch (...) {  // CVODE has no recoverable root-function failure: every one is rethrown
    self->pending_ = std::current_exception();
    return -1;
  }
}

}  // namespace oobleck
