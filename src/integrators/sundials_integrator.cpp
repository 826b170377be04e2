#include "oobleck/integrators/sundials_integrator.hpp"

#include <fmt/format.h>

namespace oobleck {

SundialsIntegrator::SundialsIntegrator(OdeProblem& problem, const IntegratorParameters& p, double t0)
    : problem_(problem), params_(p), t_(t0), y_(problem.state()) {}

void SundialsIntegrator::reinitialize() {
  problem_.restart(t_, y_.data());
  y_ = problem_.state();
  destroy();
  create();  // fresh memory: the state length may have changed (ReInit does not check it)
  ++done_.reinits;
}

void SundialsIntegrator::restart() {
  reinitialize();
  ++done_.rebuilds;
}

void SundialsIntegrator::rethrow_pending() {
  if (!pending_) return;
  auto e = pending_;
  pending_ = nullptr;
  std::rethrow_exception(e);
}

void SundialsIntegrator::make_newton_solver(std::function<void(const double* b, double* x)> solve) {
  ls_ = std::make_unique<sundials::ForwardingLinearSolver>(ctx_, [this, solve = std::move(solve)](const double* b, double* x) {
    return guarded([&] {
      if (problem_.newton_stale()) {  // the contact set changed since the setup: re-linearize here
        problem_.newton_refresh();
        ++refreshes_;
      }
      solve(b, x);
    });
  });
}

void SundialsIntegrator::error_callback(int, const char* module, const char* function, char* msg, void* self) {
  static_cast<SundialsIntegrator*>(self)->last_message_ = fmt::format("{} {}: {}", module, function, msg);
}

}  // namespace oobleck
