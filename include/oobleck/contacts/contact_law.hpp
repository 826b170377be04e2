// Spring-dashpot contact with Coulomb friction: normal and tangential springs, the
// Coulomb cone, torques and the tangential-stretch rate. Not the dashpot resistance
// itself (folded into the resistance matrix by hydrodynamics/lubrication.hpp).
//
// Units: hydrodynamic (force 6πη0 a1² γ̇_ref); k_n, k_t are forces per length a1.
#pragma once

#include <cmath>
#include <cstdint>

#include "oobleck/pairs/pair_geometry.hpp"

namespace oobleck {

struct ContactParameters {
  double kn = 1e4;                // normal stiffness: F_n = k_n ā (−h)
  double kt = 5e3;                // tangential stiffness: F_t = k_t ā ξ_t
  double mu = 1.0;                // Coulomb friction coefficient
  double relaxation_time = 1e-3;  // t_n: normal dashpot ζ_n = k_n ā t_n (strain units)
  double dashpot(double mean_radius) const { return kn * mean_radius * relaxation_time; }
  // Largest tangential stretch that sticks at this gap: μ F_n / (k_t ā).
  template <class T>
  T cone(const T& gap) const {
    return mu * kn * (-gap) / kt;
  }
};

// How a pair's discrete state is decided. `automatic` reads it off the geometry (h < 0,
// Coulomb cap, lubrication range) at every evaluation. Step-through integration holds
// the contact and range state over each step (`held_*`, friction still automatic) so the
// Newton iteration sees a smooth system; exact events hold contact and stick/slip
// (`separated`, `stick`, `slip`) between located events.
enum class ContactMode : std::uint8_t {
  automatic,
  separated,         // exact events: apart (range from the geometry)
  stick,             // exact events: touching, stuck (no cap)
  slip,              // exact events: touching, on the Coulomb cone
  held_apart_near,   // step-through: apart, within the lubrication range
  held_apart_far,    // step-through: apart, out of range
  held_stick,        // step-through: touching, stuck (spring uncapped within the step)
  held_slip,         // step-through: touching, sliding on the cone
};

// Whether the friction cap is read off the stretch at each evaluation.
inline bool automatic_friction(ContactMode mode) { return mode == ContactMode::automatic; }
inline bool held_sliding(ContactMode mode) { return mode == ContactMode::slip || mode == ContactMode::held_slip; }
inline bool held_sticking(ContactMode mode) { return mode == ContactMode::stick || mode == ContactMode::held_stick; }

template <class T>
struct ContactForceT {
  T normal_force = T(0);                         // spring magnitude, ≥ 0 while overlapping
  Vec3T<T> tangential_force = Vec3T<T>::Zero();  // on i, in the tangent plane
  Vec3T<T> force_i = Vec3T<T>::Zero();           // spring force on i (j gets the opposite)
  Vec3T<T> torque_i = Vec3T<T>::Zero(), torque_j = Vec3T<T>::Zero();
  bool sliding = false;                          // the Coulomb cap is active
};

inline bool touching(ContactMode mode, double gap) {
  switch (mode) {
    case ContactMode::automatic: return gap < 0;
    case ContactMode::stick:
    case ContactMode::slip:
    case ContactMode::held_stick:
    case ContactMode::held_slip: return true;
    default: return false;
  }
}
// Whether an apart pair is within the lubrication range.
inline bool in_range(ContactMode mode, double reduced_gap, double max_gap) {
  if (mode == ContactMode::held_apart_near) return true;
  if (mode == ContactMode::held_apart_far) return false;
  return reduced_gap < max_gap;
}

// Spring forces for a touching pair with tangential stretch `stretch` (only its tangential
// part counts). The tangential force is capped at μ F_n (sliding).
template <class T>
ContactForceT<T> contact_force(const PairGeometryT<T>& g, const Vec3T<T>& stretch, const ContactParameters& p,
                               ContactMode mode = ContactMode::automatic) {
  using std::sqrt;
  ContactForceT<T> c;
  if (!touching(mode, value_of(g.gap))) return c;
  const double abar = g.mean_radius();
  const Vec3T<T>& n = g.normal;
  c.normal_force = -p.kn * abar * g.gap;
  const Vec3T<T> tangential_stretch = stretch - n * n.dot(stretch);
  Vec3T<T> ft = p.kt * abar * tangential_stretch;
  const T ft_norm2 = ft.squaredNorm();
  const T cap = p.mu * c.normal_force;
  const bool over_cap = value_of(ft_norm2) > value_of(cap * cap);
  if ((automatic_friction(mode) && over_cap) || (held_sliding(mode) && value_of(ft_norm2) > 0)) {
    c.sliding = true;
    ft *= cap / sqrt(ft_norm2);
  }
  c.tangential_force = ft;
  c.force_i = -c.normal_force * n + ft;
  c.torque_i = g.ai * n.cross(ft);
  c.torque_j = g.aj * n.cross(ft);
  return c;
}

// Tangential relative surface velocity and the rotation of n, from U_j − U_i (Lees-Edwards
// shift included) and a_i Ω_i + a_j Ω_j. The raw stretch rate, before any sliding rule.
template <class T>
Vec3T<T> raw_stretch_rate(const PairGeometryT<T>& g, const Vec3T<T>& stretch, const Vec3T<T>& relative_velocity,
                          const Vec3T<T>& surface_rotation) {
  const Vec3T<T>& n = g.normal;
  const Vec3T<T> slip = relative_velocity - surface_rotation.cross(n);
  const Vec3T<T> normal_turn = (relative_velocity - n * n.dot(relative_velocity)) / g.distance;  // dn/dt
  // The term along n keeps ξ·n constant as n turns, so the stretch stays tangent.
  return slip - n * n.dot(slip) - n * stretch.dot(normal_turn);
}

// Rate of the tangential stretch of a touching pair. While sliding, the outward part is
// removed and any excess over the cone relaxes onto it in t_n, so the state stays
// continuous (no jumps) and the stretch tracks the cone.
template <class T>
Vec3T<T> stretch_rate(const PairGeometryT<T>& g, const Vec3T<T>& stretch, const Vec3T<T>& relative_velocity,
                      const Vec3T<T>& surface_rotation, const ContactParameters& p,
                      ContactMode mode = ContactMode::automatic) {
  using std::sqrt;
  Vec3T<T> rate = raw_stretch_rate(g, stretch, relative_velocity, surface_rotation);
  if (held_sticking(mode)) return rate;  // stuck until the cone is reached (decided between steps)
  const Vec3T<T>& n = g.normal;
  const Vec3T<T> ts = stretch - n * n.dot(stretch);
  const T ts_norm = sqrt(ts.squaredNorm());
  const T cone = p.cone(g.gap);
  const bool on_cone = value_of(ts_norm) > 0 && value_of(ts_norm) >= value_of(cone);
  if (held_sliding(mode) ? value_of(ts_norm) > 0 : on_cone) {
    const Vec3T<T> dir = ts / ts_norm;
    const T outward = rate.dot(dir);
    if (held_sliding(mode) || value_of(outward) > 0) rate -= outward * dir;
    rate -= (ts_norm - cone) / p.relaxation_time * dir;
  }
  return rate;
}

// A stretch brought onto the Coulomb cone and into the tangent plane (fixed-step
// integrators apply it after each step; zero for a pair out of contact).
Vec3 project_stretch(const PairGeometry& g, const Vec3& stretch, const ContactParameters& p);

}  // namespace oobleck
