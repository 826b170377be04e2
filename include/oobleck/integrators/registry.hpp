// The integrators by name: one row per method (its factory, how its step is controlled, what
// it supports, one line of description), read by make_integrator, the case schema, the
// studies, --help and `oobleck methods`. Not the methods themselves (cvode_bdf.hpp, ...).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "oobleck/integrators/integrator.hpp"

namespace oobleck {

// Which case keys set the step: the error-control tolerances, or a strain step.
enum class StepControl {
  tolerances,      // adaptive, error-controlled: integrator.rtol, atol
  dt_or_disp_max,  // fixed step integrator.dt, or LF_DEM's rule dt = disp_max / max speed when dt is absent
  dt,              // fixed step integrator.dt (required)
};

struct IntegratorRow {
  using Factory = std::unique_ptr<Integrator> (*)(const IntegratorParameters& p, OdeProblem& problem, double t0);

  std::string_view name;  // the value of integrator.method
  Factory make;
  StepControl step_control;
  bool exact_events;  // locates contact events with root functions (integrator.events = "exact")
  bool dae_form;      // integrates the problem's index-1 DAE form (unknowns y and u; rate control only)
  int order;          // formal order of accuracy (adaptive BDF: its highest, integrator.max_order ≤ 5)
  std::string_view description;

  bool adaptive() const { return step_control == StepControl::tolerances; }
  std::string_view kind() const { return adaptive() ? "adaptive" : "fixed-step"; }
  std::string_view step_keys() const;  // "rtol, atol", "dt or disp_max", "dt"
};

// Every integrator, in the order --help, the studies and the plots list them.
const std::vector<IntegratorRow>& integrator_table();

// The row named `name`, or nullptr.
const IntegratorRow* find_integrator(std::string_view name);
// The row named `name`; otherwise InputError "`what` = 'name' is not an integrator (accepted: …)".
const IntegratorRow& integrator_named(std::string_view name, std::string_view what = "integrator.method");

std::vector<std::string_view> integrator_names();
// The names of the rows with `keep(row)`, joined by ", " (e.g. which rows locate events).
template <class Keep>
std::string integrator_names_where(Keep keep) {
  std::string out;
  for (const IntegratorRow& row : integrator_table())
    if (keep(row)) out += (out.empty() ? "" : ", ") + std::string(row.name);
  return out;
}

// What the row of `p.method` cannot honour, as the case key to blame and a message: exact
// events on a row that steps through them, integrator.scheme on a row other than the
// predictor-corrector, a row that needs dt without it, the DAE form
// under stress control. nullopt when the keys fit the row (or p.method is not a row).
struct IntegratorKeyConflict {
  std::string key;  // dotted case key
  std::string message;
};
std::optional<IntegratorKeyConflict> integrator_key_conflict(const IntegratorParameters& p, bool rate_control);

// The table as aligned text lines (name, kind, step keys, events, form, description): --help.
std::string integrator_table_text();

}  // namespace oobleck
