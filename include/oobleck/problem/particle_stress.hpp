// Per-particle shares of the particle stress: each particle's Einstein stresslet plus half of
// every pair term (lubrication, dashpot, contact, repulsion) it takes part in, over the box volume.
// Not the volume average itself (ForceBalance::stress) and not a rheology (stress.hpp).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "oobleck/geometry/vec3.hpp"

namespace oobleck {

class ForceBalance;

// One 3×3 tensor per particle, hydrodynamic units (force / a1²), at the last assembly of
// `balance` with velocities u (relative to U∞, 6n) at shear rate γ̇/γ̇_ref. Their sum is
// ForceBalance::stress(u, shear_rate).particle() up to round-off (the same terms, split in half).
std::vector<Mat3> particle_stresses(const ForceBalance& balance, const Eigen::VectorXd& u, double shear_rate);

}  // namespace oobleck
