#include "oobleck/integrators/integrator.hpp"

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

// make_integrator is defined with the table, in registry.cpp.

}  // namespace oobleck
