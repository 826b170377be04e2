// `oobleck methods`: the integrator table (integrators/registry.hpp) as text or JSON, and the
// JSON rows every study writes into study.json for the plots. Not the table itself.
#pragma once

#include <nlohmann/json.hpp>

namespace oobleck {

// One object per row, in the table's order: name, kind ("adaptive" | "fixed-step"),
// adaptive, step_keys, exact_events, dae_form, order, description.
nlohmann::json integrator_rows_json();

// Prints the table (aligned text, or the rows as a JSON array with `json`); exit code 0.
int command_methods(bool json);

}  // namespace oobleck
