// The suspension stress split into its physical parts, and the rheology derived from
// it (η_r and components, N1, N2, particle pressure). Not how the parts are computed:
// problem/force_balance.cpp sums the pair contributions.
#pragma once

#include <array>

#include "oobleck/geometry/vec3.hpp"

namespace oobleck {

// Volume-averaged stress contributions, hydrodynamic units (force / a1²).
struct StressComponents {
  Mat3 solvent = Mat3::Zero();    // 2η0 E∞
  Mat3 einstein = Mat3::Zero();   // one-body stresslets (20/3)πη0 a³ E∞
  Mat3 hydro = Mat3::Zero();      // lubrication stresslets of pairs out of contact
  Mat3 contact = Mat3::Zero();    // contact springs (normal + tangential): r ⊗ F
  Mat3 dashpot = Mat3::Zero();    // normal dashpot r ⊗ F, plus tangential resistance in contact
  Mat3 repulsion = Mat3::Zero();  // double-layer r ⊗ F
  Mat3 total() const { return solvent + einstein + hydro + contact + dashpot + repulsion; }
  Mat3 particle() const { return einstein + hydro + contact + dashpot + repulsion; }
  StressComponents& operator+=(const StressComponents& o);
  StressComponents scaled(double s) const;
};

// Everything normalized by η0 γ̇ (so the xz entries are viscosities).
struct Rheology {
  double viscosity = 0;  // η_r, including the solvent 1 and Einstein 5φ/2
  double solvent = 0, einstein = 0, hydro = 0, contact = 0, dashpot = 0, repulsion = 0;
  double n1 = 0, n2 = 0, pressure = 0;  // N1 = σxx − σzz, N2 = σzz − σyy, Π = −tr(σ_particle)/3
  // Eigenvalues of the symmetric total and contact (springs) stress, ascending, over |tr|.
  std::array<double, 3> total_eigenvalues{}, contact_eigenvalues{};
};

// η0 γ̇ in hydrodynamic units for the given (dimensionless) shear rate γ̇/γ̇_ref.
Rheology rheology(const StressComponents& s, double shear_rate);

// Eigenvalues of the symmetric part, ascending, divided by |trace| (or 1 if traceless).
std::array<double, 3> normalized_eigenvalues(const Mat3& m);

}  // namespace oobleck
