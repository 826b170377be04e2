// `oobleck methods`: the integrator table (integrators/registry.hpp) as text, or as the JSON
// rows of study/integrator_rows.hpp. Not the table itself.
#pragma once

namespace oobleck {

// Prints the table (aligned text, or the rows as a JSON array with `json`); exit code 0.
int command_methods(bool json);

}  // namespace oobleck
