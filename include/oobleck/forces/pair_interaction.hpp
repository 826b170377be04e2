// Everything one pair contributes, composed from the laws (lubrication or dashpot,
// the chosen contact law, repulsion): resistance coefficients, forces, torques.
// Not assembly into the global system (problem/force_balance.hpp).
#pragma once

#include "oobleck/contacts/contact_laws.hpp"
#include "oobleck/forces/repulsion.hpp"
#include "oobleck/hydrodynamics/lubrication.hpp"

namespace oobleck {

struct ModelParameters {
  LubricationParameters lubrication;
  bool stokes_drag = true;
  ContactParameters contact;  // the spring-dashpot base every contact law shares
  ContactLaw law;             // contact.law (default: coulomb)
  RepulsionParameters repulsion;
};

template <class T>
struct PairTermsT {
  PairGeometryT<T> geometry;
  PairResistanceT<T> resistance;
  ContactForceT<T> contact;
  T repulsion = T(0);  // magnitude; force on i is −repulsion·n
  bool touching = false;
  bool interacting = false;  // within the interaction range or touching

  // Non-hydrodynamic force and torque on i and j (springs and repulsion): (F_i, T_i, F_j, T_j).
  Vec12T<T> conservative_force() const {
    Vec12T<T> f;
    const Vec3T<T> fi = contact.force_i - repulsion * geometry.normal;
    f << fi, contact.torque_i, -fi, contact.torque_j;
    return f;
  }
};

// The pair at separation r with contact history `history` under contact law `law`.
template <class T, class Law>
PairTermsT<T> evaluate_pair(const Vec3T<T>& r, const HistoryT<T, Law::history_size>& history, double ai, double aj,
                            const ModelParameters& m, const Law& law, ContactMode mode) {
  PairTermsT<T> t;
  t.geometry = make_pair_geometry<T>(r, ai, aj);
  const double gap = value_of(t.geometry.gap);
  t.touching = touching(mode, gap);
  t.interacting = t.touching || in_range(mode, value_of(t.geometry.reduced_gap), m.lubrication.max_gap);
  if (!t.interacting) return t;
  t.resistance = pair_resistance(t.geometry, m.lubrication, m.contact.dashpot(ai, aj), t.touching,
                                 mode == ContactMode::held_apart_near);
  t.contact = law.template force<T>(t.geometry, history, m.contact, mode);
  // The pair range (and its taper) is shared by every law, so leaving it is smooth.
  t.repulsion = repulsion_magnitude(t.geometry, m.repulsion);
  if (!t.touching) t.repulsion *= range_taper(t.geometry.reduced_gap, m.lubrication.max_gap, m.lubrication.cutoff_width);
  return t;
}

using PairTerms = PairTermsT<double>;

}  // namespace oobleck
