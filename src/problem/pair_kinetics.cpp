#include "oobleck/problem/pair_kinetics.hpp"

#include <unsupported/Eigen/AutoDiff>

#include "oobleck/problem/force_balance.hpp"

namespace oobleck {

namespace {

template <class T>
Mat3T<T> strain_tensor(double shear_rate) {
  Mat3T<T> e = Mat3T<T>::Zero();
  e(0, 2) = e(2, 0) = T(0.5 * shear_rate);
  return e;
}

// Pair force vector for T-valued separation and stretch, and velocity v.
template <class T>
Vec12T<T> pair_force(const PairTermsT<T>& t, const Vec12T<T>& v, double shear_rate) {
  Vec12T<T> f = t.conservative_force();
  if (t.resistance.active) {
    f += t.resistance.strain_forcing(strain_tensor<T>(shear_rate), t.geometry.r);
    f += t.resistance.force(v);
  }
  return f;
}

template <int N>
using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>>;

}  // namespace

void slot_kinetics(const SlotInputs& in, const ModelParameters& m, Vec12T<double>* force, Vec3* rate) {
  const PairTerms t = evaluate_pair<double>(in.r, in.stretch, in.ai, in.aj, m, in.mode);
  if (force) *force = t.interacting ? pair_force<double>(t, in.velocity, in.shear_rate) : Vec12T<double>::Zero();
  if (rate)
    *rate = slot_stretch_rate<double>(t.geometry, t.touching, in.stretch, in.velocity, in.shear_rate, m.contact, in.mode);
}

PairLinearization linearize_slot(const SlotInputs& in, const ModelParameters& m) {
  PairLinearization lin;
  // Derivatives in (r, ξ): six directions.
  using D6 = Dual<6>;
  Vec3T<D6> r, xi;
  for (int k = 0; k < 3; ++k) {
    r[k] = D6(in.r[k], 6, k);
    xi[k] = D6(in.stretch[k], 6, 3 + k);
  }
  const Vec12T<D6> v = in.velocity.cast<D6>();
  const PairTermsT<D6> t = evaluate_pair<D6>(r, xi, in.ai, in.aj, m, in.mode);
  if (t.interacting) {
    const Vec12T<D6> f = pair_force<D6>(t, v, in.shear_rate);
    for (int row = 0; row < 12; ++row) {
      const auto& d = f[row].derivatives();
      if (d.size() == 0) continue;  // a constant entry
      lin.force_r.row(row) = d.head<3>().transpose();
      lin.force_stretch.row(row) = d.tail<3>().transpose();
    }
  }
  const Vec3T<D6> rate = slot_stretch_rate<D6>(t.geometry, t.touching, xi, v, in.shear_rate, m.contact, in.mode);
  for (int row = 0; row < 3; ++row) {
    const auto& d = rate[row].derivatives();
    if (d.size() == 0) continue;
    lin.rate_r.row(row) = d.head<3>().transpose();
    lin.rate_stretch.row(row) = d.tail<3>().transpose();
  }
  // Derivatives in the pair velocity: twelve directions (the rate is piecewise linear in u).
  if (t.touching) {
    using D12 = Dual<12>;
    const PairGeometryT<D12> g = make_pair_geometry<D12>(in.r.cast<D12>(), in.ai, in.aj);
    Vec12T<D12> vu;
    for (int k = 0; k < 12; ++k) vu[k] = D12(in.velocity[k], 12, k);
    const Vec3T<D12> ru = slot_stretch_rate<D12>(g, true, in.stretch.cast<D12>(), vu, in.shear_rate, m.contact, in.mode);
    for (int row = 0; row < 3; ++row) {
      const auto& d = ru[row].derivatives();
      if (d.size() == 0) continue;
      lin.rate_u.row(row) = d.transpose();
    }
  }
  return lin;
}

}  // namespace oobleck
