#include "oobleck/problem/suspension.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <Eigen/Cholesky>
#include <fmt/format.h>

#include "oobleck/hydrodynamics/stokes_drag.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

Suspension::Suspension(const Configuration& initial, const SuspensionSettings& settings,
                       const ContactHistory& history, double time)
    : settings_(settings),
      radii_(initial.radii),
      box_(initial.box),
      balance_(settings.model, initial.radii, initial.box, settings.resistance_solver),
      newton_(settings.newton_solver, settings.newton_method) {
  initial.validate();
  balance_.set_iterative(settings.rhs_tolerance, 25);
  newton_.set_iterative(settings.newton_tolerance, 15);
  const std::size_t h = static_cast<std::size_t>(history_size(settings.model.law));
  if (history.pairs() > 0 && history.size != h)
    throw InputError(fmt::format("the contact history has {} values per pair; contact.law = {} needs {}", history.size,
                                 law_name(settings.model.law), h));
  initial_variable_ = settings.control == FlowControl::stress ? time : initial.strain;
  build(initial.strain, initial.positions, history);
}

void Suspension::build(double strain, const std::vector<Vec3>& positions, const ContactHistory& history) {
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
  coupling_.active = false;  // its vectors are of the old layout
  const std::size_t h = static_cast<std::size_t>(history_size(settings_.model.law));
  layout_ = StateLayout(n, list.size(), h, settings_.control == FlowControl::stress);
  state_.assign(layout_.size(), 0.0);
  for (std::size_t k = 0; k < history.pairs(); ++k) {
    const PairId id = history.ids[k];
    const int s = list.find(static_cast<int>(id / n), static_cast<int>(id % n));
    if (s < 0) continue;  // no longer a pair: the contact has ended
    std::copy(history.of(k), history.of(k) + h, state_.begin() + static_cast<std::ptrdiff_t>(layout_.history(s)));
  }
  if (layout_.has_strain()) state_[layout_.strain()] = strain;
  linearization_.assign(list.size(), PairLinearization(static_cast<int>(h)));
  linearization_valid_ = false;
  modes_.assign(list.size(), ContactMode::automatic);
  onset_history_.assign(h * list.size(), 0.0);
  has_onset_offsets_ = false;
  held_ = false;
  // Exact events hold each pair's state between switches; start from the geometry.
  if (settings_.exact_events) {
    modes_from_geometry(strain, reference_positions_.data(), state_.data() + layout_.history_begin());
    settle_slip_ = true;
  }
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
  c.strain = strain_of(t, y);
  c.positions = positions(y);
  for (auto& x : c.positions) x = box_.wrap(x, c.strain);
  return c;
}

ContactHistory Suspension::contact_history(const double* y) const {
  ContactHistory out;
  out.size = layout_.history_size();
  const PairList& pairs = balance_.pairs();
  std::vector<double> h(out.size);
  for (std::size_t s = 0; s < pairs.size(); ++s) {
    slot_law_history(s, y, h.data());
    if (std::any_of(h.begin(), h.end(), [](double v) { return v != 0; })) out.add(pairs.id(s), h.data());
  }
  return out;
}

void Suspension::slot_law_history(std::size_t s, const double* y, double* out) const {
  const std::size_t h = layout_.history_size();
  const double* raw = y + layout_.history(s);
  const double* onset = onset_history_.data() + h * s;
  for (std::size_t k = 0; k < h; ++k) out[k] = has_onset_offsets_ ? raw[k] - onset[k] : raw[k];
}

const double* Suspension::law_histories(const double* y) {
  const double* raw = y + layout_.history_begin();
  if (!has_onset_offsets_) return raw;
  law_histories_.resize(onset_history_.size());
  for (std::size_t k = 0; k < onset_history_.size(); ++k) law_histories_[k] = raw[k] - onset_history_[k];
  return law_histories_.data();
}

double Suspension::elapsed_time(double t, const double* y) const {
  // Time in units of 6πη0 a1²/F_R*: t in units 1/γ̇_ref over Γ̇_ref (rate) or σ̃ (stress).
  (void)y;
  return t / settings_.reference_rate;
}

void Suspension::assemble_only(double t, const double* y) {
  const std::size_t n3 = 3 * radii_.size();
  positions_scratch_.resize(n3);
  for (std::size_t k = 0; k < n3; ++k) positions_scratch_[k] = reference_positions_[k] + y[k];
  balance_.assemble(positions_scratch_.data(), strain_of(t, y), law_histories(y),
                    uses_modes() ? modes_.data() : nullptr);
}

std::size_t Suspension::contact_signature(bool with_sliding) const {
  std::size_t h = 1469598103934665603ull;  // FNV-1a over the touching (and sliding) slots
  const auto& terms = balance_.terms();
  for (std::size_t s = 0; s < terms.size(); ++s) {
    if (!terms[s].touching) continue;
    h = (h ^ (2 * s + (with_sliding && terms[s].contact.sliding ? 1 : 0))) * 1099511628211ull;
    if (with_sliding && terms[s].contact.rolling_capped) h = (h ^ ~s) * 1099511628211ull;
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
    // U = γ̇ U_H + U_F; the stress is affine in γ̇ too: pick γ̇ so σ_xz/η0 = 1. γ̇ may be zero
    // or negative (a jammed or recoiling state): the independent variable is time.
    Eigen::VectorXd uh, uf;
    balance_.solve(balance_.strain_forcing(), uh);
    balance_.solve(balance_.conservative_force(), uf);
    const StressComponents sh = balance_.stress(uh, 1.0), sf = balance_.stress(uf, 0.0);
    const Mat3 hydro = sh.total() - sh.contact - sh.repulsion;
    const double per_rate = hydro(0, 2) / solvent_viscosity, fixed = sf.total()(0, 2) / solvent_viscosity;
    shear_rate_ = (1.0 - fixed) / per_rate;
    if (!std::isfinite(shear_rate_) || !(per_rate > 0)) {
      invalidate();
      throw RecoverableFailure{fmt::format("stress control: the hydrodynamic stress per unit rate is {:.3g} (must be "
                                           "positive), giving the shear rate {:.3g}", per_rate, shear_rate_)};
    }
    velocity_ = shear_rate_ * uh + uf;
    unit_rate_velocity_ = std::move(uh);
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
  // t is time in units 1/γ̇_ref (rate control: the strain, as γ̇/γ̇_ref = 1).
  const double c = layout_.has_strain() ? 1.0 : 1.0 / shear_rate;
  const double affine = layout_.has_strain() ? shear_rate : 1.0;
  const std::size_t n = radii_.size();
  double speed = 0;
  for (std::size_t p = 0; p < n; ++p) {
    const std::size_t o = layout_.displacement(p);
    const double z = reference_positions_[o + 2] + y[o + 2];
    for (int k = 0; k < 3; ++k) ydot[o + k] = c * u[6 * p + k];
    ydot[o] += imposed_velocity_x(z, affine);  // the imposed flow
    speed = std::max(speed, u.segment<3>(6 * p).norm());
  }
  const double* histories = law_histories(y);
  std::visit([&](const auto& law) { speed = std::max(speed, history_rates(law, histories, u, shear_rate, ydot)); },
             settings_.model.law);
  if (layout_.has_strain()) ydot[layout_.strain()] = shear_rate;
  max_speed_ = c * speed;  // per unit t
}

template <class Law>
double Suspension::history_rates(const Law& law, const double* histories, const Eigen::VectorXd& u,
                                 double shear_rate, double* ydot) const {
  constexpr int H = Law::history_size;
  using History = HistoryT<double, H>;
  const double c = layout_.has_strain() ? 1.0 : 1.0 / shear_rate;
  const auto& terms = balance_.terms();
  const auto& pairs = balance_.pairs();
  double speed = 0;  // of the histories the law's step rule counts
  for (std::size_t s = 0; s < pairs.size(); ++s) {
    const std::size_t o = layout_.history(s);
    const History xi = Eigen::Map<const History>(histories + H * s);
    History rate;
    if (terms[s].touching || xi.squaredNorm() > 0) {
      Vec12T<double> v;
      v << u.segment<6>(6 * pairs[s].i), u.segment<6>(6 * pairs[s].j);
      const ContactMode mode = uses_modes() ? modes_[s] : ContactMode::automatic;
      rate = law.template rate<double>(terms[s].geometry, terms[s].touching, xi, v, shear_rate, settings_.model.contact,
                                       mode);
      if (terms[s].touching) speed = std::max(speed, law.step_speed(terms[s].contact, rate));
    } else {
      rate.setZero();
    }
    for (int k = 0; k < H; ++k) ydot[o + k] = c * rate[k];
  }
  return speed;
}

void Suspension::rhs(double t, const double* y, double* ydot) {
  evaluate(t, y);
  rates(y, velocity_, shear_rate_, ydot);
  for (std::size_t k = 0; k < layout_.size(); ++k)
    if (!std::isfinite(ydot[k])) throw RecoverableFailure{"non-finite rate"};
}

void Suspension::absolute_tolerances(double atol, double* out) const {
  // Displacements and stretches are both lengths in a1; the stretches' atol may be scaled
  // (measured not to pay at equal η_r error: docs/numerics.md). The strain row keeps atol.
  std::fill(out, out + layout_.history_begin(), atol);
  std::fill(out + layout_.history_begin(), out + layout_.size(), atol * settings_.stretch_atol_scale);
  if (layout_.has_strain()) out[layout_.strain()] = atol;
}

std::string Suspension::component_name(std::size_t k) const {
  static const char axis[] = {'x', 'y', 'z'};
  if (layout_.has_strain() && k == layout_.strain()) return "strain";
  if (k < layout_.history_begin()) return fmt::format("displacement {}{}", k / 3, axis[k % 3]);
  const std::size_t offset = k - layout_.history_begin(), s = offset / layout_.history_size();
  const std::size_t component = offset % layout_.history_size();
  const auto& t = balance_.terms()[s];
  const std::string_view vector = contact_law_info(law_name(settings_.model.law)).history_vectors[component / 3];
  return fmt::format("{} {}{} of pair {}-{} ({}{})", vector, s, axis[component % 3],
                     balance_.pairs()[s].i, balance_.pairs()[s].j, t.touching ? "touching" : "apart",
                     t.contact.sliding ? ", sliding" : "");
}

ContactRelaxation Suspension::stiffest_contact() const {
  // Each touching pair alone: the spring's unit force pattern b (its mode) against the pair's
  // 12 x 12 resistance (drags, dashpot, tangential lubrication at contact) relaxes at the rate
  // λ = k ā bᵀR⁻¹b (docs/numerics.md); a sliding stretch relaxes onto the cone in t_n.
  using Mat12 = Eigen::Matrix<double, 12, 12>;
  const ContactParameters& cp = settings_.model.contact;
  const auto& terms = balance_.terms();
  const auto& pairs = balance_.pairs();
  ContactRelaxation stiffest;
  const auto consider = [&](double rate, std::size_t s, const char* mode) {
    const double time = (layout_.has_strain() ? 1.0 : shear_rate_) / rate;  // in units of t
    if (!(time < stiffest.time)) return;
    stiffest.time = time;
    stiffest.contact = fmt::format("pair {}-{} (touching, {}): {}", pairs[s].i, pairs[s].j,
                                   terms[s].contact.sliding ? "sliding" : "stuck", mode);
  };
  for (std::size_t s = 0; s < terms.size(); ++s) {
    const PairTerms& t = terms[s];
    if (!t.touching) continue;
    const PairGeometry& g = t.geometry;
    Mat6T<double> ii, ij, jj;
    t.resistance.blocks(ii, ij, jj);
    Mat12 r;
    r << ii, ij, ij.transpose(), jj;
    if (settings_.model.stokes_drag)
      for (int k = 0; k < 3; ++k) {
        r(k, k) += translational_drag(g.ai), r(6 + k, 6 + k) += translational_drag(g.aj);
        r(3 + k, 3 + k) += rotational_drag(g.ai), r(9 + k, 9 + k) += rotational_drag(g.aj);
      }
    const Eigen::LDLT<Mat12> mobility(r);
    if (mobility.info() != Eigen::Success) continue;
    const Vec3 n = g.normal;
    Vec12T<double> squeeze = Vec12T<double>::Zero();  // overlap rate −n·(U_j − U_i)
    squeeze << n, Vec3::Zero(), -n, Vec3::Zero();
    const double normal_mobility = squeeze.dot(mobility.solve(squeeze));
    if (normal_mobility > 0)
      consider(cp.kn * g.mean_radius() * normal_mobility, s, "normal spring against the dashpot");
    if (t.contact.sliding) {
      consider(1.0 / cp.relaxation_time, s, "stretch relaxing onto the Coulomb cone");
    } else if (cp.kt > 0) {
      // Stretch rate along e ⊥ n: e·(U_j − U_i) − (a_iΩ_i + a_jΩ_j)·(n × e); the spring's force
      // and torques have the same pattern (the lubrication is axisymmetric: any e will do).
      const Vec3 e = n.unitOrthogonal(), ne = n.cross(e);
      Vec12T<double> slip;
      slip << e, g.ai * ne, -e, g.aj * ne;
      const double tangential_mobility = slip.dot(mobility.solve(slip));
      if (tangential_mobility > 0)
        consider(cp.kt * g.mean_radius() * tangential_mobility, s,
                 "tangential spring against the tangential resistance");
    }
  }
  return stiffest;
}

SlotInputs Suspension::slot_inputs(std::size_t s) const {
  const auto& t = balance_.terms()[s];
  SlotInputs in;
  in.r = t.geometry.r;
  in.history = Eigen::Map<const Eigen::VectorXd>(balance_.history(s),
                                                 static_cast<Eigen::Index>(balance_.history_size()));
  in.ai = radii_[balance_.pairs()[s].i];
  in.aj = radii_[balance_.pairs()[s].j];
  in.mode = uses_modes() ? modes_[s] : ContactMode::automatic;
  in.velocity = balance_.pair_velocity(s, velocity_);
  in.shear_rate = shear_rate_;
  return in;
}

std::uint8_t Suspension::slot_state(std::size_t s) const {
  const auto& t = balance_.terms()[s];
  return static_cast<std::uint8_t>((t.touching ? 1 : 0) | (t.contact.sliding ? 2 : 0) | (t.interacting ? 4 : 0) |
                                   (t.contact.rolling_capped ? 8 : 0));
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
  // t is time in units 1/γ̇_ref; under rate control γ̇/γ̇_ref = 1 and both factors are 1.
  SystemLinearization lin;
  lin.layout = &layout;
  lin.pairs = &balance.pairs();
  lin.resistance = &balance.resistance();
  lin.slots = &slots;
  lin.history_size = static_cast<int>(layout.history_size());
  lin.active.resize(slots.size());
  for (std::size_t s = 0; s < slots.size(); ++s) lin.active[s] = balance.terms()[s].interacting ? 1 : 0;
  lin.rate_scale = layout.has_strain() ? 1.0 : 1.0 / shear_rate;
  lin.affine_rate = layout.has_strain() ? shear_rate : 1.0;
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
      refactor_shear_rate_coupling();
      return false;
    }
    linearize(t, y);
    linearization_valid_ = true;
    linearization_signature_ = last_signature_;
    newton_.setup(make_linearization(layout_, balance_, linearization_, shear_rate_,
                                     settings_.model.contact.relaxation_time),
                  gamma, last_signature_);
    couple_shear_rate(t, y);
  } catch (const std::runtime_error& e) {
    throw RecoverableFailure{e.what()};
  }
  return true;
}

void Suspension::newton_solve(const double* b, double* z) {
  newton_.solve(b, z);
  apply_shear_rate_coupling(z);
}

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
    const std::vector<double> y = evaluated_y_;
    couple_shear_rate(evaluated_t_, y.data());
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

bool Suspension::needs_restart(double t, const double* y) const {
  // Relative vectors change by at most 2 max|non-affine displacement| + |Δγ| r (see docs/numerics.md).
  const double dgamma = strain_of(t, y) - reference_strain_;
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
  // Keep the contact histories (and, with exact events, the held modes) of touching pairs
  // only: a separated pair's history is dropped. Step-through: the onset offsets are folded
  // in (the law's history is kept), and a contact starting here (held apart over the step
  // just taken) starts unstretched, as hold_modes would have made it.
  const double strain = strain_of(t, y);
  ContactHistory keep;
  keep.size = layout_.history_size();
  std::vector<double> h(keep.size);
  const std::vector<std::pair<PairId, ContactMode>> held = modes_by_id();
  const auto& pairs = balance_.pairs();
  const std::vector<Vec3> x = positions(y);
  for (std::size_t s = 0; s < pairs.size(); ++s) {
    const Vec3 r = x[pairs[s].j] - x[pairs[s].i] + box_.image_offset(pairs[s].image, strain);
    const bool touching = settings_.exact_events ? modes_[s] != ContactMode::separated
                                                 : r.norm() < radii_[pairs[s].i] + radii_[pairs[s].j];
    slot_law_history(s, y, h.data());
    if (held_ && !settings_.exact_events && held_apart(modes_[s])) std::fill(h.begin(), h.end(), 0.0);
    if (touching && std::any_of(h.begin(), h.end(), [](double v) { return v != 0; })) keep.add(pairs.id(s), h.data());
  }
  build(strain, x, keep);  // the law's H is unchanged: no size check
  if (settings_.exact_events || !held.empty()) set_modes(held);  // the held states go on
  // As after a resume from a checkpoint taken here, which has no velocities: the two go on alike.
  velocity_.resize(0);
  ++rebuilds_;
}

Observation Suspension::observe(double t, const double* y) {
  evaluate(t, y);
  Observation o;
  o.strain = strain_of(t, y);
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
