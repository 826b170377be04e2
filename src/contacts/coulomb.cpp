#include "oobleck/contacts/coulomb.hpp"

#include <algorithm>

namespace oobleck {

Vec3 project_stretch(const PairGeometry& g, const Vec3& stretch, const ContactParameters& p) {
  if (!g.in_contact()) return Vec3::Zero();
  const Vec3& n = g.normal;
  Vec3 ts = stretch - n * n.dot(stretch);
  const double norm = ts.norm();
  if (p.on_cone(norm, g.gap)) ts *= p.cone(g.gap) / norm;  // onto the cone (a no-op on it)
  return ts;
}

namespace {
// The rate of the stretch along itself before any sliding rule: < 0 winds it back.
double outward_slip(const PairGeometry& g, const Vec3& xi, const Vec3& ts, const PairVelocityT<double>& v,
                    double shear_rate) {
  Vec3 relative, rotation;
  pair_motion<double>(g, v, shear_rate, relative, rotation);
  return raw_stretch_rate<double>(g, xi, relative, rotation).dot(ts.normalized());
}
}  // namespace

ContactMode coulomb_held_mode(const PairGeometry& g, const double* stretch, ContactMode previous,
                              const PairVelocityT<double>* velocity, double shear_rate, const ContactParameters& p) {
  const Vec3 xi(stretch);
  const Vec3 ts = xi - g.normal * g.normal.dot(xi);
  // Slip → stick needs the direction of slip: the velocities of the last evaluation (at
  // the last Newton iterate of the step just taken) are close enough for its sign. Without
  // them (the first step after a rebuild or a resume) a sliding contact slides one more step.
  // It sticks again only inside the cone: a stretch still beyond it (relaxing onto a cone that
  // shrank) would pull harder than μ F_n if stuck, so it slides on while it winds back. Sticking
  // there made such a contact alternate stick, slip, stick at every step end (the cap pushes the
  // slip back, the over-stretched spring pushes it out), measured on 260 of 565 steps.
  // The fixed-step projection leaves a sliding stretch on the cone to round-off: that sticks.
  constexpr double kConeSlack = 1e-6;
  if (previous == ContactMode::held_slip && ts.norm() > 0) {
    if (!velocity || ts.norm() > (1 + kConeSlack) * p.cone(g.gap)) return ContactMode::held_slip;
    return outward_slip(g, xi, ts, *velocity, shear_rate) < 0 ? ContactMode::held_stick  // reversal: sticks again
                                                              : ContactMode::held_slip;
  }
  return p.on_cone(ts.norm(), g.gap) ? ContactMode::held_slip : ContactMode::held_stick;
}

ContactMode coulomb_mode_from_state(const PairGeometry& g, const double* stretch, const ContactParameters& p) {
  const Vec3 xi(stretch);
  const double ts = (xi - g.normal * g.normal.dot(xi)).norm();
  // μ = 0: the cone is zero at every overlap, so a frictionless contact only ever slides.
  return p.mu == 0 || p.on_cone(ts, g.gap) ? ContactMode::slip : ContactMode::stick;
}

double coulomb_friction_root(const PairGeometry& g, const double* stretch, ContactMode mode,
                             const PairVelocityT<double>& velocity, double shear_rate, const ContactParameters& p) {
  // μ = 0: nothing to locate (a stick root cone − |ξ_t| = −|ξ_t| starts at zero and never changes sign).
  if (p.mu == 0) return mode == ContactMode::slip ? -1.0 : 1.0;  // slides for ever
  const Vec3 xi(stretch);
  const Vec3 ts = xi - g.normal * g.normal.dot(xi);
  switch (mode) {
    case ContactMode::stick:  // sticks while |ξ_t| < cone
      return (p.cone(g.gap) - ts.norm()) / g.mean_radius();
    case ContactMode::slip:  // slides while the raw slip points outwards or the stretch is beyond the cone
      // Inside by a margin (the gap roots' hysteresis, relative to ā), so the stick root
      // starts positive: a stick starting on or beyond the cone was never released, and
      // held F_t above μ F_n (measured: η_r 0.4 % above the fixed-step limit, n = 256).
      return ts.norm() > 0 ? std::min(-outward_slip(g, xi, ts, velocity, shear_rate),
                                      (p.cone(g.gap) - ts.norm()) / g.mean_radius() - kEventHysteresis)
                           : 1.0;
    default:
      return 1.0;
  }
}

ContactMode coulomb_after_root(const PairGeometry& g, double* history, int history_size, ContactMode before,
                               int gap_root, int friction_root, const ContactParameters& p) {
  if (gap_root < 0 && before == ContactMode::separated) {
    std::fill(history, history + history_size, 0.0);  // contact starts with zero history
    return p.mu > 0 ? ContactMode::stick : ContactMode::slip;  // frictionless: slides from the start
  }
  if (gap_root > 0 && before != ContactMode::separated) {
    std::fill(history, history + history_size, 0.0);  // contact ends: the history is dropped
    return ContactMode::separated;
  }
  if (friction_root < 0 && before == ContactMode::stick) {
    const Vec3 projected = project_stretch(g, Vec3(history), p);
    for (int k = 0; k < 3; ++k) history[k] = projected[k];
    return ContactMode::slip;
  }
  if (friction_root > 0 && before == ContactMode::slip) return ContactMode::stick;
  return before;
}

}  // namespace oobleck
