#include "oobleck/problem/particle_stress.hpp"

#include "oobleck/geometry/simple_shear.hpp"
#include "oobleck/hydrodynamics/stokes_drag.hpp"
#include "oobleck/problem/force_balance.hpp"

namespace oobleck {

std::vector<Mat3> particle_stresses(const ForceBalance& balance, const Eigen::VectorXd& u, double shear_rate) {
  const Mat3 e = imposed_rate_of_strain<double>(shear_rate);
  const std::vector<double>& radii = balance.radii();
  std::vector<Mat3> share(radii.size());
  for (std::size_t i = 0; i < radii.size(); ++i) share[i] = einstein_stresslet(radii[i], e);
  const PairList& pairs = balance.pairs();
  const std::vector<PairTerms>& terms = balance.terms();
  // The pair terms of ForceBalance::stress, each shared equally by its two particles.
  for (std::size_t s = 0; s < terms.size(); ++s) {
    const PairTerms& t = terms[s];
    if (!t.interacting) continue;
    const Vec3& r = t.geometry.r;
    auto dipole = [&](const Vec3& f) -> Mat3 { return 0.5 * (r * f.transpose() + f * r.transpose()); };
    Mat3 pair = Mat3::Zero();
    if (t.resistance.active) {
      const Vec12T<double> v = balance.pair_velocity(s, u);
      pair += t.resistance.stresslet(v, e);
      if (t.touching) pair += dipole(t.resistance.dashpot_force(v, e, r));
    }
    if (t.touching) pair += dipole(t.contact.force_i);
    pair += dipole(-t.repulsion * t.geometry.normal);
    share[static_cast<std::size_t>(pairs[s].i)] += 0.5 * pair;
    share[static_cast<std::size_t>(pairs[s].j)] += 0.5 * pair;
  }
  const double volume = balance.box().volume();
  for (Mat3& m : share) m /= volume;
  return share;
}

}  // namespace oobleck
