// From a validated case to what the suspension problem is built from: model parameters in
// hydrodynamic units, solver choices, tolerances. Not the case parser (io/case_file.hpp).
#pragma once

#include "oobleck/io/parameters.hpp"
#include "oobleck/problem/suspension.hpp"

namespace oobleck {

// Model parameters in hydrodynamic units from a case (k_n per reference rate, F_R* = 1/rate).
SuspensionSettings settings_from_case(const CaseParameters& c);

}  // namespace oobleck
