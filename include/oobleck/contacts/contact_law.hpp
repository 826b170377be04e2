// What every contact law shares and must provide: the spring-dashpot base parameters,
// the pair's discrete contact mode, the forces a law returns, the per-contact history
// vector and the declaration of a law's own case keys. Not a law: coulomb.hpp and
// its neighbours are laws; contact_laws.hpp is the registry that names them.
//
// A law is a class with
//   static constexpr std::string_view name, description;
//   static constexpr int history_size;                        // H values per pair slot
//   static constexpr std::array<std::string_view, H/3> history_vectors;  // 3-vector names
//   static std::span<const LawKey> keys();                    // its own case keys
//   explicit Law(const LawValues&);                           // from those keys
//   template <class T> ContactForceT<T> force(g, HistoryT<T, H>, ContactParameters, mode);
//   template <class T> HistoryT<T, H> rate(g, touching, history, PairVelocityT<T> velocity,
//                                          shear_rate, ContactParameters, mode);
//   double step_speed(ContactForceT<double>, HistoryT<double, H> rate);  // disp_max rule
//   void project(g, double* history, ContactParameters);      // fixed-step projection
//   and its stick/slip mode machine: held_mode, mode_from_state, friction_root,
//   root_needs_velocities, after_root (see coulomb.hpp for what each decides).
// Units: hydrodynamic (force 6πη0 a1² γ̇_ref); stiffnesses are forces per length a1.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <string_view>

#include "oobleck/geometry/simple_shear.hpp"
#include "oobleck/pairs/pair_geometry.hpp"

namespace oobleck {

// The spring-dashpot base every law shares (the normal spring and dashpot also set the
// squeeze resistance in contact and the DAE scaling): case keys contact.kn, kt, mu,
// relaxation_time.
// The cap test every friction law uses, in one place: a displacement of this norm is on or
// beyond a cap of radius `cap` (so the spring slides along it). Zero displacement never is.
inline bool on_cap(double norm, double cap) { return norm > 0 && norm >= cap; }

// Hysteresis of every event root (reduced units): a contact starts at h = −εā and ends at
// h = +εā, and a slip → stick root also needs the stretch inside the cone by εā. A new mode's
// root then starts 2ε from zero, not at round-off noise around it (which made CVODE stop with
// CV_ILL_INPUT "Root found at and very near t" in the two-sphere collision test). ε is far above
// the round-off of h/ā and far below any integration error (spring force jump k_n ā² ε).
inline constexpr double kEventHysteresis = 1e-10;

struct ContactParameters {
  double kn = 1e4;                // normal stiffness: F_n = k_n ā (−h)
  double kt = 5e3;                // tangential stiffness: F_t = k_t ā ξ_t
  double mu = 1.0;                // Coulomb friction coefficient
  double relaxation_time = 1e-3;  // t_n: normal dashpot ζ_n (below; k_n ā t_n for equal radii), strain units
  // How a sliding stretch keeps to the cone (contact.sliding): true, "cone", it moves with the
  // cone (the sweeping process, the fixed steps' limit: docs/model.md); false, "relaxed", it
  // relaxes onto it over t_n (a viscoplastic regularization: a different model, oobleck ≤ 0.x).
  bool track_cone = true;
  // The normal dashpot ζ_n as in LF_DEM (ContactDashpot.cpp): 4 k_n t_n times the squeeze
  // geometry a_i g1(λ) = 2a_i λ²/(1+λ)³ of Jeffrey–Onishi's X^A, λ = a_j/a_i, i.e.
  // 8 k_n t_n a_i² a_j²/(a_i+a_j)³: k_n ā t_n for equal spheres, 0.945 of it at radii 1 and 1.4.
  double dashpot(double ai, double aj) const {
    const double sum = ai + aj;
    return 8 * kn * relaxation_time * ai * ai * aj * aj / (sum * sum * sum);
  }
  // Largest tangential stretch that sticks at this gap: μ F_n / (k_t ā).
  template <class T>
  T cone(const T& gap) const {
    return mu * kn * (-gap) / kt;
  }
  // The Coulomb test: a tangential stretch of this norm at this gap is on or
  // beyond the cone, so the contact slides (|F_t| = k_t ā |ξ_t| ≥ μ F_n). Zero stretch sticks.
  bool on_cone(double tangential_stretch, double gap) const { return on_cap(tangential_stretch, cone(gap)); }
  // dr/dt of the cone's radius: the gap h changes at n·(dr/dt), the relative velocity of j
  // with respect to i. Zero for the relaxed model (its stretch does not follow the cone).
  template <class T>
  T cone_rate(const Vec3T<T>& normal, const Vec3T<T>& relative_velocity) const {
    if (!track_cone || kt == 0) return T(0) * normal.x();  // k_t = 0: no tangential spring, nothing slides
    return -mu * kn / kt * normal.dot(relative_velocity);
  }
};

// One case key a law owns (section [contact]): its accepted interval and default.
struct LawKey {
  std::string_view name;
  double fallback;  // the value when the case does not give the key
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  std::string_view note;
};

// The values of a law's own keys given by a case, by key name (absent: the key's fallback).
using LawValues = std::map<std::string, double, std::less<>>;
inline double law_value(const LawValues& values, const LawKey& key) {
  const auto it = values.find(key.name);
  return it == values.end() ? key.fallback : it->second;
}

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
// A contact or a separation held over a step (step-through, fixed-step): decided at the step start.
inline bool held_contact(ContactMode mode) { return mode == ContactMode::held_stick || mode == ContactMode::held_slip; }
inline bool held_apart(ContactMode mode) {
  return mode == ContactMode::held_apart_near || mode == ContactMode::held_apart_far;
}
// A held contact whose gap opened within the step: its springs take the overlap as zero
// (no attractive normal spring, no negative Coulomb cone) until the step end re-decides it.
// Continuous at h = 0 (F_n and the cone vanish there), so the step's system stays smooth enough.
inline bool held_open(ContactMode mode, double gap) { return held_contact(mode) && gap > 0; }
// Whether an apart pair is within the lubrication range.
inline bool in_range(ContactMode mode, double reduced_gap, double max_gap) {
  if (mode == ContactMode::held_apart_near) return true;
  if (mode == ContactMode::held_apart_far) return false;
  return reduced_gap < max_gap;
}

// A law's per-contact history (H values: the tangential stretch first, then its own).
template <class T, int H>
using HistoryT = Eigen::Matrix<T, H, 1>;

template <class T>
struct ContactForceT {
  T normal_force = T(0);                         // spring magnitude, ≥ 0 while overlapping
  Vec3T<T> tangential_force = Vec3T<T>::Zero();  // on i, in the tangent plane
  Vec3T<T> force_i = Vec3T<T>::Zero();           // spring force on i (j gets the opposite)
  Vec3T<T> torque_i = Vec3T<T>::Zero(), torque_j = Vec3T<T>::Zero();
  bool sliding = false;                          // the Coulomb cap is active
  bool rolling_capped = false;                   // a rolling law's cap μ_r F_n is active
};

// A pair's velocity (U_i, Ω_i, U_j, Ω_j) relative to U∞ (the same type as Vec12T).
template <class T>
using PairVelocityT = Eigen::Matrix<T, 12, 1>;

// The relative motion of a pair from its velocity (U_i, Ω_i, U_j, Ω_j) relative to U∞:
// U_j − U_i with the imposed flow's difference γ̇ r_z x̂, and a_i Ω_i + a_j Ω_j with Ω∞.
template <class T>
void pair_motion(const PairGeometryT<T>& g, const PairVelocityT<T>& velocity, double shear_rate, Vec3T<T>& relative,
                 Vec3T<T>& rotation) {
  relative = velocity.template segment<3>(6) - velocity.template head<3>();
  relative.x() += imposed_velocity_x(g.r.z(), shear_rate);  // U∞(x_j + image) − U∞(x_i)
  const Vec3T<T> spin = imposed_rotation<T>(shear_rate);
  rotation = g.ai * (velocity.template segment<3>(3) + spin) + g.aj * (velocity.template tail<3>() + spin);
}

}  // namespace oobleck
