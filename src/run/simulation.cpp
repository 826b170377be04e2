#include "oobleck/run/simulation.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>

#include <fmt/format.h>

#include "oobleck/geometry/packing.hpp"
#include "oobleck/io/case_file.hpp"
#include "oobleck/io/case_file_fit.hpp"
#include "oobleck/io/configuration_io.hpp"
#include "oobleck/io/hdf5.hpp"
#include "oobleck/problem/ode_problem.hpp"
#include "oobleck/hydrodynamics/lubrication.hpp"
#include "oobleck/stress/contact_network.hpp"
#include "oobleck/problem/particle_stress.hpp"
#include "oobleck/util/errors.hpp"
#include "oobleck/util/interrupt.hpp"
#include "oobleck/util/build_info.hpp"
#include "oobleck/util/timer.hpp"
#include "oobleck/run/case_settings.hpp"

namespace oobleck {

namespace {
// The problem's counters: where the time went (the force balance's and the Newton system's
// cost counters) and the exact events' unsettled re-checks.
IntegratorStats problem_counters(const Suspension& p) {
  IntegratorStats s;
  s.unsettled_slips = p.unsettled_slips();
  const CostBreakdown& b = p.force_balance().costs();
  const CostBreakdown& n = p.newton_costs();
  s.assembly_seconds = b.assembly;
  s.factorization_seconds = b.factorization;
  s.solve_seconds = b.solves;
  s.factorizations = b.factorizations;
  s.pcg_iterations = b.iterative_iterations;
  s.newton_setup_seconds = n.assembly;
  s.newton_factorization_seconds = n.factorization;
  s.newton_solve_seconds = n.solves;
  s.newton_factorizations = n.factorizations;
  s.gmres_iterations = n.iterative_iterations;
  return s;
}

// Velocities and stress shares of the last observation (record_snapshot's), per particle.
void record_particle_motion(const Suspension& problem, Snapshot& s) {
  const Eigen::VectorXd& u = problem.last_velocities();  // (U_i − U∞, Ω_i − Ω∞) per particle
  const double shear_rate = problem.last_shear_rate();
  const std::size_t n = problem.particle_count();
  for (std::size_t i = 0; i < n; ++i) {
    s.velocities.emplace_back(u.segment<3>(static_cast<Eigen::Index>(6 * i)));
    s.angular_velocities.emplace_back(u.segment<3>(static_cast<Eigen::Index>(6 * i + 3)));
  }
  const double to_eta0_rate = 1.0 / (solvent_viscosity * shear_rate);  // as rheology() normalizes
  for (const Mat3& m : particle_stresses(problem.force_balance(), u, shear_rate))
    s.particle_stress.push_back(m * to_eta0_rate);
}

}  // namespace

namespace fs = std::filesystem;

namespace {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Strain of the k-th event of period Δ after t0 (integer k: no drift).
double event_strain(double t0, double interval, long k) { return t0 + static_cast<double>(k) * interval; }

// Where the run's independent variable started: its strain (rate control), time 0 (stress control).
double start_variable(const RunRecord& r) {
  return r.parameters.flow.control == FlowControl::stress ? 0.0 : r.start_strain;
}

// Where the independent variable ends: run.strain or run.time, the first reached (rate control,
// where t is the strain); run.time under stress control (run.strain is checked at the rows).
double end_variable(const RunRecord& r) {
  const double t0 = start_variable(r), time = r.parameters.run.time;
  if (r.parameters.flow.control == FlowControl::stress) return t0 + time;
  return std::isfinite(time) ? std::min(r.end_strain, t0 + time) : r.end_strain;
}

// Stress control: jammed if the strain moved less than jam_rate × the window over the last
// jam_window of time (docs/numerics.md), judged on the rows; the reason, or empty.
std::string jammed_reason(const RunRecord& r, double now) {
  const RunParameters& run = r.parameters.run;
  const TimeSeries& ts = r.series;
  if (r.parameters.flow.control != FlowControl::stress || !(run.jam_rate > 0) || ts.rows() < 2) return {};
  const std::vector<double>& time = ts.column("time");
  const std::vector<double>& strain = ts.column("strain");
  const double to_t = r.parameters.flow.reference_rate();  // the column is t / σ̃
  const double tol = 1e-9 * run.jam_window;
  for (std::size_t k = ts.rows() - 1; k-- > 0;) {
    const double window = now - time[k] * to_t;
    if (window < run.jam_window - tol) continue;
    const double moved = std::abs(strain.back() - strain[k]);
    if (moved >= run.jam_rate * window) return {};
    return fmt::format("jammed: the strain moved {:.3g} over the last {:.4g} of time (criterion: below run.jam_rate "
                       "{:.3g} x the window); shear rate {:.3g}", moved, window, run.jam_rate,
                       ts.column("shear_rate").back());
  }
  return {};
}

// Stress control ends at the first row past run.strain ("strain") or jammed (why), else "".
std::string stress_stop_reason(const RunRecord& r, double now) {
  const double done = r.series.column("strain").back() - r.start_strain;
  if (done >= r.parameters.run.strain * (1 - 1e-12)) return "strain";
  return jammed_reason(r, now);
}

// Where the run is, for diagnoses: its strain (and time, under stress control).
std::string run_point(const Suspension& problem, const Integrator& integrator, bool stress) {
  const double t = integrator.time();
  return stress ? fmt::format("time {:.6g}, strain {:.6g}", t, problem.strain_of(t, integrator.state().data()))
                : fmt::format("strain {:.6g}", t);
}

// The integrator at the run's first state: a recoverable failure there (the DAE's consistent
// velocities, non-finite at shear_rate 5e-324) has no smaller step to cure it.
std::unique_ptr<Integrator> integrator_at_start(const IntegratorParameters& p, OdeProblem& problem, double t0) {
  try {
    return make_integrator(p, problem, t0);
  } catch (const RecoverableFailure& e) {
    throw SolverError(fmt::format("at the initial state (strain {:.6g}): {}", t0, e.what()));
  }
}

}  // namespace

Configuration initial_configuration(const CaseParameters& p) {
  if (!p.system.configuration.empty()) {
    Configuration c = read_configuration(p.system.configuration);
    check_configuration_fits(p, c, "system.configuration = " + p.system.configuration.string());
    return c;
  }
  check_generated_box_fits(p);
  PackingOptions o;
  o.n = p.system.n;
  o.phi = p.system.phi;
  o.size_ratio = p.system.size_ratio;
  o.seed = p.system.seed;
  o.box = parse_box_shape(p.system.box);
  o.min_gap = 1e-3;  // a margin so the first lubrication forces are not at the cut-off
  o.time_limit_seconds = 120;
  try {
    return generate_packing(o);
  } catch (const std::invalid_argument& e) {
    throw InputError(p.case_file, 0, fmt::format("[system] cannot generate a packing: {}", e.what()));
  }
}

Simulation::Simulation(const CaseParameters& p, const SimulationOptions& o) : options_(o) {
  record_.parameters = p;
  record_.case_toml = to_toml(p);
  record_.initial = initial_configuration(p);
  record_.start_strain = record_.initial.strain;
  record_.end_strain = record_.start_strain + p.run.strain;
  problem_ = std::make_unique<Suspension>(record_.initial, settings_from_case(p));
  integrator_ = integrator_at_start(p.integrator, *problem_, problem_->initial_variable());
  record_.provenance = Provenance{build_info(), {}};
  setup_series();
}

std::unique_ptr<Simulation> Simulation::resume(const fs::path& run_file, std::optional<double> strain,
                                               SimulationOptions o, const std::vector<std::string>& overrides,
                                               std::optional<double> time) {
  std::unique_ptr<Simulation> s(new Simulation());
  s->options_ = o;
  s->options_.run_file = run_file;
  s->record_ = read_run_file(run_file);
  RunRecord& r = s->record_;
  if (!r.checkpoint) throw InputError(run_file, 0, "the run has no checkpoint to restart from");
  // The stored case names its original configuration; the run file holds it too.
  std::vector<std::string> sets = overrides;
  sets.push_back(path_override("system.configuration", fs::absolute(run_file), "the run file"));
  r.parameters = parse_case(r.case_toml, run_file, sets);
  if (!overrides.empty()) r.case_toml = to_toml(r.parameters);
  if (strain) {
    if (!(*strain > r.checkpoint->strain - r.start_strain))
      throw InputError(fmt::format("--strain {} must exceed the strain already done ({})", *strain,
                                   r.checkpoint->strain - r.start_strain));
    if (!std::isfinite(*strain))  // inf ran forever, and its case (run.strain = inf) does not read back
      throw InputError(fmt::format("--strain {} is not finite (accepted: a finite strain above {}, the strain done)",
                                   *strain, r.checkpoint->strain - r.start_strain));
    r.parameters.run.strain = *strain;
    r.end_strain = r.start_strain + *strain;
  }
  if (time) {
    const double done = r.checkpoint->time - start_variable(r);
    if (!(*time > done) || !std::isfinite(*time))
      throw InputError(fmt::format("--time {} must be finite and exceed the time already done ({}, units 1/rate)",
                                   *time, done));
    r.parameters.run.time = *time;
    r.case_toml = to_toml(r.parameters);
  }
  check_checkpoint_events(run_file, r, r.parameters.run);
  const Checkpoint& c = *r.checkpoint;
  check_configuration_fits(r.parameters, c.configuration, "the checkpoint's configuration");
  r.series.truncate(c.rows);
  r.snapshots.resize(std::min(r.snapshots.size(), c.snapshots));
  s->problem_ = std::make_unique<Suspension>(c.configuration, settings_from_case(r.parameters), c.history, c.time);
  // The held modes go on: exact events' of every touching pair, step-through's stick/slip
  // (a file from before these has none: the geometry then decides, touching pairs stay in contact).
  if (!c.modes.empty()) s->problem_->set_modes(c.modes);
  s->integrator_ = integrator_at_start(r.parameters.integrator, *s->problem_, s->problem_->initial_variable());
  s->base_stats_ = c.stats;
  s->saved_checkpoint_ = c.strain;  // what the file on disk holds until the first save
  s->next_output_ = c.next_output;
  s->next_snapshot_ = c.next_snapshot;
  s->next_checkpoint_ = c.next_checkpoint;
  s->record_.status = "running";
  s->record_.diagnosis.clear();
  // A file from before provenance: its history starts with this segment.
  if (!s->record_.provenance) s->record_.provenance = Provenance{build_info(), {}};
  s->setup_series();
  return s;
}

void Simulation::setup_series() {
  for (const OutputQuantity& q : kOutputQuantities) record_.series.add_column(q);
}

void Simulation::record_row(double t) {
  const std::vector<double>& y = integrator_->state();
  const Observation o = problem_->observe(t, y.data());
  const ContactClusters clusters = observed_clusters(*problem_);
  const IntegratorStats st = current_stats();
  const QuantitySample sample{o, problem_->settings().reference_rate, clusters, st, integrator_->last_step()};
  std::map<std::string, double> row;
  for (const OutputQuantity& q : kOutputQuantities) row[std::string(q.name)] = q.value(sample);
  // A blown-up state is not kept as a row: the series ends with the last valid one.
  if (o.counts.max_overlap > options_.overlap_limit)
    throw SolverError(fmt::format("overlap {:.3g} of the mean radius exceeds the limit {} (k_n too small for this rate?)",
                                  o.counts.max_overlap, options_.overlap_limit));
  // Under stress control γ̇ may be 0 (η_r infinite: a jammed instant) or negative (a recoil,
  // η_r < 0): the stress, not η_r, is then the observable, and it must be finite.
  const bool rate_free = problem_->settings().control == FlowControl::stress && !(o.shear_rate > 0);
  if (rate_free ? !std::isfinite(o.rheology.viscosity * o.shear_rate) : !std::isfinite(o.rheology.viscosity))
    throw SolverError("the viscosity is not finite");
  // The solvent alone dissipates η_r = 1 and every particle term adds to it (model.md): below 1
  // the step injected energy, the signature of an unstable explicit step.
  if (!rate_free && o.rheology.viscosity < 1) {
    const ContactRelaxation stiffest = problem_->stiffest_contact();
    throw SolverError(fmt::format(
        "unstable at strain {:.9g}: the viscosity {:.4g} is below the solvent's 1 (negative dissipation); the last "
        "step {:.3g} against the stiffest contact's relaxation time {:.3g} ({}): explicit steps are stable below 2x it",
        o.strain, o.rheology.viscosity, integrator_->last_step(), stiffest.time,
        stiffest.contact.empty() ? "none touching" : stiffest.contact));
  }
  record_.series.append(row);
}

void Simulation::record_snapshot(double t) {
  const std::vector<double>& y = integrator_->state();
  problem_->observe(t, y.data());
  Snapshot s;
  s.strain = problem_->strain_of(t, y.data());
  s.time = problem_->elapsed_time(t, y.data());
  s.configuration = problem_->configuration(t, y.data());
  const double to_case_force = problem_->settings().reference_rate;  // F_h = Γ̇_ref F_R*
  const auto& terms = problem_->force_balance().terms();
  const auto& pairs = problem_->force_balance().pairs();
  const auto& stretch = problem_->force_balance().stretches();
  for (std::size_t k = 0; k < terms.size(); ++k)
    if (terms[k].touching)
      s.contacts.push_back({pairs[k].i, pairs[k].j, terms[k].contact.normal_force * to_case_force,
                            terms[k].contact.tangential_force * to_case_force, stretch[k], terms[k].contact.sliding});
  record_particle_motion(*problem_, s);
  record_.snapshots.push_back(std::move(s));
}

void Simulation::record_checkpoint(double t, long next_output, long next_snapshot, long next_checkpoint) {
  // Re-initialize here in this run too, so a resumed run repeats it exactly.
  integrator_->restart();
  Checkpoint c = checkpoint_here(t);
  c.next_output = next_output;
  c.next_snapshot = next_snapshot;
  c.next_checkpoint = next_checkpoint;
  record_.checkpoint = c;
}

Checkpoint Simulation::checkpoint_here(double t) const {
  const std::vector<double>& y = integrator_->state();
  Checkpoint c;
  c.strain = problem_->strain_of(t, y.data());
  c.time = problem_->internal_time(t, y.data());  // exact: the independent variable (resumes start there)
  c.configuration = problem_->configuration(t, y.data());
  c.history = problem_->contact_history(y.data());
  c.modes = problem_->modes_by_id();
  c.stats = current_stats();
  c.rows = record_.series.rows();
  c.snapshots = record_.snapshots.size();
  c.next_output = next_output_;
  c.next_snapshot = next_snapshot_;
  c.next_checkpoint = next_checkpoint_;
  return c;
}

bool Simulation::checkpoint_at_step_allowed(double t) const {
  const RunParameters& rp = record_.parameters.run;
  // t and the events: the strain (rate control) or the time (stress control), as the run loop's.
  const double t0 = start_variable(record_), tol = 1e-9 * std::max(rp.output_interval, 1e-6);
  const double next_event = std::min({event_strain(t0, rp.output_interval, next_output_),
                                      event_strain(t0, rp.snapshot_interval, next_snapshot_),
                                      event_strain(t0, rp.checkpoint_interval, next_checkpoint_), end_variable(record_)});
  // Within the loop's tolerance of an event the resumed run would take that event as reached.
  const bool past_saved = !record_.checkpoint || t > record_.checkpoint->time + tol;
  return past_saved && t < next_event - tol;
}

double Simulation::wall_seconds() const { return options_.wall_clock ? options_.wall_clock() : now_seconds(); }

bool Simulation::wall_checkpoint_due() const {
  const std::optional<double>& every = record_.parameters.run.checkpoint_wall;
  // A step since the last one: else a due checkpoint that is not taken (at the run's start) is due again before
  // the integrator steps, and the run never leaves strain 0.
  return every && integrator_->time() > last_wall_checkpoint_at_ && wall_seconds() - last_checkpoint_wall_ >= *every;
}

// The state reached between two events is checkpointed without re-initializing the integrator
// (CheckpointDue leaves it as it was), so the run's own series does not depend on wall time.
void Simulation::advance_between_events(double target) {
  for (;;) {
    try {
      integrator_->advance(target);
      return;
    } catch (const CheckpointDue&) {
      const double t = integrator_->time();
      last_wall_checkpoint_at_ = t;
      if (checkpoint_at_step_allowed(t)) {
        record_.checkpoint = checkpoint_here(t);
        save();
      }
      last_checkpoint_wall_ = wall_seconds();  // after the write: checkpoint_wall of stepping between two
    }
  }
}

void Simulation::note_segment_progress() {
  if (!record_.provenance || record_.provenance->segments.empty()) return;
  record_.provenance->build = build_info();
  RunSegment& s = record_.provenance->segments.back();
  const double strain = problem_->strain_of(integrator_->time(), integrator_->state().data());
  s.end_strain = std::max(s.start_strain, strain - record_.start_strain);
  s.wall_seconds = now_seconds() - wall_start_;
  s.status = record_.status;
  s.ended = record_.status == "running" ? std::string() : utc_timestamp();
}

IntegratorStats Simulation::current_stats() const {
  IntegratorStats s = base_stats_;
  s += integrator_->stats();
  s += problem_counters(*problem_);
  return s;
}

void Simulation::save() {
  record_.stats = current_stats();
  note_segment_progress();
  if (!options_.write_file) return;
  if (!writer_) writer_ = std::make_unique<RunFileWriter>(options_.run_file);
  writer_->save(record_);
  saved_checkpoint_ = record_.checkpoint ? std::optional<double>(record_.checkpoint->strain) : std::nullopt;
}

void Simulation::progress(double t, bool final) {
  if (!options_.progress) return;
  const double now = now_seconds();
  const bool tty = isatty(STDERR_FILENO);
  if (!final && now - last_progress_ < (tty ? 0.2 : 5.0)) return;
  last_progress_ = now;
  const double elapsed = now - wall_start_;
  const auto& ts = record_.series;
  const double eta_r = ts.rows() ? ts.column("viscosity").back() : std::nan("");
  const double z = ts.rows() ? ts.column("contacts_per_particle").back() : std::nan("");
  std::string head;
  double eta_seconds = 0;
  if (record_.parameters.flow.control == FlowControl::stress) {  // t is time; the strain is the state's
    const double t_end = end_variable(record_), strain = problem_->strain_of(t, integrator_->state().data());
    eta_seconds = remaining_wall_seconds(segment_start_strain_, t, t_end, elapsed);  // the nearer limit
    const double by_strain = remaining_wall_seconds(segment_start_shear_, strain, record_.end_strain, elapsed);
    if (by_strain > 0) eta_seconds = std::min(eta_seconds, by_strain);
    head = fmt::format("time {:.4g}/{:.4g}  strain {:.4f}/{:.4f}  rate {:.3g}", t, t_end, strain - record_.start_strain,
                       record_.end_strain - record_.start_strain, problem_->last_shear_rate());
  } else {
    const double done = t - record_.start_strain, total = record_.end_strain - record_.start_strain;
    const double fraction = total > 0 ? done / total : 1;
    eta_seconds = remaining_wall_seconds(segment_start_strain_, t, record_.end_strain, elapsed);
    head = fmt::format("strain {:.4f}/{:.4f} ({:5.1f}%)", done, total, 100 * fraction);
  }
  const std::string line = fmt::format("{}  eta_r {:.4g}  Z {:.2f}  step {:.2e}  elapsed {:.0f}s  ETA {:.0f}s", head,
                                       eta_r, z, integrator_->last_step(), elapsed, eta_seconds);
  if (tty)
    std::fprintf(stderr, "\r%s\033[K%s", line.c_str(), final ? "\n" : "");
  else
    std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
}

int Simulation::run() {
  try {
    return advance_recording_failures();
  } catch (const hdf5::Error& e) {
    // Disk full, a size limit, an I/O error: nothing more can be saved; the file on disk is the
    // last one written whole (write_run_file replaces it all or nothing).
    const std::string file = options_.run_file.string();
    const std::string kept =
        saved_checkpoint_ ? fmt::format("{} keeps the checkpoint at strain {:.6g}: `oobleck restart {}` continues from "
                                        "it once there is room",
                                        file, *saved_checkpoint_ - record_.start_strain, file)
                          : fmt::format("nothing was written to {}", file);
    throw std::runtime_error(fmt::format("cannot save the run: {}; {}", e.description(), kept));
  }
}

double remaining_wall_seconds(double segment_start, double strain, double end_strain, double segment_seconds) {
  const double done = strain - segment_start;
  return done > 0 ? segment_seconds * std::max(0.0, end_strain - strain) / done : 0;
}

namespace {
// The between-steps poll (util/interrupt.hpp) for one scope: removed on the way out.
struct StepPollScope {
  explicit StepPollScope(std::function<bool()> poll) { set_step_poll(std::move(poll)); }
  ~StepPollScope() { set_step_poll({}); }
};
}  // namespace

// Where this run or restart begins: the ETA's origin, the wall-clock checkpoints' and a
// provenance segment.
void Simulation::start_segment() {
  wall_start_ = now_seconds();
  segment_start_strain_ = integrator_->time();
  segment_start_shear_ = problem_->strain_of(integrator_->time(), integrator_->state().data());
  last_checkpoint_wall_ = wall_seconds();
  last_wall_checkpoint_at_ = integrator_->time();
  if (record_.provenance) record_.provenance->segments.push_back(begin_segment(segment_start_shear_ - record_.start_strain));
}

int Simulation::advance_to_end() {
  start_segment();
  // Between steps: the tests' hook, then whether a wall-clock checkpoint is due.
  const StepPollScope poll([this] {
    if (options_.between_steps) options_.between_steps();
    return wall_checkpoint_due();
  });
  const RunParameters& rp = record_.parameters.run;
  // t: the strain (rate control) or the time in units 1/σ̃ (stress control, rows every
  // output_interval of time: γ̇ may vanish).
  const double t0 = start_variable(record_), t_end = end_variable(record_);
  const bool stress = record_.parameters.flow.control == FlowControl::stress;
  const double tol = 1e-9 * std::max(rp.output_interval, 1e-6);
  const auto where = [&] { return run_point(*problem_, *integrator_, stress); };
  std::string stop;  // stress control: "strain" (run.strain reached) or why it is jammed
  try {
    if (record_.series.rows() == 0 && next_output_ == 0) {
      record_row(t0);
      record_snapshot(t0);
      next_output_ = next_snapshot_ = next_checkpoint_ = 1;
      record_checkpoint(t0, next_output_, next_snapshot_, next_checkpoint_);
      save();
    }
    for (;;) {
      const double t = integrator_->time();
      if (t >= t_end - tol || !stop.empty()) break;
      const double to = event_strain(t0, rp.output_interval, next_output_);
      const double ts = event_strain(t0, rp.snapshot_interval, next_snapshot_);
      const double tc = event_strain(t0, rp.checkpoint_interval, next_checkpoint_);
      double target = std::min({to, ts, tc, t_end});
      advance_between_events(target);
      const double now = integrator_->time();
      bool at_end = std::abs(now - t_end) <= tol;
      if (std::abs(now - to) <= tol || at_end) {
        record_row(now);
        while (event_strain(t0, rp.output_interval, next_output_) <= now + tol) ++next_output_;
        if (stress) stop = stress_stop_reason(record_, now);
        at_end = at_end || !stop.empty();
      }
      if (std::abs(now - ts) <= tol || at_end) {
        record_snapshot(now);
        while (event_strain(t0, rp.snapshot_interval, next_snapshot_) <= now + tol) ++next_snapshot_;
      }
      if (std::abs(now - tc) <= tol || at_end) {
        while (event_strain(t0, rp.checkpoint_interval, next_checkpoint_) <= now + tol) ++next_checkpoint_;
        record_checkpoint(now, next_output_, next_snapshot_, next_checkpoint_);
        save();
        last_checkpoint_wall_ = wall_seconds();
      }
      progress(now, false);
    }
    record_.status = stop.empty() || stop == "strain" ? "finished" : "jammed";
    if (record_.status == "jammed") record_.diagnosis = stop;
    save();
    progress(integrator_->time(), true);
    return 0;
  } catch (const Interrupted&) {
    record_.status = "interrupted";
    // The last complete step (the integrator's state between two steps), unless an event is there.
    if (checkpoint_at_step_allowed(integrator_->time())) record_.checkpoint = checkpoint_here(integrator_->time());
    record_.diagnosis = fmt::format("interrupted at {}; restart resumes from the checkpoint at strain {:.6g}", where(),
                                    record_.checkpoint ? record_.checkpoint->strain : record_.start_strain);
    save();
    if (options_.progress) std::fprintf(stderr, "\n%s\n", record_.diagnosis.c_str());
    return 130;
  } catch (const SolverError& e) {
    return record_failure(e.what());
  } catch (const RecoverableFailure& e) {  // escaped a step (an observer's evaluation): no smaller step to try
    return record_failure(e.what());
  }
}

int Simulation::record_failure(const std::string& what, bool announce) {
  const IntegratorStats st = integrator_->stats();
  const bool stress = record_.parameters.flow.control == FlowControl::stress;
  record_.status = "failed";
  record_.diagnosis = fmt::format("{} ({}; steps {}, rhs {}, error-test fails {}, nonlinear fails {})", what,
                                  run_point(*problem_, *integrator_, stress), st.steps, st.rhs_evals,
                                  st.error_test_fails, st.nonlinear_fails);
  save();
  // Also under --quiet: it hides the progress line, never why the run stopped (exit 3).
  if (announce) std::fprintf(stderr, "%soobleck: solver failure: %s\n", options_.progress ? "\n" : "", record_.diagnosis.c_str());
  return 3;
}

// Any other exception once the run has begun (UMFPACK's numeric failure left the file `running`).
int Simulation::advance_recording_failures() {
  try {
    return advance_to_end();
  } catch (const hdf5::Error&) {
    throw;  // the file itself cannot be written: run() says which checkpoint is kept
  } catch (const InputError& e) {
    record_failure(e.what(), false);  // the file says why it stopped; main prints it, exit 2 stays
    throw;
  } catch (const std::exception& e) {
    return record_failure(e.what());
  }
}

}  // namespace oobleck
