// The counters every run reports (steps, right-hand sides, Newton iterations, failures, events,
// where the time went) and the one table naming them for run.h5, --json, `oobleck info`, sweep.csv
// and the benches. Not an integrator (integrators/integrator.hpp) and not a writer.
//
// Adding a counter: one member below and one row of kIntegratorCounters (a static_assert in
// src/integrators/integrator_stats.cpp fails the build if a member has no row).
#pragma once

#include <string_view>

namespace oobleck {

struct IntegratorStats {
  long steps = 0, rhs_evals = 0, newton_iters = 0, nonlinear_fails = 0, error_test_fails = 0;
  long linear_setups = 0, newton_refreshes = 0, root_events = 0, reinits = 0, rebuilds = 0;
  double wall_seconds = 0;
  // Where the time went (filled from the problem by the run driver; seconds).
  double assembly_seconds = 0, factorization_seconds = 0, solve_seconds = 0;
  long factorizations = 0, pcg_iterations = 0;
  long unsettled_slips = 0;  // the problem's (Suspension::unsettled_slips)
  double newton_setup_seconds = 0, newton_factorization_seconds = 0, newton_solve_seconds = 0;
  long newton_factorizations = 0, gmres_iterations = 0;
  IntegratorStats& operator+=(const IntegratorStats& o);  // every counter of the table
};

// Counters of `now` accumulated since `before` (a run segment after a resume).
IntegratorStats counters_since(const IntegratorStats& now, const IntegratorStats& before);

// solver: the run's own counters (--json "stats"); cost: the breakdown of the linear algebra
// (--json "stats.cost").
enum class CounterGroup { solver, cost };

struct IntegratorCounter {
  std::string_view name;                       // /stats attribute and --json key (interface.md)
  long IntegratorStats::*count = nullptr;      // an event count, or
  double IntegratorStats::*seconds = nullptr;  // a wall-clock time
  CounterGroup group = CounterGroup::solver;
  bool in_sweep = false;  // also a column of sweep.csv
  std::string_view description;

  constexpr std::string_view units() const { return count ? "1" : "s"; }
  constexpr double value(const IntegratorStats& s) const { return count ? static_cast<double>(s.*count) : s.*seconds; }
};

// clang-format off
inline constexpr IntegratorCounter kIntegratorCounters[] = {
    {.name = "steps", .count = &IntegratorStats::steps, .in_sweep = true, .description = "integrator steps taken"},
    {.name = "rhs_evals", .count = &IntegratorStats::rhs_evals, .in_sweep = true,
     .description = "right-hand-side evaluations (force-balance solves)"},
    {.name = "newton_iters", .count = &IntegratorStats::newton_iters, .description = "nonlinear (Newton) iterations"},
    {.name = "error_test_fails", .count = &IntegratorStats::error_test_fails,
     .description = "steps rejected by the local error test"},
    {.name = "nonlinear_fails", .count = &IntegratorStats::nonlinear_fails,
     .description = "nonlinear solver convergence failures"},
    {.name = "linear_setups", .count = &IntegratorStats::linear_setups,
     .description = "Newton matrix set-ups (Jacobian refreshes)"},
    {.name = "newton_refreshes", .count = &IntegratorStats::newton_refreshes,
     .description = "Newton matrices re-linearized in a solve: the contact set changed since the set-up"},
    {.name = "events", .count = &IntegratorStats::root_events,
     .description = "contact events located exactly (root finding)"},
    {.name = "reinits", .count = &IntegratorStats::reinits,
     .description = "integrator re-initializations (events, rebuilds, checkpoints)"},
    {.name = "rebuilds", .count = &IntegratorStats::rebuilds,
     .description = "integrator restarts at pair-list rebuilds and checkpoints"},
    {.name = "unsettled_slips", .count = &IntegratorStats::unsettled_slips, .in_sweep = true,
     .description = "exact events: sliding-contact re-checks still switching at their last pass (flag \"unsettled\")"},
    {.name = "wall_seconds", .seconds = &IntegratorStats::wall_seconds, .in_sweep = true,
     .description = "wall-clock time of the integration"},
    {.name = "assembly_seconds", .seconds = &IntegratorStats::assembly_seconds, .group = CounterGroup::cost,
     .description = "assembly of the resistance matrix and forces"},
    {.name = "factorization_seconds", .seconds = &IntegratorStats::factorization_seconds, .group = CounterGroup::cost,
     .description = "factorizations of the resistance matrix"},
    {.name = "solve_seconds", .seconds = &IntegratorStats::solve_seconds, .group = CounterGroup::cost,
     .description = "solves with the resistance matrix (direct and PCG)"},
    {.name = "factorizations", .count = &IntegratorStats::factorizations, .group = CounterGroup::cost,
     .description = "resistance-matrix factorizations"},
    {.name = "pcg_iterations", .count = &IntegratorStats::pcg_iterations, .group = CounterGroup::cost,
     .description = "PCG iterations on a stale resistance factor"},
    {.name = "newton_setup_seconds", .seconds = &IntegratorStats::newton_setup_seconds, .group = CounterGroup::cost,
     .description = "assembly of the velocity-space Newton matrix"},
    {.name = "newton_factorization_seconds", .seconds = &IntegratorStats::newton_factorization_seconds,
     .group = CounterGroup::cost, .description = "factorizations of the Newton matrix"},
    {.name = "newton_solve_seconds", .seconds = &IntegratorStats::newton_solve_seconds, .group = CounterGroup::cost,
     .description = "solves with the Newton matrix (direct and GMRES)"},
    {.name = "newton_factorizations", .count = &IntegratorStats::newton_factorizations, .group = CounterGroup::cost,
     .description = "Newton-matrix factorizations"},
    {.name = "gmres_iterations", .count = &IntegratorStats::gmres_iterations, .group = CounterGroup::cost,
     .description = "GMRES iterations on a stale Newton factor"},
};
// clang-format on

// The row of a counter by name (nullptr if none); consteval use checks names at compile time.
constexpr const IntegratorCounter* find_counter(std::string_view name) {
  for (const IntegratorCounter& c : kIntegratorCounters)
    if (c.name == name) return &c;
  return nullptr;
}

}  // namespace oobleck
