// The contact law "coulomb_rolling": the Coulomb law plus rolling friction as in LF_DEM
// (Luding 2008) — a rolling spring k_r on its own 3-vector rolling displacement ζ,
// capped at μ_r F_n, acting by torques only (no net force). History: the tangential
// stretch then ζ (6 values). Not the sliding friction: that is coulomb.hpp's, reused.
//
// Rolling velocity v_r = 2 a_ij (Ω_j − Ω_i) × n, a_ij = a_i a_j/(a_i + a_j); spring
// F_r = k_r ā ζ_t (ζ_t the tangential part of ζ), |F_r| ≤ μ_r F_n; torques
// T_i = −T_j = 2 a_ij n × F_r. For a_i = a_j that is LF_DEM's a_i n × F_r, −a_j n × F_r;
// for unequal radii LF_DEM's pair does not balance (T_i + T_j = (a_i − a_j) n × F_r),
// while 2 a_ij, the arm of v_r, balances torque and makes the torques' power −F_r·v_r
// (the spring's energy rate with the sign of a reaction). The cap is read off ζ at every
// evaluation (no held rolling mode, no rolling event); on the cap ζ moves with it.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <string_view>

#include "oobleck/contacts/coulomb.hpp"

namespace oobleck {

// Stick/slip of the sliding friction is the Coulomb law's, on the stretch (first 3 values).
class CoulombRollingLaw : public CoulombStickSlip<6> {
 public:
  static constexpr std::string_view name = "coulomb_rolling";
  static constexpr std::string_view description = "Coulomb law plus a rolling spring k_r capped at mu_r F_n";
  static constexpr int history_size = 6;
  static constexpr std::array<std::string_view, 2> history_vectors = {"stretch", "rolling displacement"};
  static std::span<const LawKey> keys() {
    static constexpr std::array<LawKey, 2> k = {
        LawKey{"kr", 5e4, 0, std::numeric_limits<double>::infinity(), true, false,
               "coulomb_rolling: rolling stiffness, units of kn; absent: 5e4"},
        LawKey{"mu_r", 0.1, 0, std::numeric_limits<double>::infinity(), false, false,
               "coulomb_rolling: rolling friction coefficient, cap mu_r F_n"},
    };
    return k;
  }

  double kr = 5e4, mu_r = 0.1;

  CoulombRollingLaw() = default;
  explicit CoulombRollingLaw(const LawValues& v) : kr(law_value(v, keys()[0])), mu_r(law_value(v, keys()[1])) {}

  // 2 a_ij: the lever arm of the rolling velocity and of the rolling torques.
  template <class T>
  static double rolling_arm(const PairGeometryT<T>& g) {
    return 2.0 * g.ai * g.aj / (g.ai + g.aj);
  }

  // Largest rolling displacement the cap allows at this gap: μ_r F_n / (k_r ā).
  template <class T>
  T rolling_cone(const T& gap, const ContactParameters& p) const {
    return mu_r * p.kn * (-gap) / kr;
  }

  template <class T>
  ContactForceT<T> force(const PairGeometryT<T>& g, const HistoryT<T, 6>& history, const ContactParameters& p,
                         ContactMode mode) const {
    using std::sqrt;
    ContactForceT<T> c = contact_force<T>(g, Vec3T<T>(history.template head<3>()), p, mode);
    if (!touching(mode, value_of(g.gap))) return c;
    const Vec3T<T>& n = g.normal;
    const Vec3T<T> zeta = history.template tail<3>();
    const Vec3T<T> zt = zeta - n * n.dot(zeta);
    Vec3T<T> fr = kr * g.mean_radius() * zt;
    const T fr_norm2 = fr.squaredNorm();
    const T cap = mu_r * c.normal_force;
    if (on_cap(std::sqrt(value_of(zt.squaredNorm())), value_of(rolling_cone(g.gap, p)))) {
      c.rolling_capped = true;
      fr *= cap / sqrt(fr_norm2);
    }
    const Vec3T<T> torque = rolling_arm(g) * n.cross(fr);
    c.torque_i += torque;
    c.torque_j -= torque;
    return c;
  }

  template <class T>
  HistoryT<T, 6> rate(const PairGeometryT<T>& g, bool touching, const HistoryT<T, 6>& history,
                      const PairVelocityT<T>& velocity, double shear_rate, const ContactParameters& p,
                      ContactMode mode) const {
    using std::sqrt;
    HistoryT<T, 6> r;
    const Vec3T<T> stretch = history.template head<3>(), zeta = history.template tail<3>();
    r.template head<3>() = slot_stretch_rate<T>(g, touching, stretch, velocity, shear_rate, p, mode);
    if (!touching) {
      r.template tail<3>() = -zeta / p.relaxation_time;
      return r;
    }
    const Vec3T<T>& n = g.normal;
    Vec3T<T> relative, rotation;
    pair_motion<T>(g, velocity, shear_rate, relative, rotation);
    const Vec3T<T> spin_difference = velocity.template tail<3>() - velocity.template segment<3>(3);
    const Vec3T<T> normal_turn = (relative - n * n.dot(relative)) / g.distance;  // dn/dt
    // The term along n keeps ζ·n constant as n turns, as for the stretch.
    Vec3T<T> rolling = rolling_arm(g) * spin_difference.cross(n) - n * zeta.dot(normal_turn);
    const Vec3T<T> zt = zeta - n * n.dot(zeta);
    const T zt_norm = sqrt(zt.squaredNorm());
    T cone = rolling_cone(g.gap, p);
    // The cap moves with F_n as the sliding cone does (none for the relaxed model).
    T cone_speed = (p.track_cone && kr > 0) ? T(-mu_r * p.kn / kr * n.dot(relative)) : T(0.0 * g.gap);
    // A held contact opened within the step: no negative cap.
    if (held_open(mode, value_of(g.gap)) || (p.track_cone && value_of(cone) <= 0)) {
      cone = 0.0 * g.gap;
      cone_speed = 0.0 * g.gap;
    }
    // On the cap it grows no faster than the cap (the sliding stretch's rule, coulomb.hpp).
    if (on_cap(value_of(zt_norm), value_of(cone)))
      ride_moving_cap<T>(rolling, zt, zt_norm, cone, cone_speed, p.relaxation_time, false);
    r.template tail<3>() = rolling;
    return r;
  }

  // The disp_max rule's speed: the sliding stretch rate, and the rolling rate of every
  // touching pair (LF_DEM's dt rule counts the rolling velocity of all contacts).
  double step_speed(const ContactForceT<double>& c, const HistoryT<double, 6>& rate) const {
    const double rolling = rate.tail<3>().norm();
    return c.sliding ? std::max(rate.head<3>().norm(), rolling) : rolling;
  }

  void project(const PairGeometry& g, double* history, const ContactParameters& p) const {
    const Vec3 stretch = project_stretch(g, Vec3(history), p);
    Vec3 zeta = Vec3::Zero();
    if (g.in_contact()) {
      zeta = Vec3(history + 3) - g.normal * g.normal.dot(Vec3(history + 3));
      const double cone = rolling_cone(g.gap, p), norm = zeta.norm();
      if (on_cap(norm, cone)) zeta *= cone / norm;  // onto the cap (a no-op on it)
    }
    for (int k = 0; k < 3; ++k) history[k] = stretch[k], history[3 + k] = zeta[k];
  }
};

}  // namespace oobleck
