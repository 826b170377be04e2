// The Suspension's side of LF_DEM's own predictor-corrector (integrator.scheme = "lfdem"):
// the contact update LF_DEM makes after its predictor and its corrector move (stretch
// increment, contact start and end, Coulomb projection) and its step rule's speed. Not the
// stepping (integrators/fixed_step.cpp), nor oobleck's held modes (suspension_modes.cpp).
#include <algorithm>

#include <fmt/format.h>

#include "oobleck/problem/suspension.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

namespace {
// LF_DEM's relative surface velocity per unit strain at geometry g: (U_j − U_i) with the
// imposed flow, and a_i Ω_i + a_j Ω_j (Contact::incrementTangentialDisplacement).
void surface_motion(const PairGeometry& g, const Vec12T<double>& velocity, double shear_rate, Vec3& relative,
                    Vec3& rotation) {
  pair_motion<double>(g, velocity, shear_rate, relative, rotation);
  relative /= shear_rate;
  rotation /= shear_rate;
}
// Its tangential part on the plane of n: the slip that increments the stretch.
Vec3 tangential_slip(const Vec3& n, const Vec3& relative, const Vec3& rotation) {
  const Vec3 slip = relative - rotation.cross(n);
  return slip - n * n.dot(slip);
}
}  // namespace

void Suspension::require_lfdem_law() const {
  if (!std::holds_alternative<CoulombLaw>(settings_.model.law))
    throw InputError(fmt::format("integrator.scheme = \"lfdem\" runs LF_DEM's sliding friction: contact.law = "
                                 "\"coulomb\" only (accepted: coulomb; given: {})",
                                 law_name(settings_.model.law)));
}

void Suspension::lfdem_after_predictor(double t0, const double* y0, double t1, double* y1) {
  require_lfdem_law();
  lfdem_predictor_velocity_ = velocity_;  // U⁻: the last evaluation was at (t0, y0)
  lfdem_predictor_shear_rate_ = shear_rate_;
  const std::vector<double> x0 = absolute_positions(y0), x1 = absolute_positions(y1);
  const double dt = t1 - t0;
  const ContactParameters& p = settings_.model.contact;
  const double max_gap = settings_.model.lubrication.max_gap;
  double slip_speed = 0;
  held_ = false;
  for (std::size_t s = 0; s < balance_.pairs().size(); ++s) {
    const std::size_t o = layout_.history(s);
    const PairGeometry g0 = slot_geometry(s, x0.data(), t0), g1 = slot_geometry(s, x1.data(), t1);
    // LF_DEM looks for pairs entering the range only after the corrector: a pair out of
    // range at X does not interact at X' (one leaving it there does stop).
    modes_[s] = g0.reduced_gap < max_gap ? ContactMode::automatic : ContactMode::held_apart_far;
    held_ |= modes_[s] != ContactMode::automatic;
    Vec3 stretch = Vec3::Zero();  // a contact that starts or ends here starts or ends unstretched
    if (g0.in_contact() && g1.in_contact()) {
      // ξ(t) + U⁻'s slip (plane of n(t)) dt, then onto the plane of n' and the cone there.
      Vec3 relative, rotation;
      surface_motion(g0, balance_.pair_velocity(s, velocity_), shear_rate_, relative, rotation);
      const Vec3 slip = tangential_slip(g0.normal, relative, rotation);
      slip_speed = std::max(slip_speed, slip.norm());
      stretch = project_stretch(g1, Vec3(y0 + o) + dt * slip, p);
    }
    for (int k = 0; k < 3; ++k) y1[o + k] = stretch[k];
  }
  lfdem_slip_speed_ = slip_speed;
  invalidate();
}

void Suspension::lfdem_after_corrector(double t0, const double* y0, double t1, const double* y1, double t,
                                       double* y) {
  // velocity_ is U⁺ (the last evaluation, at the predictor's (t1, y1)). After the corrector
  // LF_DEM finds every pair in range: nothing stays held (the outputs read y as it is).
  std::fill(modes_.begin(), modes_.end(), ContactMode::automatic);
  held_ = false;
  const std::vector<double> x0 = absolute_positions(y0), x1 = absolute_positions(y1), x = absolute_positions(y);
  const double dt = t1 - t0;
  const ContactParameters& p = settings_.model.contact;
  double slip_speed = 0;
  for (std::size_t s = 0; s < balance_.pairs().size(); ++s) {
    const std::size_t o = layout_.history(s);
    const PairGeometry g1 = slot_geometry(s, x1.data(), t1), g = slot_geometry(s, x.data(), t);
    Vec3 stretch = Vec3::Zero();
    if (g1.in_contact() && g.in_contact()) {
      // ξ(t) (zero for a contact the predictor started) + the slip of ½(U⁻ + U⁺) on the
      // plane of n' over the whole step, then onto the plane of n(t + dt) and its cone.
      const PairGeometry g0 = slot_geometry(s, x0.data(), t0);
      Vec3 relative0, rotation0, relative1, rotation1;
      surface_motion(g0, balance_.pair_velocity(s, lfdem_predictor_velocity_), lfdem_predictor_shear_rate_,
                     relative0, rotation0);
      surface_motion(g1, balance_.pair_velocity(s, velocity_), shear_rate_, relative1, rotation1);
      const Vec3 slip = tangential_slip(g1.normal, 0.5 * (relative0 + relative1), 0.5 * (rotation0 + rotation1));
      slip_speed = std::max(slip_speed, slip.norm());
      const Vec3 start = g0.in_contact() ? Vec3(y0 + o) : Vec3::Zero();
      stretch = project_stretch(g, start + dt * slip, p);
    }
    for (int k = 0; k < 3; ++k) y[o + k] = stretch[k];
  }
  lfdem_slip_speed_ = slip_speed;
  invalidate();
}

double Suspension::lfdem_step_speed() const {
  // LF_DEM's adaptTimeStep: the largest non-affine speed of this evaluation, the largest
  // contact slip of the last contact update, and the shear rate (a strain step ≤ disp_max).
  double speed = 1.0;
  for (std::size_t q = 0; q < radii_.size(); ++q)
    speed = std::max(speed, velocity_.segment<3>(6 * q).norm() / shear_rate_);
  return std::max(speed, lfdem_slip_speed_);
}

}  // namespace oobleck
