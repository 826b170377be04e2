#include "oobleck/integrators/backward_euler.hpp"

#include <kinsol/kinsol.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "oobleck/util/errors.hpp"
#include "oobleck/util/interrupt.hpp"
#include "oobleck/util/timer.hpp"

namespace oobleck {

BackwardEuler::BackwardEuler(const SundialsProblem& problem, DaeSystem& dae, const IntegratorParameters& p, double t0)
    : SundialsIntegrator(problem, p, t0), dae_(dae) {
  if (!p.dt) throw InputError("integrator.method = backward-euler needs integrator.dt (a fixed strain step)");
  dt_ = *p.dt;
  create();
}

void BackwardEuler::create() {
  const std::size_t ny = y_.size(), nu = dae_.algebraic_size();
  u_.resize(nu);
  dae_.algebraic_state(t_, y_.data(), u_.data());
  w_ = std::make_unique<sundials::Vector>(ny + nu, ctx_);
  uscale_ = std::make_unique<sundials::Vector>(ny + nu, ctx_);
  fscale_ = std::make_unique<sundials::Vector>(ny + nu, ctx_);
  mem_ = sundials::SolverMemory::kinsol(ctx_);
  void* mem = mem_.get();
  require(KINSetErrHandlerFn(mem, error_callback, handler_data()), "KINSetErrHandlerFn");
  require(KINInit(mem, residual_callback, w_->get()), "KINInit");
  require(KINSetUserData(mem, this), "KINSetUserData");
  make_newton_solver([this](const double* b, double* x) {
    const std::size_t ny = y_.size();
    // J_BE = diag(dt, 1) · J_DAE(α = 1/dt): rescale the state rows.
    std::vector<double> by(b, b + ny);
    for (double& v : by) v /= dt_;
    dae_.dae_solve(by.data(), b + ny, x, x + ny);
  });
  require(KINSetLinearSolver(mem, ls_->solver(), ls_->matrix()), "KINSetLinearSolver");
  require(KINSetJacFn(mem, jacobian_callback), "KINSetJacFn");
  require(KINSetMaxSetupCalls(mem, 1), "KINSetMaxSetupCalls");  // exact Newton: a fresh linearization every iteration
  require(KINSetNumMaxIters(mem, 50), "KINSetNumMaxIters");
  require(KINSetFuncNormTol(mem, 1.0), "KINSetFuncNormTol");
  require(KINSetScaledStepTol(mem, 1e-6), "KINSetScaledStepTol");
}

void BackwardEuler::destroy() {
  mem_.reset();
  ls_.reset();
}

IntegratorStats BackwardEuler::stats() const {
  IntegratorStats s = done_;
  s.newton_iters = iterations_done_;
  s.linear_setups = setups_done_ + refreshes_;
  s.newton_refreshes = refreshes_;

  return s;
}

void BackwardEuler::step(double dt, int halvings) {
  const std::size_t ny = y_.size(), nu = u_.size();
  dt_ = dt;
  y_old_ = y_;
  // Newton starts from the explicit predictor y_n + dt g(y_n, u_n), and if that fails from
  // (y_n, u_n): beyond the explicit stability limit (stiff contacts) the predictor starts
  // far off (measured: KINSOL failed in the first step of the n = 256 thickened state at
  // dt = 1e-4 from the predictor, after 42 steps from y_n), while in smooth stretches with
  // a tight atol y_n is too far for KINSOL's step-length limit.
  std::vector<double> ry(ny), ru(nu), zero(ny, 0.0);
  dae_.dae_residual(t_, y_.data(), zero.data(), u_.data(), ry.data(), ru.data());
  ++done_.rhs_evals;
  double* w = w_->data();
  // Scales: state rows in units of atol; force rows so that a residual r moves the state
  // by about dt·r (R ≥ drag ~ 1): their floor is stiffness × round-off, far below this.
  const double force_scale = dae_.algebraic_scale();
  for (std::size_t k = 0; k < ny; ++k) uscale_->data()[k] = fscale_->data()[k] = 1.0 / params_.atol;
  for (std::size_t k = ny; k < ny + nu; ++k) {
    uscale_->data()[k] = dt / params_.atol;
    fscale_->data()[k] = std::min(dt / params_.atol, 1e12 / force_scale);
  }
  // Contact and stick/slip states are decided at the start of the step (as LF_DEM does):
  // the step's nonlinear system is then smooth and Newton converges.
  steps_.hold_modes(t_, y_.data());
  t_ += dt;  // the residual is evaluated at the new time
  int flag = 0;
  long iterations = 0;
  for (const bool predicted : {true, false}) {
    for (std::size_t k = 0; k < ny; ++k) w[k] = predicted ? y_[k] - dt * ry[k] : y_[k];
    std::copy(u_.begin(), u_.end(), w + ny);
    solve_residuals_ = 0;
    last_residual_finite_ = true;
    flag = KINSol(mem_.get(), w_->get(), KIN_LINESEARCH, uscale_->get(), fscale_->get());
    long more = 0;
    require(KINGetNumNonlinSolvIters(mem_.get(), &more), "KINGetNumNonlinSolvIters");  // per KINSol call
    iterations += more;
    if (flag >= 0 || pending_) break;
  }
  // The modes stay held after the step (as in the BDF integrators): the next hold_modes
  // then sees that a contact was sliding and keeps it sliding unless its slip reversed.
  // Releasing them here made hold_modes re-decide from the geometry alone, and a sliding
  // stretch, which ends each step just inside the growing cone, was held stuck (spring
  // uncapped) every other step: a sliding pair (tests/integrators/sliding_contact_test.cpp)
  // rotated 0.6° behind the converged path at strain 0.9 with dt = 1e-4, converging like
  // dt^0.7; now 0.002°, first order, like explicit Euler.
  iterations_done_ += iterations;
  // A callback stopped the solve (a stop signal, the evaluation budget, a failed evaluation):
  // the step did not happen, so the time goes back to its start (the state never left it),
  // where an interrupted run's checkpoint is written.
  if (pending_) t_ -= dt;
  rethrow_pending();
  if (flag < 0 && halvings < kMaxHalvings) {
    // Newton did not converge: the step is redone as two half steps (counted as a
    // nonlinear failure), so a fixed-step run survives the odd hard contact event.
    t_ -= dt;
    ++done_.nonlinear_fails;
    step(0.5 * dt, halvings + 1);
    settle();
    step(0.5 * dt, halvings + 1);
    return;
  }
  if (flag < 0) {
    double fnorm = 0;
    require(KINGetFuncNorm(mem_.get(), &fnorm), "KINGetFuncNorm");
    throw SolverError(fmt::format("KINSOL failed at strain {:.6g} ({}; scaled residual {:.3g} after {} iterations, tolerance 1; "
                                  "step already halved {} times): {}",
                                  t_, mem_.flag_name(flag), fnorm, iterations, halvings, last_message_));
  }
  std::copy(w, w + ny, y_.begin());
  std::copy(w + ny, w + ny + nu, u_.begin());
  last_step_ = dt;
  ++done_.steps;
  stall_guard_.after_step(t_, t_out_, name(), [&] {
    std::vector<double> rate(ry.size());  // ry = -g(y_n): the rates at the step start
    for (std::size_t k = 0; k < ry.size(); ++k) rate[k] = -ry[k];
    return fmt::format("the fixed integrator.dt (step {:.3g}, halved {} times); at its start {}", dt, halvings,
                       fastest_component(ode_, rate));
  });
}

void BackwardEuler::settle() {
  steps_.project(t_, y_.data());
  dae_.algebraic_state(t_, y_.data(), u_.data());  // consistent velocities after the projection
}

void BackwardEuler::advance(double t_out) {
  WallTimer timer;
  t_out_ = t_out;
  while (t_ < t_out) {
    check_interrupt();
    double dt = *params_.dt;
    const bool last = t_ + dt > t_out - 1e-9 * dt;
    if (last) dt = t_out - t_;
    step(dt);
    if (last) t_ = t_out;
    settle();
    if (t_ < t_out && steps_.needs_restart(t_, y_.data())) rebuild();
  }
  done_.wall_seconds += timer.seconds();
}

int BackwardEuler::residual_callback(N_Vector wv, N_Vector gv, void* self_ptr) {
  auto* self = static_cast<BackwardEuler*>(self_ptr);
  return self->guarded([&] {
    // Inside the solve, not only between steps: one KINSol call can take long (it spun for
    // 40 minutes past SIGTERM before the budget below existed).
    if (interrupt_requested()) throw Interrupted();
    if (++self->solve_residuals_ > kMaxResidualsPerSolve)
      throw SolverError(fmt::format(
          "KINSOL made {} residual evaluations in one solve without converging or giving up, in the step from strain "
          "{:.6g} to {:.6g} (the last residual was {}): its line search did not end (a non-finite or underflowed step "
          "length; are the contact parameters, e.g. contact.relaxation_time, of a sane size?)",
          kMaxResidualsPerSolve, self->t_ - self->dt_, self->t_, self->last_residual_finite_ ? "finite" : "not finite"));
    const std::size_t ny = self->y_.size();
    const double* w = N_VGetArrayPointer(wv);
    double* g = N_VGetArrayPointer(gv);
    std::vector<double> yp(ny);
    for (std::size_t k = 0; k < ny; ++k) yp[k] = (w[k] - self->y_old_[k]) / self->dt_;
    self->dae_.dae_residual(self->t_, w, yp.data(), w + ny, g, g + ny);
    for (std::size_t k = 0; k < ny; ++k) g[k] *= self->dt_;
    ++self->done_.rhs_evals;
    const std::size_t n = ny + self->u_.size();
    self->last_residual_finite_ = std::all_of(g, g + n, [](double v) { return std::isfinite(v); });
  });
}

int BackwardEuler::jacobian_callback(N_Vector wv, N_Vector, SUNMatrix, void* self_ptr, N_Vector, N_Vector) {
  auto* self = static_cast<BackwardEuler*>(self_ptr);
  return self->guarded([&] {
    if (interrupt_requested()) throw Interrupted();
    const double* w = N_VGetArrayPointer(wv);
    self->dae_.dae_setup(self->t_, w, w + self->y_.size(), self->dt_);
    ++self->setups_done_;
  });
}

}  // namespace oobleck
