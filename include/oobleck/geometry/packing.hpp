// Random overlap-free bidisperse sphere packings (`oobleck init`): soft spheres relaxed by FIRE.
// Not a jammed-packing or equilibrium (hard-sphere Monte Carlo) generator: the structure is a quench's.
#pragma once

#include <string_view>

#include "oobleck/geometry/configuration.hpp"

namespace oobleck {

// cubic: Lx = Ly = Lz. slab: Lx = Lz = L (the x-z shear plane is square), Ly = L/2.
enum class BoxShape { cubic, slab };

// "cubic" | "slab"; anything else throws std::invalid_argument naming both.
BoxShape parse_box_shape(std::string_view name);

struct PackingOptions {
  int n = 0;
  double phi = 0;                  // total volume fraction, split equally between the species
  double size_ratio = 1.4;         // a2/a1 (a1 = 1)
  unsigned seed = 1;
  BoxShape box = BoxShape::cubic;
  double min_gap = 0.0;            // requested smallest surface gap h = |r| − a_i − a_j (a1 units)
  double time_limit_seconds = 600;
};

struct PackingReport {
  double min_gap = 0;  // smallest surface gap achieved over all pairs, minimum image (a1 units)
  int small_count = 0, large_count = 0;
  double phi = 0;      // achieved volume fraction (equals the request to round-off)
  double seconds = 0;
  long iterations = 0;  // FIRE steps
};

// n_large = round(n / (1 + size_ratio³)), n_small = n − n_large: equal species volume fractions
// (n = 512, ratio 1.4 → 375 small + 137 large, as in LF_DEM). Small particles come first.
// Positions are in [0, L), strain 0; the result is a deterministic function of the options
// (except for the time limit). Throws std::invalid_argument for n < 2, phi ∉ (0, 0.64],
// size_ratio < 1, min_gap < 0 or a box too small for one large sphere; throws SolverError
// (a std::runtime_error) when no packing is found within the time limit.
Configuration generate_packing(const PackingOptions& options, PackingReport* report = nullptr);

}  // namespace oobleck
