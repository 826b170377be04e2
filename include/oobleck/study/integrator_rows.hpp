// The integrator table (integrators/registry.hpp) as the JSON rows every study writes into
// study.json for the plots, and `oobleck methods --json` prints. Not the table itself.
#pragma once

#include <nlohmann/json.hpp>

namespace oobleck {

// One object per row, in the table's order: name, kind ("adaptive" | "fixed-step"),
// adaptive, step_keys, exact_events, dae_form, order, description.
nlohmann::json integrator_rows_json();

}  // namespace oobleck
