#include "oobleck/problem/pair_kinetics.hpp"

#include <unsupported/Eigen/AutoDiff>

#include "oobleck/problem/force_balance.hpp"

namespace oobleck {

namespace {

// Pair force vector for T-valued separation and history, and velocity v.
template <class T>
Vec12T<T> pair_force(const PairTermsT<T>& t, const Vec12T<T>& v, double shear_rate) {
  Vec12T<T> f = t.conservative_force();
  if (t.resistance.active) {
    f += t.resistance.strain_forcing(imposed_rate_of_strain<T>(shear_rate), t.geometry.r);
    f += t.resistance.force(v);
  }
  return f;
}

template <int N>
using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>>;

template <class Law>
PairLinearization linearize_with(const SlotInputs& in, const ModelParameters& m, const Law& law) {
  constexpr int H = Law::history_size;
  PairLinearization lin(H);
  // Derivatives in (r, ξ): 3 + H directions.
  using DR = Dual<3 + H>;
  Vec3T<DR> r;
  HistoryT<DR, H> xi;
  for (int k = 0; k < 3; ++k) r[k] = DR(in.r[k], 3 + H, k);
  for (int k = 0; k < H; ++k) xi[k] = DR(in.history[k], 3 + H, 3 + k);
  const Vec12T<DR> v = in.velocity.cast<DR>();
  const PairTermsT<DR> t = evaluate_pair<DR>(r, xi, in.ai, in.aj, m, law, in.mode);
  if (t.interacting) {
    const Vec12T<DR> f = pair_force<DR>(t, v, in.shear_rate);
    for (int row = 0; row < 12; ++row) {
      const auto& d = f[row].derivatives();
      if (d.size() == 0) continue;  // a constant entry
      lin.force_r.row(row) = d.template head<3>().transpose();
      lin.force_history.row(row) = d.template tail<H>().transpose();
    }
  }
  const HistoryT<DR, H> rate = law.template rate<DR>(t.geometry, t.touching, xi, v, in.shear_rate, m.contact, in.mode);
  for (int row = 0; row < H; ++row) {
    const auto& d = rate[row].derivatives();
    if (d.size() == 0) continue;
    lin.rate_r.row(row) = d.template head<3>().transpose();
    lin.rate_history.row(row) = d.template tail<H>().transpose();
  }
  // Derivatives in the pair velocity: twelve directions (the rate is piecewise linear in u).
  if (t.touching) {
    using D12 = Dual<12>;
    const PairGeometryT<D12> g = make_pair_geometry<D12>(in.r.cast<D12>(), in.ai, in.aj);
    Vec12T<D12> vu;
    for (int k = 0; k < 12; ++k) vu[k] = D12(in.velocity[k], 12, k);
    const HistoryT<D12, H> history = in.history.template head<H>().template cast<D12>();
    const HistoryT<D12, H> ru = law.template rate<D12>(g, true, history, vu, in.shear_rate, m.contact, in.mode);
    for (int row = 0; row < H; ++row) {
      const auto& d = ru[row].derivatives();
      if (d.size() == 0) continue;
      lin.rate_u.row(row) = d.transpose();
    }
  }
  return lin;
}

}  // namespace

PairLinearization linearize_slot(const SlotInputs& in, const ModelParameters& m) {
  return std::visit([&](const auto& law) { return linearize_with(in, m, law); }, m.law);
}

}  // namespace oobleck
