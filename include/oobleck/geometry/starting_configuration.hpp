// The limits a configuration read from a file must meet to start a run from: radii, positions
// near the box, a Lees-Edwards strain the run's clock resolves, overlaps. Not the structural
// checks (sizes, finite numbers: Configuration::validate) nor the fit to the case (case_file_fit).
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "oobleck/geometry/configuration.hpp"

namespace oobleck {

// Radii in a1 units (a1 = 1 is the small species): 1e-300 made the resistance matrix singular.
inline constexpr double kMinStartRadius = 1e-3, kMaxStartRadius = 1e3;
// Box lengths a position may lie outside [0, L) per axis; the run wraps it into the box. Beyond
// that (1e17 in a 14-wide box) the wrapped position has lost every digit.
inline constexpr double kMaxBoxExcursion = 1.0;
// |strain| = |disp| / lz: at 1e20 a strain step of 1 was lost in the rounding of the clock (the
// run "finished" with none of it done); at 1e6 the clock still resolves 1e-9.
inline constexpr double kMaxStartStrain = 1e6;
// The deepest overlap a_i + a_j − r accepted, as a fraction of the pair's mean radius (a_i + a_j)/2.
// Measured: the thickened states of tests/regression/data overlap up to 0.0448, LF_DEM's sheared runs 0.026.
inline constexpr double kMaxStartOverlap = 0.1;

// The first particle that breaks a limit above (radius, position, then the strain: particle 0).
struct StartingProblem {
  std::size_t particle = 0;
  std::string reason;  // what is wrong and the accepted range
};
std::optional<StartingProblem> starting_problem(const Configuration& configuration);
// The first position beyond kMaxBoxExcursion (of particle i, or of any): the limit a run file's
// configurations meet too (they are written wrapped; a snapshot's 1e300 was exported as 0).
std::optional<StartingProblem> position_problem(const Configuration& configuration, std::size_t i);
std::optional<StartingProblem> position_problem(const Configuration& configuration);

// The deepest overlap between two particles (minimum image at the configuration's strain).
struct DeepestOverlap {
  std::size_t i = 0, j = 0;     // i < j
  double depth = 0;             // a_i + a_j − r
  double relative = 0;          // depth / ((a_i + a_j)/2)
  std::size_t overlapping = 0;  // pairs with depth > 0
};
// Call after starting_problem() found none (positions near the box, radii in range).
DeepestOverlap deepest_overlap(const Configuration& configuration);

}  // namespace oobleck
