#include "oobleck/problem/suspension.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "oobleck/util/errors.hpp"

namespace oobleck {

Suspension::Suspension(const Configuration& initial, const SuspensionSettings& settings,
                       const std::vector<std::pair<PairId, Vec3>>& stretches_by_id, double time)
    : settings_(settings),
      radii_(initial.radii),
      box_(initial.box),
      balance_(settings.model, initial.radii, initial.box, settings.resistance_solver),
      newton_(settings.newton_solver, settings.newton_method) {
  initial.validate();
  balance_.set_iterative(settings.rhs_tolerance, 25);
  newton_.set_iterative(settings.newton_tolerance, 15);
  build(initial.strain, initial.positions, stretches_by_id, time);
}

void Suspension::build(double strain, const std::vector<Vec3>& positions,
                       const std::vector<std::pair<PairId, Vec3>>& stretches, double time) {
  const std::size_t n = radii_.size();
  std::vector<Vec3> wrapped(n);
  reference_positions_.resize(3 * n);
  for (std::size_t p = 0; p < n; ++p) {
    wrapped[p] = box_.wrap(positions[p], strain);
    for (int k = 0; k < 3; ++k) reference_positions_[3 * p + k] = wrapped[p][k];
  }
  reference_strain_ = strain;
  const PairList list(wrapped, radii_, box_, strain, settings_.model.lubrication.max_gap, settings_.skin);
  balance_.set_pairs(list);
  newton_.set_pattern(balance_.resistance());
  layout_ = StateLayout(n, list.size(), settings_.control == FlowControl::stress);
  state_.assign(layout_.size(), 0.0);
  for (const auto& [id, stretch] : stretches) {
    const int i = static_cast<int>(id / n), j = static_cast<int>(id % n);
    const int s = list.find(i, j);
    if (s < 0) continue;  // no longer a pair: the contact has ended
    for (int k = 0; k < 3; ++k) state_[layout_.stretch(s) + k] = stretch[k];
  }
  if (layout_.has_time()) state_[layout_.time()] = time;
  linearization_.assign(list.size(), PairLinearization{});
  linearization_valid_ = false;
  modes_.assign(list.size(), ContactMode::automatic);
  held_ = false;
  // Exact events hold each pair's state between switches; start from the geometry.
  if (settings_.exact_events) modes_from_geometry(strain, reference_positions_.data(), state_.data() + layout_.stretch_begin());
  invalidate();
}

void Suspension::modes_from_geometry(double strain, const double* x, const double* stretches) {
  const PairList& list = balance_.pairs();
  for (std::size_t s = 0; s < list.size(); ++s) {
    const PairGeometry g =
        make_pair_geometry<double>(balance_.separation(s, x, strain), radii_[list[s].i], radii_[list[s].j]);
    if (!g.in_contact()) {
      modes_[s] = ContactMode::separated;
      continue;
    }
    const Vec3 xi(stretches + 3 * s);
    const double ts = (xi - g.normal * g.normal.dot(xi)).norm();
    modes_[s] = ts > 0 && ts >= settings_.model.contact.cone(g.gap) ? ContactMode::slip : ContactMode::stick;
  }
}

std::vector<std::pair<PairId, ContactMode>> Suspension::modes_by_id() const {
  std::vector<std::pair<PairId, ContactMode>> out;
  if (!settings_.exact_events) return out;
  for (std::size_t s = 0; s < modes_.size(); ++s)
    if (modes_[s] != ContactMode::separated) out.emplace_back(balance_.pairs().id(s), modes_[s]);
  return out;
}

void Suspension::set_modes(const std::vector<std::pair<PairId, ContactMode>>& modes) {
  if (!settings_.exact_events) return;
  std::fill(modes_.begin(), modes_.end(), ContactMode::separated);
  const std::size_t n = radii_.size();
  for (const auto& [id, mode] : modes) {
    const int s = balance_.pairs().find(static_cast<int>(id / n), static_cast<int>(id % n));
    if (s >= 0) modes_[s] = mode;
  }
  invalidate();
}

void Suspension::hold_modes(double t, const double* y) {
  if (settings_.exact_events) return;  // already held between events
  std::vector<double> x(3 * radii_.size());
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = reference_positions_[k] + y[k];
  const PairList& list = balance_.pairs();
  const double max_gap = settings_.model.lubrication.max_gap;
  const ContactParameters& contact = settings_.model.contact;
  // Slip → stick needs the direction of slip: the velocities of the last evaluation (at
  // the last Newton iterate of the step just taken) are close enough for its sign.
  const bool have_velocities = velocity_.size() == static_cast<Eigen::Index>(6 * radii_.size());
  bool changed = !held_;
  for (std::size_t s = 0; s < list.size(); ++s) {
    const PairGeometry g =
        make_pair_geometry<double>(balance_.separation(s, x.data(), t), radii_[list[s].i], radii_[list[s].j]);
    ContactMode m;
    if (!g.in_contact()) {
      m = g.reduced_gap < max_gap ? ContactMode::held_apart_near : ContactMode::held_apart_far;
    } else {
      const Vec3 xi(y + layout_.stretch(s));
      const Vec3 ts = xi - g.normal * g.normal.dot(xi);
      const double cone = contact.cone(g.gap);
      if (held_ && modes_[s] == ContactMode::held_slip && have_velocities && ts.norm() > 0) {
        const Vec12T<double> v = balance_.pair_velocity(s, velocity_);
        Vec3 relative = v.segment<3>(6) - v.head<3>();
        relative.x() += shear_rate_ * g.r.z();
        const Vec3 spin(0, 0.5 * shear_rate_, 0);
        const Vec3 rotation = g.ai * (v.segment<3>(3) + spin) + g.aj * (v.tail<3>() + spin);
        const double outward = raw_stretch_rate<double>(g, xi, relative, rotation).dot(ts.normalized());
        m = outward < 0 ? ContactMode::held_stick : ContactMode::held_slip;  // reversal: sticks again
      } else {
        m = ts.norm() > 0 && ts.norm() >= cone ? ContactMode::held_slip : ContactMode::held_stick;
      }
    }
    changed |= m != modes_[s];
    modes_[s] = m;
  }
  held_ = true;
  if (changed) invalidate();
}

void Suspension::release_modes() {
  if (settings_.exact_events || !held_) return;
  std::fill(modes_.begin(), modes_.end(), ContactMode::automatic);
  held_ = false;
  invalidate();
}

std::vector<Vec3> Suspension::positions(const double* y) const {
  std::vector<Vec3> x(radii_.size());
  for (std::size_t p = 0; p < x.size(); ++p)
    for (int k = 0; k < 3; ++k) x[p][k] = reference_positions_[3 * p + k] + y[layout_.displacement(p) + k];
  return x;
}

Configuration Suspension::configuration(double t, const double* y) const {
  Configuration c;
  c.box = box_;
  c.radii = radii_;
  c.strain = t;
  c.positions = positions(y);
  for (auto& x : c.positions) x = box_.wrap(x, t);
  return c;
}

std::vector<std::pair<PairId, Vec3>> Suspension::stretches(const double* y) const {
  std::vector<std::pair<PairId, Vec3>> out;
  const PairList& pairs = balance_.pairs();
  for (std::size_t s = 0; s < pairs.size(); ++s) {
    const Vec3 xi(y + layout_.stretch(s));
    if (xi.squaredNorm() > 0) out.emplace_back(pairs.id(s), xi);
  }
  return out;
}

double Suspension::elapsed_time(double t, const double* y) const {
  // Time in units of 6πη0 a1²/F_R*: strain / Γ̇ (rate control), or the integrated time.
  if (layout_.has_time()) return y[layout_.time()] / settings_.reference_rate;
  return t / settings_.reference_rate;
}

void Suspension::assemble_only(double t, const double* y) {
  const std::size_t n3 = 3 * radii_.size();
  positions_scratch_.resize(n3);
  for (std::size_t k = 0; k < n3; ++k) positions_scratch_[k] = reference_positions_[k] + y[k];
  balance_.assemble(positions_scratch_.data(), t, y + layout_.stretch_begin(), uses_modes() ? modes_.data() : nullptr);
}

std::size_t Suspension::contact_signature(bool with_sliding) const {
  std::size_t h = 1469598103934665603ull;  // FNV-1a over the touching (and sliding) slots
  const auto& terms = balance_.terms();
  for (std::size_t s = 0; s < terms.size(); ++s) {
    if (!terms[s].touching) continue;
    h = (h ^ (2 * s + (with_sliding && terms[s].contact.sliding ? 1 : 0))) * 1099511628211ull;
  }
  return h;
}

void Suspension::evaluate(double t, const double* y) {
  const std::size_t n = layout_.size();
  if (t == evaluated_t_ && evaluated_y_.size() == n && std::memcmp(evaluated_y_.data(), y, n * sizeof(double)) == 0)
    return;
  assemble_only(t, y);
  try {
    balance_.prepare(contact_signature(false));
  } catch (const std::runtime_error& e) {
    invalidate();
    throw RecoverableFailure{e.what()};
  }
  if (settings_.control == FlowControl::rate) {
    shear_rate_ = 1.0;
    balance_.velocities(1.0, velocity_);
  } else {
    // U = γ̇ U_H + U_F; the stress is affine in γ̇ too: pick γ̇ so σ_xz/η0 = 1.
    Eigen::VectorXd uh, uf;
    balance_.solve(balance_.strain_forcing(), uh);
    balance_.solve(balance_.conservative_force(), uf);
    const StressComponents sh = balance_.stress(uh, 1.0), sf = balance_.stress(uf, 0.0);
    const Mat3 hydro = sh.total() - sh.contact - sh.repulsion;
    const double per_rate = hydro(0, 2) / solvent_viscosity, fixed = sf.total()(0, 2) / solvent_viscosity;
    shear_rate_ = (1.0 - fixed) / per_rate;
    if (!(shear_rate_ > 0) || !std::isfinite(shear_rate_)) {
      invalidate();
      throw RecoverableFailure{fmt::format("stress control gives a non-positive shear rate {:.3g}", shear_rate_)};
    }
    velocity_ = shear_rate_ * uh + uf;
  }
  if (!velocity_.allFinite()) {
    invalidate();
    throw RecoverableFailure{"non-finite velocities"};
  }
  evaluated_y_.assign(y, y + n);
  evaluated_t_ = t;
  last_signature_ = contact_signature();
}

void Suspension::rates(const double* y, const Eigen::VectorXd& u, double shear_rate, double* ydot) {
  const double c = 1.0 / shear_rate;  // d/dγ = (γ̇_ref/γ̇) d/dt
  const std::size_t n = radii_.size();
  double speed = 0;
  for (std::size_t p = 0; p < n; ++p) {
    const std::size_t o = layout_.displacement(p);
    const double z = reference_positions_[o + 2] + y[o + 2];
    for (int k = 0; k < 3; ++k) ydot[o + k] = c * u[6 * p + k];
    ydot[o] += z;  // the imposed flow γ̇ z x̂, per unit strain
    speed = std::max(speed, u.segment<3>(6 * p).norm());
  }
  const auto& terms = balance_.terms();
  const auto& pairs = balance_.pairs();
  for (std::size_t s = 0; s < pairs.size(); ++s) {
    const std::size_t o = layout_.stretch(s);
    const Vec3 xi(y + o);
    Vec3 rate;
    if (terms[s].touching || xi.squaredNorm() > 0) {
      Vec12T<double> v;
      v << u.segment<6>(6 * pairs[s].i), u.segment<6>(6 * pairs[s].j);
      const ContactMode mode = uses_modes() ? modes_[s] : ContactMode::automatic;
      rate = slot_stretch_rate<double>(terms[s].geometry, terms[s].touching, xi, v, shear_rate,
                                       settings_.model.contact, mode);
      if (terms[s].contact.sliding) speed = std::max(speed, rate.norm());
    } else {
      rate.setZero();
    }
    for (int k = 0; k < 3; ++k) ydot[o + k] = c * rate[k];
  }
  if (layout_.has_time()) ydot[layout_.time()] = c;
  max_speed_ = c * speed;  // per unit strain
}

void Suspension::rhs(double t, const double* y, double* ydot) {
  evaluate(t, y);
  rates(y, velocity_, shear_rate_, ydot);
  for (std::size_t k = 0; k < layout_.size(); ++k)
    if (!std::isfinite(ydot[k])) throw RecoverableFailure{"non-finite rate"};
}

void Suspension::absolute_tolerances(double atol, double* out) const {
  // Displacements and stretches are both lengths in a1; the stretches' atol may be scaled
  // (measured not to pay at equal η_r error: docs/numerics.md). The time row keeps atol.
  std::fill(out, out + layout_.stretch_begin(), atol);
  std::fill(out + layout_.stretch_begin(), out + layout_.size(), atol * settings_.stretch_atol_scale);
  if (layout_.has_time()) out[layout_.time()] = atol;
}

std::string Suspension::component_name(std::size_t k) const {
  static const char axis[] = {'x', 'y', 'z'};
  if (layout_.has_time() && k == layout_.time()) return "time";
  if (k < layout_.stretch_begin()) return fmt::format("displacement {}{}", k / 3, axis[k % 3]);
  const std::size_t offset = k - layout_.stretch_begin(), s = offset / 3;
  const auto& t = balance_.terms()[s];
  return fmt::format("stretch {}{} of pair {}-{} ({}{})", s, axis[offset % 3],
                     balance_.pairs()[s].i, balance_.pairs()[s].j, t.touching ? "touching" : "apart",
                     t.contact.sliding ? ", sliding" : "");
}

SlotInputs Suspension::slot_inputs(std::size_t s) const {
  const auto& t = balance_.terms()[s];
  SlotInputs in;
  in.r = t.geometry.r;
  in.stretch = balance_.stretches()[s];
  in.ai = radii_[balance_.pairs()[s].i];
  in.aj = radii_[balance_.pairs()[s].j];
  in.mode = uses_modes() ? modes_[s] : ContactMode::automatic;
  in.velocity = balance_.pair_velocity(s, velocity_);
  in.shear_rate = shear_rate_;
  return in;
}

std::uint8_t Suspension::slot_state(std::size_t s) const {
  const auto& t = balance_.terms()[s];
  return static_cast<std::uint8_t>((t.touching ? 1 : 0) | (t.contact.sliding ? 2 : 0) | (t.interacting ? 4 : 0));
}

void Suspension::linearize(double, const double*) {
  ScopedTimer timer(newton_.costs().assembly);
  const auto& terms = balance_.terms();
  linearized_state_.resize(terms.size());
  for (std::size_t s = 0; s < terms.size(); ++s) {
    if (terms[s].interacting) linearization_[s] = linearize_slot(slot_inputs(s), settings_.model);
    linearized_state_[s] = slot_state(s);
  }
}

std::size_t Suspension::linearize_changed() {
  ScopedTimer timer(newton_.costs().assembly);
  const auto& terms = balance_.terms();
  std::size_t changed = 0;
  for (std::size_t s = 0; s < terms.size(); ++s) {
    const std::uint8_t state = slot_state(s);
    if (state == linearized_state_[s]) continue;
    if (terms[s].interacting) linearization_[s] = linearize_slot(slot_inputs(s), settings_.model);
    linearized_state_[s] = state;
    ++changed;
  }
  return changed;
}

namespace {
SystemLinearization make_linearization(const StateLayout& layout, const ForceBalance& balance,
                                       const std::vector<PairLinearization>& slots, double shear_rate,
                                       double relaxation_time) {
  SystemLinearization lin;
  lin.layout = &layout;
  lin.pairs = &balance.pairs();
  lin.resistance = &balance.resistance();
  lin.slots = &slots;
  lin.active.resize(slots.size());
  for (std::size_t s = 0; s < slots.size(); ++s) lin.active[s] = balance.terms()[s].interacting ? 1 : 0;
  lin.rate_scale = 1.0 / shear_rate;
  lin.stretch_decay = 1.0 / relaxation_time;
  return lin;
}
}  // namespace

bool Suspension::newton_setup(double t, const double* y, double gamma, bool jacobian_ok) {
  dae_mode_ = false;
  evaluate(t, y);
  // Only γ changed and the contact set is the one linearized: rebuild N from the saved
  // linearization (and the R it was made with).
  const bool reuse = jacobian_ok && linearization_valid_ && linearization_signature_ == last_signature_;
  try {
    if (reuse) {
      newton_.reassemble(gamma);
      return false;
    }
    linearize(t, y);
    linearization_valid_ = true;
    linearization_signature_ = last_signature_;
    newton_.setup(make_linearization(layout_, balance_, linearization_, shear_rate_,
                                     settings_.model.contact.relaxation_time),
                  gamma, last_signature_);
  } catch (const std::runtime_error& e) {
    throw RecoverableFailure{e.what()};
  }
  return true;
}

void Suspension::newton_solve(const double* b, double* z) { newton_.solve(b, z); }

void Suspension::newton_refresh() {
  if (dae_mode_) {
    const std::vector<double> y = dae_y_, u = dae_u_;
    dae_setup(dae_t_, y.data(), u.data(), newton_.gamma());
    return;
  }
  if (evaluated_y_.size() != layout_.size()) return;
  if (!linearization_valid_) {
    const std::vector<double> y = evaluated_y_;
    newton_setup(evaluated_t_, y.data(), newton_.gamma());
    return;
  }
  // The contact set changed under the iteration: update the slots that switched (at the
  // current iterate) and take R as now assembled; the rest of the linearization stands.
  linearize_changed();
  linearization_signature_ = last_signature_;
  try {
    newton_.setup(make_linearization(layout_, balance_, linearization_, shear_rate_,
                                     settings_.model.contact.relaxation_time),
                  newton_.gamma(), last_signature_);
  } catch (const std::runtime_error& e) {
    throw RecoverableFailure{e.what()};
  }
}

void Suspension::algebraic_state(double t, const double* y, double* u) {
  evaluate(t, y);
  std::copy(velocity_.data(), velocity_.data() + velocity_.size(), u);
}

void Suspension::dae_residual(double t, const double* y, const double* yp, const double* u, double* res_y,
                              double* res_u) {
  if (settings_.control != FlowControl::rate) throw InputError("bdf-dae supports rate control only");
  assemble_only(t, y);
  invalidate();
  const Eigen::Index m = static_cast<Eigen::Index>(6 * radii_.size());
  const Eigen::Map<const Eigen::VectorXd> uu(u, m);
  Eigen::VectorXd ru;
  balance_.resistance().multiply(uu, ru);
  Eigen::Map<Eigen::VectorXd>(res_u, m) = ru - balance_.strain_forcing() - balance_.conservative_force();
  rates(y, uu, 1.0, res_y);
  for (std::size_t k = 0; k < layout_.size(); ++k) res_y[k] = yp[k] - res_y[k];
  last_signature_ = contact_signature();
  dae_mode_ = true;
  dae_t_ = t;
  dae_y_.assign(y, y + layout_.size());
  dae_u_.assign(u, u + m);
}

void Suspension::dae_setup(double t, const double* y, const double* u, double gamma) {
  assemble_only(t, y);
  invalidate();
  velocity_ = Eigen::Map<const Eigen::VectorXd>(u, static_cast<Eigen::Index>(6 * radii_.size()));
  shear_rate_ = 1.0;
  linearize(t, y);
  last_signature_ = contact_signature();
  try {
    newton_.setup(make_linearization(layout_, balance_, linearization_, 1.0, settings_.model.contact.relaxation_time),
                  gamma, last_signature_);
  } catch (const std::runtime_error& e) {
    throw RecoverableFailure{e.what()};
  }
}

void Suspension::dae_solve(const double* b_y, const double* b_u, double* dy, double* du) {
  newton_.solve_dae(b_y, b_u, dy, du);
}

double Suspension::algebraic_scale() const {
  return std::max({1.0, settings_.model.repulsion.amplitude, 1e-2 * settings_.model.contact.kn});
}

int Suspension::root_count() const {
  return settings_.exact_events ? static_cast<int>(2 * layout_.slots()) : 0;
}

void Suspension::roots(double t, const double* y, double* g) {
  const auto& pairs = balance_.pairs();
  bool need_velocities = false;
  for (auto m : modes_) need_velocities |= (m == ContactMode::slip);
  if (need_velocities) evaluate(t, y);
  const std::size_t n3 = 3 * radii_.size();
  std::vector<double> x(n3);
  for (std::size_t k = 0; k < n3; ++k) x[k] = reference_positions_[k] + y[k];
  for (std::size_t s = 0; s < pairs.size(); ++s) {
    const PairGeometry geo =
        make_pair_geometry<double>(balance_.separation(s, x.data(), t), radii_[pairs[s].i], radii_[pairs[s].j]);
    // Hysteresis of kEventHysteresis (reduced units) on the gap root: contact starts at
    // h = −εā and ends at h = +εā. Without it, right after a switch the new mode's gap
    // root sat at round-off noise around 0 (e.g. g = 0, −4e-16, +7e-15 within 1e-11 of
    // strain after a separation): CVODE reported a spurious crossing there, then stopped
    // with CV_ILL_INPUT "Root found at and very near t" (two-sphere collision test,
    // tests/integrators). Now the new root starts 2ε away from zero. ε is far above the
    // round-off of h/ā and far below any integration error (spring force jump kn ā² ε).
    constexpr double kEventHysteresis = 1e-10;
    g[2 * s] = geo.gap / geo.mean_radius() + (modes_[s] == ContactMode::separated ? kEventHysteresis : -kEventHysteresis);
    const Vec3 xi(y + layout_.stretch(s));
    const Vec3 ts = xi - geo.normal * geo.normal.dot(xi);
    switch (modes_[s]) {
      case ContactMode::stick:  // sticks while |ξ_t| < cone
        g[2 * s + 1] = (settings_.model.contact.cone(geo.gap) - ts.norm()) / geo.mean_radius();
        break;
      case ContactMode::slip: {  // slides while the raw slip points outwards
        Vec12T<double> v = balance_.pair_velocity(s, velocity_);
        Vec3 relative = v.segment<3>(6) - v.head<3>();
        relative.x() += shear_rate_ * geo.r.z();
        const Vec3 spin(0, 0.5 * shear_rate_, 0);
        const Vec3 rotation = geo.ai * (v.segment<3>(3) + spin) + geo.aj * (v.tail<3>() + spin);
        const Vec3 raw = raw_stretch_rate<double>(geo, xi, relative, rotation);
        g[2 * s + 1] = ts.norm() > 0 ? -raw.dot(ts.normalized()) : 1.0;
        break;
      }
      default: g[2 * s + 1] = 1.0;
    }
  }
}

int Suspension::handle_roots(double t, double* y, const int* which) {
  int switches = 0;
  const auto& pairs = balance_.pairs();
  const std::size_t n3 = 3 * radii_.size();
  std::vector<double> x(n3);
  for (std::size_t k = 0; k < n3; ++k) x[k] = reference_positions_[k] + y[k];
  for (std::size_t s = 0; s < pairs.size(); ++s) {
    const int gap_root = which[2 * s], coulomb_root = which[2 * s + 1];
    if (!gap_root && !coulomb_root) continue;
    double* xi = y + layout_.stretch(s);
    const PairGeometry geo =
        make_pair_geometry<double>(balance_.separation(s, x.data(), t), radii_[pairs[s].i], radii_[pairs[s].j]);
    const ContactMode before = modes_[s];
    if (gap_root < 0 && before == ContactMode::separated) {
      modes_[s] = ContactMode::stick;  // contact starts with zero stretch
      std::fill(xi, xi + 3, 0.0);
    } else if (gap_root > 0 && before != ContactMode::separated) {
      modes_[s] = ContactMode::separated;  // contact ends: the stretch is dropped
      std::fill(xi, xi + 3, 0.0);
    } else if (coulomb_root < 0 && before == ContactMode::stick) {
      modes_[s] = ContactMode::slip;
      const Vec3 p = project_stretch(geo, Vec3(xi), settings_.model.contact);
      for (int k = 0; k < 3; ++k) xi[k] = p[k];
    } else if (coulomb_root > 0 && before == ContactMode::slip) {
      modes_[s] = ContactMode::stick;
    }
    switches += modes_[s] != before;
  }
  if (switches) invalidate();
  return switches;
}

bool Suspension::needs_restart(double t, const double* y) const {
  // Relative vectors change by at most 2 max|non-affine displacement| + |Δγ| r (see docs/numerics.md).
  const double dgamma = t - reference_strain_;
  double max_na = 0;
  for (std::size_t p = 0; p < radii_.size(); ++p) {
    const std::size_t o = layout_.displacement(p);
    const Vec3 na(y[o] - dgamma * reference_positions_[o + 2], y[o + 1], y[o + 2]);
    max_na = std::max(max_na, na.norm());
  }
  const double amax = *std::max_element(radii_.begin(), radii_.end());
  const double reach = balance_.pairs().list_distance(amax, amax);
  return 2 * max_na + std::abs(dgamma) * reach > settings_.skin;
}

void Suspension::restart(double t, const double* y) {
  const double time = layout_.has_time() ? y[layout_.time()] : 0.0;
  // Keep the stretches (and, with exact events, the held modes) of touching pairs only:
  // a separated pair's stretch is dropped.
  std::vector<std::pair<PairId, Vec3>> keep;
  std::vector<std::pair<PairId, ContactMode>> held;
  const auto& pairs = balance_.pairs();
  const std::vector<Vec3> x = positions(y);
  for (std::size_t s = 0; s < pairs.size(); ++s) {
    const Vec3 r = x[pairs[s].j] - x[pairs[s].i] + box_.image_offset(pairs[s].image, t);
    const bool touching = settings_.exact_events ? modes_[s] != ContactMode::separated
                                                 : r.norm() < radii_[pairs[s].i] + radii_[pairs[s].j];
    if (settings_.exact_events && touching) held.emplace_back(pairs.id(s), modes_[s]);
    const Vec3 xi(y + layout_.stretch(s));
    if (touching && xi.squaredNorm() > 0) keep.emplace_back(pairs.id(s), xi);
  }
  build(t, x, keep, time);
  if (settings_.exact_events) {
    for (auto& m : modes_) m = ContactMode::separated;
    const std::size_t n = radii_.size();
    for (const auto& [id, mode] : held) {
      const int s = balance_.pairs().find(static_cast<int>(id / n), static_cast<int>(id % n));
      if (s >= 0) modes_[s] = mode;
    }
  }
  ++rebuilds_;
}

void Suspension::project(double t, double* y) {
  const auto& pairs = balance_.pairs();
  const std::size_t n3 = 3 * radii_.size();
  std::vector<double> x(n3);
  for (std::size_t k = 0; k < n3; ++k) x[k] = reference_positions_[k] + y[k];
  for (std::size_t s = 0; s < pairs.size(); ++s) {
    double* xi = y + layout_.stretch(s);
    const PairGeometry geo =
        make_pair_geometry<double>(balance_.separation(s, x.data(), t), radii_[pairs[s].i], radii_[pairs[s].j]);
    const Vec3 p = project_stretch(geo, Vec3(xi), settings_.model.contact);
    for (int k = 0; k < 3; ++k) xi[k] = p[k];
  }
  invalidate();
}

Observation Suspension::observe(double t, const double* y) {
  evaluate(t, y);
  Observation o;
  o.strain = t;
  o.time = elapsed_time(t, y);
  o.shear_rate = shear_rate_;
  o.stress = balance_.stress(velocity_, shear_rate_);
  o.rheology = rheology(o.stress, shear_rate_);
  o.counts = balance_.contact_counts();
  o.particles = radii_.size();
  double v = 0;
  for (double a : radii_) v += 4.0 / 3.0 * M_PI * a * a * a;
  o.phi = v / box_.volume();
  return o;
}

}  // namespace oobleck
