// The Suspension's discrete contact state: modes held over steps (step-through), the
// exact-event roots and switches, and the fixed-step projection. Each pair's decision is
// its contact law's (contacts/); this file only loops over slots and keeps the range.
#include <algorithm>
#include <array>

#include "oobleck/problem/suspension.hpp"

namespace oobleck {

// kEventHysteresis (contacts/contact_law.hpp) sets where the gap roots switch.

std::vector<double> Suspension::absolute_positions(const double* y) const {
  std::vector<double> x(3 * radii_.size());
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = reference_positions_[k] + y[k];
  return x;
}

PairGeometry Suspension::slot_geometry(std::size_t s, const double* x, double strain) const {
  const PairList& list = balance_.pairs();
  return make_pair_geometry<double>(balance_.separation(s, x, strain), radii_[list[s].i], radii_[list[s].j]);
}

void Suspension::modes_from_geometry(double strain, const double* x, const double* histories) {
  const std::size_t h = layout_.history_size();
  std::visit(
      [&](const auto& law) {
        for (std::size_t s = 0; s < balance_.pairs().size(); ++s) {
          const PairGeometry g = slot_geometry(s, x, strain);
          modes_[s] = g.in_contact() ? law.mode_from_state(g, histories + h * s, settings_.model.contact)
                                     : ContactMode::separated;
        }
      },
      settings_.model.law);
}

std::vector<std::pair<PairId, ContactMode>> Suspension::modes_by_id() const {
  std::vector<std::pair<PairId, ContactMode>> out;
  for (std::size_t s = 0; s < modes_.size(); ++s)
    if (settings_.exact_events ? modes_[s] != ContactMode::separated : held_ && held_contact(modes_[s]))
      out.emplace_back(balance_.pairs().id(s), modes_[s]);
  return out;
}

// Step-through: the modes become those held over the step just taken, so the next
// hold_modes keeps a sliding contact sliding unless its slip reversed. Deciding afresh from
// the geometry would hold stuck every sliding contact whose stretch trails a growing cone
// (it ends each step just inside it): a spurious stick at every rebuild and checkpoint.
void Suspension::set_modes(const std::vector<std::pair<PairId, ContactMode>>& modes) {
  const bool exact = settings_.exact_events;
  // A checkpoint of the other event mode: its modes are not this run's states (the geometry decides).
  if (std::any_of(modes.begin(), modes.end(), [&](const auto& m) { return held_contact(m.second) == exact; })) return;
  std::fill(modes_.begin(), modes_.end(), exact ? ContactMode::separated : ContactMode::automatic);
  const std::size_t n = radii_.size();
  for (const auto& [id, mode] : modes) {
    const int s = balance_.pairs().find(static_cast<int>(id / n), static_cast<int>(id % n));
    if (s >= 0) modes_[s] = mode;
  }
  if (!exact) held_ = !modes.empty();
  invalidate();
}

void Suspension::settle_slip_modes(double t, const double* y) {
  const std::vector<double> x = absolute_positions(y);
  std::visit(
      [&](const auto& law) {
        using Law = std::decay_t<decltype(law)>;
        const double strain = strain_of(t, y);
        const ContactParameters& contact = settings_.model.contact;
        int switches = 0;
        for (int pass = 0; pass < settings_.slip_settle_passes; ++pass) {
          evaluate(t, y);
          switches = 0;
          for (std::size_t s = 0; s < balance_.pairs().size(); ++s) {
            if (!Law::root_needs_velocities(modes_[s], contact)) continue;
            const PairGeometry geo = slot_geometry(s, x.data(), strain);
            const double g = law.friction_root(geo, y + layout_.history(s), modes_[s],
                                               balance_.pair_velocity(s, velocity_), shear_rate_, contact);
            const int sign = g > 0 ? 1 : (g < 0 ? -1 : 0);
            // Switching leaves the state as it is (a stretch starting to slide is on the cone
            // to the integration error, and a sliding force is capped whatever its norm).
            std::array<double, kMaxContactHistory> h{};
            std::copy(y + layout_.history(s), y + layout_.history(s) + layout_.history_size(), h.begin());
            const ContactMode after = law.after_root(geo, h.data(), modes_[s], 0, sign, contact);
            switches += after != modes_[s];
            modes_[s] = after;
          }
          if (!switches) break;
          invalidate();
        }
        if (switches) ++unsettled_slips_;  // the last pass's switches are not re-checked (possibly a cycle)
      },
      settings_.model.law);
}

// With contact roots a held pair switches where its root does (h = ∓εā), so the root
// functions stay continuous across step ends; otherwise at h = 0.
bool Suspension::in_contact_for_hold(const PairGeometry& g, std::size_t s) const {
  if (!settings_.contact_roots || !held_) return g.in_contact();
  const double reduced = g.gap / g.mean_radius();
  if (held_apart(modes_[s])) return reduced < -kEventHysteresis;
  if (held_contact(modes_[s])) return reduced < kEventHysteresis;
  return g.in_contact();
}

void Suspension::hold_modes(double t, const double* y) {
  if (settings_.exact_events) {  // held between events; after a switch, the velocity-dependent ones settle
    if (settle_slip_) settle_slip_modes(t, y);
    settle_slip_ = false;
    return;
  }
  const std::vector<double> x = absolute_positions(y);
  const double max_gap = settings_.model.lubrication.max_gap;
  // The law's slip → stick decision reads the velocities of the last evaluation.
  const bool have_velocities = velocity_.size() == static_cast<Eigen::Index>(6 * radii_.size());
  bool changed = !held_;
  const std::size_t h = layout_.history_size();
  std::array<double, kMaxContactHistory> since_onset{};
  std::visit(
      [&](const auto& law) {
        for (std::size_t s = 0; s < balance_.pairs().size(); ++s) {
          const PairGeometry g = slot_geometry(s, x.data(), strain_of(t, y));
          double* onset = onset_history_.data() + h * s;
          ContactMode m;
          if (!in_contact_for_hold(g, s)) {
            m = g.reduced_gap < max_gap ? ContactMode::held_apart_near : ContactMode::held_apart_far;
            std::fill(onset, onset + h, 0.0);  // apart: the state's history decays on t_n, unused
          } else {
            const ContactMode previous = held_ ? modes_[s] : ContactMode::automatic;
            const double* raw = y + layout_.history(s);
            // A new contact (held apart over the step just taken) starts unstretched, as with
            // exact events: its springs act on the history less its value now, so the state
            // stays continuous and the integrator goes on without a restart.
            if (held_apart(previous)) std::copy(raw, raw + h, onset);
            for (std::size_t k = 0; k < h; ++k) since_onset[k] = raw[k] - onset[k];
            Vec12T<double> v;
            if (have_velocities) v = balance_.pair_velocity(s, velocity_);
            m = law.held_mode(g, since_onset.data(), previous, have_velocities ? &v : nullptr, shear_rate_,
                              settings_.model.contact);
          }
          changed |= m != modes_[s];
          modes_[s] = m;
        }
      },
      settings_.model.law);
  has_onset_offsets_ = std::any_of(onset_history_.begin(), onset_history_.end(), [](double v) { return v != 0; });
  held_ = true;
  if (changed) invalidate();
}

void Suspension::release_modes() {
  if (settings_.exact_events || !held_) return;
  std::fill(modes_.begin(), modes_.end(), ContactMode::automatic);
  held_ = false;
  invalidate();
}

int Suspension::root_count() const {
  if (settings_.exact_events) return static_cast<int>(2 * layout_.slots());
  return settings_.contact_roots ? static_cast<int>(layout_.slots()) : 0;
}

void Suspension::roots(double t, const double* y, double* g) {
  if (!settings_.exact_events) return contact_roots(t, y, g);
  std::visit(
      [&](const auto& law) {
        using Law = std::decay_t<decltype(law)>;
        bool need_velocities = false;
        for (auto m : modes_) need_velocities |= Law::root_needs_velocities(m, settings_.model.contact);
        if (need_velocities) evaluate(t, y);
        const std::vector<double> x = absolute_positions(y);
        for (std::size_t s = 0; s < balance_.pairs().size(); ++s) {
          const PairGeometry geo = slot_geometry(s, x.data(), strain_of(t, y));
          // The gap root with its hysteresis (kEventHysteresis, contacts/contact_law.hpp).
          g[2 * s] = geo.gap / geo.mean_radius() +
                     (modes_[s] == ContactMode::separated ? kEventHysteresis : -kEventHysteresis);
          const bool moving = Law::root_needs_velocities(modes_[s], settings_.model.contact);
          const Vec12T<double> v = moving ? balance_.pair_velocity(s, velocity_) : Vec12T<double>::Zero();
          g[2 * s + 1] =
              modes_[s] == ContactMode::separated
                  ? 1.0
                  : law.friction_root(geo, y + layout_.history(s), modes_[s], v, shear_rate_, settings_.model.contact);
        }
      },
      settings_.model.law);
}

// Step-through's contact roots: the gap of each pair held over the step, with the hysteresis
// of exact events' (a contact starts at h = −εā and ends at +εā); stick/slip has none.
void Suspension::contact_roots(double t, const double* y, double* g) {
  const std::vector<double> x = absolute_positions(y);
  for (std::size_t s = 0; s < balance_.pairs().size(); ++s) {
    if (!held_ || modes_[s] == ContactMode::automatic) {
      g[s] = 1.0;
      continue;
    }
    const PairGeometry geo = slot_geometry(s, x.data(), strain_of(t, y));
    g[s] = geo.gap / geo.mean_radius() + (held_apart(modes_[s]) ? kEventHysteresis : -kEventHysteresis);
  }
}

int Suspension::handle_roots(double t, double* y, const int* which) {
  if (!settings_.exact_events) {  // contact roots: the restart's hold_modes decides the new modes
    int switches = 0;
    for (std::size_t s = 0; s < balance_.pairs().size(); ++s) switches += which[s] != 0;
    return switches;
  }
  int switches = 0;
  const std::vector<double> x = absolute_positions(y);
  std::visit(
      [&](const auto& law) {
        for (std::size_t s = 0; s < balance_.pairs().size(); ++s) {
          const int gap_root = which[2 * s], friction_root = which[2 * s + 1];
          if (!gap_root && !friction_root) continue;
          const ContactMode before = modes_[s];
          modes_[s] = law.after_root(slot_geometry(s, x.data(), strain_of(t, y)), y + layout_.history(s), before,
                                     gap_root, friction_root, settings_.model.contact);
          switches += modes_[s] != before;
        }
      },
      settings_.model.law);
  if (switches) {
    invalidate();
    settle_slip_ = true;
  }
  return switches;
}

void Suspension::project(double t, double* y) {
  const std::vector<double> x = absolute_positions(y);
  const std::size_t h = layout_.history_size();
  std::array<double, kMaxContactHistory> since_onset{};
  std::visit(
      [&](const auto& law) {
        for (std::size_t s = 0; s < balance_.pairs().size(); ++s) {
          const PairGeometry g = slot_geometry(s, x.data(), strain_of(t, y));
          double* history = y + layout_.history(s);
          double* onset = onset_history_.data() + h * s;
          if (!has_onset_offsets_ || std::all_of(onset, onset + h, [](double v) { return v == 0; })) {
            law.project(g, history, settings_.model.contact);
            continue;
          }
          // The law projects its own history (the state's less the onset offset).
          for (std::size_t k = 0; k < h; ++k) since_onset[k] = history[k] - onset[k];
          law.project(g, since_onset.data(), settings_.model.contact);
          if (!g.in_contact()) std::fill(onset, onset + h, 0.0);  // dropped: the offset with it
          for (std::size_t k = 0; k < h; ++k) history[k] = since_onset[k] + onset[k];
        }
      },
      settings_.model.law);
  invalidate();
}

}  // namespace oobleck
