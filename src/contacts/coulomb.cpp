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
// The slip rate λ = ξ̂·ξ̇_raw − ṙ of a stretch on the cone (ṙ = 0 for the relaxed model):
// > 0 it slides on, < 0 the cone leaves it inside and it sticks (the sweeping process).
double slip_rate(const PairGeometry& g, const Vec3& xi, const Vec3& ts, const PairVelocityT<double>& v,
                 double shear_rate, const ContactParameters& p) {
  Vec3 relative, rotation;
  pair_motion<double>(g, v, shear_rate, relative, rotation);
  return raw_stretch_rate<double>(g, xi, relative, rotation).dot(ts.normalized()) -
         p.cone_rate<double>(g.normal, relative);
}

// Whether a touching pair whose stretch is on or beyond the cone slides (step-through's
// decision at a step end, from the velocities of the step just taken; none: it slides).
// The cone model: while λ ≥ 0, stuck or sliding — its stretch is on the cone to the integration
// error, so a reversal sticks there. The relaxed model's stretch may lag far beyond a shrinking
// cone, where a stuck spring would pull above μ F_n: it slides on until it is back on the cone
// (sticking there made a contact alternate stick, slip, stick at every step end: 260 of 565 steps).
bool slides_at_cone(const PairGeometry& g, const Vec3& xi, const Vec3& ts, const PairVelocityT<double>* v,
                    double shear_rate, const ContactParameters& p) {
  constexpr double kConeSlack = 1e-6;  // the fixed-step projection's round-off on the cone
  if (!v || (!p.track_cone && ts.norm() > (1 + kConeSlack) * p.cone(g.gap))) return true;
  return slip_rate(g, xi, ts, *v, shear_rate, p) >= 0;
}
}  // namespace

ContactMode coulomb_held_mode(const PairGeometry& g, const double* stretch, ContactMode previous,
                              const PairVelocityT<double>* velocity, double shear_rate, const ContactParameters& p) {
  const Vec3 xi(stretch);
  const Vec3 ts = xi - g.normal * g.normal.dot(xi);
  // Slip → stick needs the direction of slip: the velocities of the last evaluation (at
  // the last Newton iterate of the step just taken) are close enough for its sign. Without
  // them (the first step after a rebuild or a resume) a sliding contact slides one more step.
  // The fixed-step projection leaves a sliding stretch on the cone to round-off: that sticks.
  if (previous == ContactMode::held_slip && ts.norm() > 0)
    return slides_at_cone(g, xi, ts, velocity, shear_rate, p) ? ContactMode::held_slip : ContactMode::held_stick;
  if (!p.on_cone(ts.norm(), g.gap)) return ContactMode::held_stick;
  // Stuck and reaching the cone: the cone model slides only where the stretch moves out of it
  // (a stuck stretch at the cone that the growing cone leaves behind sticks on).
  if (p.track_cone && previous == ContactMode::held_stick)
    return slides_at_cone(g, xi, ts, velocity, shear_rate, p) ? ContactMode::held_slip : ContactMode::held_stick;
  return ContactMode::held_slip;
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
    case ContactMode::stick: {  // sticks while |ξ_t| < cone
      const double inside = (p.cone(g.gap) - ts.norm()) / g.mean_radius();
      // The cone model: or while the stretch moves back into the cone (λ < 0), so a stick that
      // starts a drift's width beyond it holds, and slides as soon as it pushes outwards.
      if (!p.track_cone || ts.norm() == 0) return inside;
      return std::max(inside, -slip_rate(g, xi, ts, velocity, shear_rate, p));
    }
    case ContactMode::slip:
      if (ts.norm() == 0) return 1.0;
      // The cone model: slides while λ > 0 (its stretch is on the cone to the integration error).
      if (p.track_cone) return -slip_rate(g, xi, ts, velocity, shear_rate, p);
      // The relaxed model: while λ > 0 or the stretch is beyond the cone. Inside by a margin
      // (the gap roots' hysteresis, relative to ā), so the stick root starts positive: a stick
      // starting on or beyond the cone was never released, and held F_t above μ F_n (measured:
      // η_r 0.4 % above the fixed-step limit, n = 256).
      return std::min(-slip_rate(g, xi, ts, velocity, shear_rate, p),
                      (p.cone(g.gap) - ts.norm()) / g.mean_radius() - kEventHysteresis);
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
