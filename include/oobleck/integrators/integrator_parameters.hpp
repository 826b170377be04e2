// The integrator's settings, as the case file's [integrator] table gives them (validated by
// the case schema, src/io/case_schema.cpp). Not the integrators themselves (registry.hpp lists those).
#pragma once

#include <optional>
#include <string>

namespace oobleck {

struct IntegratorParameters {
  std::string method = "bdf";      // bdf | bdf-dae | euler | predictor-corrector | backward-euler
  double rtol = 1e-5;              // bdf, bdf-dae: (1e-14, 0.1]
  double atol = 1e-8;              // bdf, bdf-dae: positions (a1); stretches scale with it, > 0
  double stretch_atol_scale = 1;   // bdf, bdf-dae: absolute tolerance of the stretches over atol, > 0
  std::string events = "step-through";  // step-through | contacts | exact (rows with exact_events)
  // predictor-corrector: oobleck's (held modes, ODE stretch rates) | lfdem (LF_DEM's contact update)
  std::string scheme = "oobleck";
  // bdf under stress control: exact (∂γ̇/∂y and ∂f/∂γ in the Newton matrix) | frozen-rate
  std::string stress_jacobian = "frozen-rate";
  std::optional<double> dt;        // fixed-step methods: strain step, > 0
  double disp_max = 1e-3;          // LF_DEM adaptive rule when dt is absent, > 0
  double skin = 0.5;               // pair-list skin, a1 units, > 0
  std::string linear_solver = "cholmod";  // R solves: cholmod | klu
  std::string newton_solver = "gmres";    // Newton matrix: gmres (on CHOLMOD of its symmetric part) | umfpack | klu
  double rhs_tolerance = 1e-8;     // PCG on a stale factor of R (0: refactor every RHS), ≥ 0
  double newton_tolerance = 1e-9;  // GMRES on the Newton matrix, preconditioned by a stale factor (0: factor every setup)
  int max_order = 5;               // bdf: 1..5
  int max_newton_iterations = 4;   // bdf, bdf-dae: per step attempt, 1..20
  // exact events: passes of the sliding contacts' re-check after a switch, 1..100 (each re-solves
  // the force balance; one still switching at the last pass is counted: stats unsettled_slips)
  int slip_passes = 8;
  long max_steps = 100000000;      // per run segment, > 0
  // Stall floor on the mean step over StallGuard::kWindow steps, times max(1, |strain|), > 0.
  // 1e-11: measured smallest window means 3e-5 (quickstart, bdf) and 6e-6 (predictor-corrector,
  // k_n = 1e6), 1e5x above it; the k_n = 1e8 collapse of issue 9 is at ~1e-12.
  double min_step = 1e-11;
  // Wall-clock stall window (every method): less strain than stall_strain x max(1, |strain|)
  // over stall_seconds of wall time is a stall. 120 s / 1e-6: a run that slow needs months per
  // unit strain; the k_n = 1e8 collapse of issue 9 advanced ~1e-9 in 300 s.
  double stall_seconds = 120;  // > 0
  double stall_strain = 1e-6;  // > 0
  // euler, predictor-corrector: cap the disp_max rule at a fraction of the stiffest contact's
  // relaxation time and end a run whose steps oscillate with growing amplitude (docs/numerics.md);
  // false: LF_DEM's plain stepping, neither.
  bool stability_cap = true;
};

}  // namespace oobleck
