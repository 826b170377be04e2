#include "oobleck/integrators/integrator.hpp"

#include "oobleck/integrators/backward_euler.hpp"
#include "oobleck/integrators/cvode_bdf.hpp"
#include "oobleck/integrators/fixed_step.hpp"
#include "oobleck/integrators/ida_dae.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

IntegratorStats& IntegratorStats::operator+=(const IntegratorStats& o) {
  steps += o.steps;
  rhs_evals += o.rhs_evals;
  newton_iters += o.newton_iters;
  nonlinear_fails += o.nonlinear_fails;
  error_test_fails += o.error_test_fails;
  linear_setups += o.linear_setups;
  newton_refreshes += o.newton_refreshes;
  root_events += o.root_events;
  reinits += o.reinits;
  rebuilds += o.rebuilds;
  wall_seconds += o.wall_seconds;
  assembly_seconds += o.assembly_seconds;
  factorization_seconds += o.factorization_seconds;
  solve_seconds += o.solve_seconds;
  factorizations += o.factorizations;
  pcg_iterations += o.pcg_iterations;
  newton_setup_seconds += o.newton_setup_seconds;
  newton_factorization_seconds += o.newton_factorization_seconds;
  newton_solve_seconds += o.newton_solve_seconds;
  newton_factorizations += o.newton_factorizations;
  gmres_iterations += o.gmres_iterations;
  return *this;
}

std::unique_ptr<Integrator> make_integrator(const IntegratorParameters& p, OdeProblem& problem, double t0) {
  if (p.method == "bdf") return std::make_unique<CvodeBdf>(problem, p, t0);
  if (p.method == "bdf-dae") return std::make_unique<IdaDae>(problem, p, t0);
  if (p.method == "backward-euler") return std::make_unique<BackwardEuler>(problem, p, t0);
  if (p.method == "euler") return std::make_unique<ExplicitStepper>(problem, p, t0, ExplicitStepper::Scheme::euler);
  if (p.method == "predictor-corrector")
    return std::make_unique<ExplicitStepper>(problem, p, t0, ExplicitStepper::Scheme::predictor_corrector);
  throw InputError("integrator.method = '" + p.method +
                   "' is not available (accepted: bdf, bdf-dae, euler, predictor-corrector, backward-euler)");
}

}  // namespace oobleck
