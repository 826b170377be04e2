// The default contact law "coulomb": spring-dashpot contact with Coulomb friction —
// normal and tangential springs, the Coulomb cone, torques, the tangential-stretch rate,
// the fixed-step projection and the stick/slip mode machine. History: the tangential
// stretch (3 values). Not the dashpot resistance itself (hydrodynamics/lubrication.hpp).
//
// Units: hydrodynamic (force 6πη0 a1² γ̇_ref); k_n, k_t are forces per length a1.
#pragma once

#include <array>
#include <cmath>
#include <span>
#include <string_view>

#include "oobleck/contacts/contact_law.hpp"

namespace oobleck {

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
  if (held_open(mode, value_of(g.gap))) c.normal_force = 0.0 * g.gap;  // never pulls: cap μ F_n stays ≥ 0
  const Vec3T<T> tangential_stretch = stretch - n * n.dot(stretch);
  Vec3T<T> ft = p.kt * abar * tangential_stretch;
  const T ft_norm2 = ft.squaredNorm();
  const T cap = p.mu * c.normal_force;
  const bool over_cap = p.on_cone(std::sqrt(value_of(tangential_stretch.squaredNorm())), value_of(g.gap));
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

// The rate of a capped displacement (the stretch, a rolling displacement) on its cap: its
// tangential part `d` of norm `norm`, the cap's radius `cap` moving at `cap_speed`. While it rides
// the cap (`held`, or its rate along itself outruns the cap's) that rate becomes the cap's,
// written ṙ d / max(|d|, r): smooth through d = 0, where a cap closing at separation brings the
// displacement (ṙ d̂ flipped with d̂ there, and BDF stalled). Any excess over the cap relaxes in
// `relaxation_time`.
template <class T>
void ride_moving_cap(Vec3T<T>& rate, const Vec3T<T>& d, const T& norm, const T& cap, const T& cap_speed,
                     double relaxation_time, bool held) {
  const Vec3T<T> dir = d / norm;
  const T outward = rate.dot(dir);
  if (held || value_of(outward) > value_of(cap_speed)) {
    rate -= outward * dir;
    if (value_of(cap) > 0) rate += cap_speed / (value_of(norm) > value_of(cap) ? norm : cap) * d;
  }
  rate -= (norm - cap) / relaxation_time * dir;
}

// Rate of the tangential stretch of a touching pair. While sliding (the sweeping process,
// docs/model.md), the stretch moves with the cone: its radial rate is the cone's ṙ, and the
// slip rate λ = ξ̂·ξ̇_raw − ṙ ≥ 0 is removed. Any excess over the cone (integration drift, a
// stuck step that overshot) relaxes onto it in t_n; on the cone that term is zero. The relaxed
// model (track_cone false) has ṙ = 0: the stretch lags the cone by t_n.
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
  T cone = p.cone(g.gap);
  T cone_speed = p.cone_rate<T>(n, relative_velocity);
  // No negative cone: a held contact opened within the step, or (exact events) one opening, h in (0, εā].
  if (held_open(mode, value_of(g.gap)) || (p.track_cone && value_of(cone) <= 0)) {
    cone = 0.0 * g.gap;
    cone_speed = 0.0 * g.gap;
  }
  // Held sliding rides the cone whatever λ's sign (the step end re-decides); automatic: only while λ > 0.
  if (held_sliding(mode) ? value_of(ts_norm) > 0 : p.on_cone(value_of(ts_norm), value_of(g.gap)))
    ride_moving_cap<T>(rate, ts, ts_norm, cone, cone_speed, p.relaxation_time, held_sliding(mode));
  return rate;
}

// A stretch brought onto the Coulomb cone and into the tangent plane (fixed-step
// integrators apply it after each step; zero for a pair out of contact).
Vec3 project_stretch(const PairGeometry& g, const Vec3& stretch, const ContactParameters& p);

// Stretch rate per unit time of a slot: the law while touching; out of contact the
// stretch decays on t_n (a continuous stand-in for "dropped at separation").
template <class T>
Vec3T<T> slot_stretch_rate(const PairGeometryT<T>& g, bool touching, const Vec3T<T>& stretch,
                           const PairVelocityT<T>& velocity, double shear_rate, const ContactParameters& contact,
                           ContactMode mode) {
  if (!touching) return -stretch / contact.relaxation_time;
  Vec3T<T> relative, rotation;
  pair_motion<T>(g, velocity, shear_rate, relative, rotation);
  return stretch_rate<T>(g, stretch, relative, rotation, contact, mode);
}

// The Coulomb stick/slip machine of a touching pair; `stretch` is the history's first 3 values.
// Step-through: the mode held over the next step. `previous` is the mode held over the
// step just taken (automatic if none); `velocity` that of its last evaluation, or null.
ContactMode coulomb_held_mode(const PairGeometry& g, const double* stretch, ContactMode previous,
                              const PairVelocityT<double>* velocity, double shear_rate, const ContactParameters& p);
// Exact events: the mode read off the state (start of a run or segment).
ContactMode coulomb_mode_from_state(const PairGeometry& g, const double* stretch, const ContactParameters& p);
// Exact events: the friction root (a sign change is a stick ↔ slip switch); `velocity`
// is needed in `slip`, and in `stick` for the cone model (root_needs_velocities).
double coulomb_friction_root(const PairGeometry& g, const double* stretch, ContactMode mode,
                             const PairVelocityT<double>& velocity, double shear_rate, const ContactParameters& p);
// Exact events: the mode after located roots (signs of the gap and friction roots),
// with the history (`history_size` values) reset at contact start and end and the
// stretch brought onto the cone when it starts to slide.
ContactMode coulomb_after_root(const PairGeometry& g, double* history, int history_size, ContactMode before,
                               int gap_root, int friction_root, const ContactParameters& p);

// The stick/slip machine (the free functions above) of every law whose history starts
// with the tangential stretch, for a history of H values: one copy, inherited.
template <int H>
struct CoulombStickSlip {
  ContactMode held_mode(const PairGeometry& g, const double* history, ContactMode previous,
                        const PairVelocityT<double>* velocity, double shear_rate, const ContactParameters& p) const {
    return coulomb_held_mode(g, history, previous, velocity, shear_rate, p);
  }
  ContactMode mode_from_state(const PairGeometry& g, const double* history, const ContactParameters& p) const {
    return coulomb_mode_from_state(g, history, p);
  }
  static bool root_needs_velocities(ContactMode mode, const ContactParameters& p) {
    return mode == ContactMode::slip || (p.track_cone && mode == ContactMode::stick);
  }
  double friction_root(const PairGeometry& g, const double* history, ContactMode mode,
                       const PairVelocityT<double>& velocity, double shear_rate, const ContactParameters& p) const {
    return coulomb_friction_root(g, history, mode, velocity, shear_rate, p);
  }
  ContactMode after_root(const PairGeometry& g, double* history, ContactMode before, int gap_root, int friction_root,
                         const ContactParameters& p) const {
    return coulomb_after_root(g, history, H, before, gap_root, friction_root, p);
  }
};

class CoulombLaw : public CoulombStickSlip<3> {
 public:
  static constexpr std::string_view name = "coulomb";
  static constexpr std::string_view description = "spring-dashpot contact with Coulomb friction (default)";
  static constexpr int history_size = 3;
  static constexpr std::array<std::string_view, 1> history_vectors = {"stretch"};
  // Its keys are the shared base (contact.kn, kt, mu, relaxation_time): none of its own.
  static std::span<const LawKey> keys() { return {}; }

  CoulombLaw() = default;
  explicit CoulombLaw(const LawValues&) {}

  template <class T>
  ContactForceT<T> force(const PairGeometryT<T>& g, const HistoryT<T, 3>& history, const ContactParameters& p,
                         ContactMode mode) const {
    return contact_force<T>(g, history, p, mode);
  }
  template <class T>
  HistoryT<T, 3> rate(const PairGeometryT<T>& g, bool touching, const HistoryT<T, 3>& history,
                      const PairVelocityT<T>& velocity, double shear_rate, const ContactParameters& p,
                      ContactMode mode) const {
    return slot_stretch_rate<T>(g, touching, history, velocity, shear_rate, p, mode);
  }
  // The speed of this touching pair's history that the fixed-step disp_max rule keeps
  // below disp_max per step: the stretch rate while sliding.
  double step_speed(const ContactForceT<double>& c, const HistoryT<double, 3>& rate) const {
    return c.sliding ? rate.norm() : 0.0;
  }
  void project(const PairGeometry& g, double* history, const ContactParameters& p) const {
    const Vec3 projected = project_stretch(g, Vec3(history), p);
    for (int k = 0; k < 3; ++k) history[k] = projected[k];
  }
};

}  // namespace oobleck
