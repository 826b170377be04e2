// Whether a case's pair range fits its box: the minimum image needs the pair-list distance of
// two largest spheres, 2 a_max (1 + max_gap/2) + skin, within half the shortest side. Not the
// pair list itself (geometry/pair_list.hpp), nor the case parser (io/case_file.hpp).
#pragma once

#include <string>

#include "oobleck/geometry/configuration.hpp"
#include "oobleck/io/parameters.hpp"

namespace oobleck {

// The largest system.n (the KeySpec range): a run at phi = 0.56 held 0.37 MB per particle
// (n = 8192: 3.0 GB), so 1e5 particles need ~37 GB; beyond, the allocation decides, not the case.
constexpr long kMaxGeneratedParticles = 100000;

// A generated case (no system.configuration), before generating: the box generate_packing
// makes for system.n, phi, size_ratio and box. Throws InputError naming the keys and what
// fits: the smallest system.n, and the largest integrator.skin and hydrodynamics.max_gap.
void check_generated_box_fits(const CaseParameters& p);

// A configuration read from a file or a checkpoint (`source` names it) against the case's
// pair range: throws InputError naming the largest radius, the box and the keys' accepted ranges.
void check_configuration_fits(const CaseParameters& p, const Configuration& c, const std::string& source);

}  // namespace oobleck
