#include "oobleck/integrators/sundials_integrator.hpp"

#include <fmt/format.h>

#include "oobleck/util/interrupt.hpp"
#include "oobleck/util/timer.hpp"

namespace oobleck {

SundialsIntegrator::SundialsIntegrator(const SundialsProblem& problem, const IntegratorParameters& p, double t0)
    : ode_(problem.ode),
      steps_(problem.steps),
      relinearization_(problem.relinearization),
      params_(p),
      t_(t0),
      y_(problem.ode.state()),
      stall_guard_(p, t0) {}

void SundialsIntegrator::reinitialize() {
  steps_.restart(t_, y_.data());
  y_ = ode_.state();
  destroy();
  create();  // fresh memory: the state length may have changed (ReInit does not check it)
  ++done_.reinits;
}

void SundialsIntegrator::rebuild() {
  reinitialize();
  ++done_.rebuilds;
}

void SundialsIntegrator::restart() {
  rebuild();
  stall_guard_.start_segment(t_);
}

void SundialsIntegrator::rethrow_pending() {
  if (!pending_) return;
  auto e = pending_;
  pending_ = nullptr;
  std::rethrow_exception(e);
}

void SundialsIntegrator::make_newton_solver(std::function<void(const double* b, double* x)> solve) {
  ls_ = std::make_unique<sundials::ForwardingLinearSolver>(
      ctx_, [this, solve = std::move(solve)](const double* b, double* x) {
        return guarded([&] {
          if (relinearization_.newton_stale()) {  // the contact set changed since the setup: re-linearize here
            relinearization_.newton_refresh();
            ++refreshes_;
          }
          solve(b, x);
        });
      });
}

void SundialsIntegrator::error_callback(int, const char* module, const char* function, char* msg, void* self) {
  static_cast<SundialsIntegrator*>(self)->last_message_ = fmt::format("{} {}: {}", module, function, msg);
}

SundialsStepper::~SundialsStepper() {
  if (debug_steps_ && mem_) mem_.print_all_stats(stderr);  // the last instance: never destroy()ed
}

void SundialsStepper::advance(double t_out) {
  WallTimer timer;
  std::vector<int> which;
  while (t_ < t_out) {
    check_interrupt();
    set_stop_time(t_out);  // set per segment: there is no ClearStopTime
    double t_reached = t_;
    const int flag = take_step(t_out, t_reached);
    rethrow_pending();
    if (flag < 0)
      throw SolverError(fmt::format("{} step failed ({}): {}", mem_.package(), mem_.flag_name(flag), last_message_));
    last_step_ = last_step_size();
    trace_step(t_reached);
    t_ = t_reached;
    stall_guard_.after_step(t_, t_out, name(), [this] { return describe_step_limit(); });
    std::copy(solution(), solution() + y_.size(), y_.begin());
    if (roots_found(flag, which)) {
      ++done_.root_events;
      if (events_->handle_roots(t_, y_.data(), which.data()) > 0) {
        // The contact state switched (and stretches may have jumped): start afresh.
        if (!events_->switches_keep_layout()) {
          reinitialize();
        } else if (t_ < t_out && steps_.needs_restart(t_, y_.data())) {
          rebuild();  // the skin is used up: the pair list first (hold_modes follows in create)
        } else {
          steps_.hold_modes(t_, y_.data());
          restart_in_place();
        }
      }
      continue;
    }
    if (t_ < t_out && steps_.needs_restart(t_, y_.data())) {
      rebuild();
    } else {
      steps_.hold_modes(t_, y_.data());  // the new contact and range states, from this step end
    }
  }
  wall_ += timer.seconds();
}

SundialsStepper::StepLimit SundialsStepper::step_limit() const {
  std::vector<double> weighted;
  weighted_local_errors(weighted);
  StepLimit worst{0, -1};
  for (std::size_t k = 0; k < y_.size(); ++k)
    if (weighted[k] > worst.weighted_error) worst = {k, weighted[k]};
  return worst;
}

std::string SundialsStepper::describe_step_limit() const {
  const StepLimit limit = step_limit();
  return fmt::format("{} (weighted local error {:.3g}; last step {:.3g})", ode_.component_name(limit.component),
                     limit.weighted_error, last_step_);
}

IntegratorStats SundialsStepper::stats() const {
  IntegratorStats s = done_;
  if (mem_) harvest(s);
  s.newton_refreshes = refreshes_;
  s.linear_setups += refreshes_;
  s.wall_seconds = wall_;
  return s;
}

void SundialsStepper::destroy() {
  if (mem_) {
    harvest(done_);  // *ReInit and *Free zero the counters: keep them
    if (debug_steps_) mem_.print_all_stats(stderr);
  }
  mem_.reset();
  ls_.reset();
}

}  // namespace oobleck
