// A run from start to finish: builds the suspension and integrator from a case, steps
// from row to row, records time series, snapshots and checkpoints, reports progress, and
// turns failures and signals into a readable run file and an exit code.
// Not the command line (cli/commands.hpp) nor the file layout (io/run_record.hpp).
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "oobleck/io/run_record.hpp"
#include "oobleck/integrators/integrator.hpp"
#include "oobleck/problem/suspension.hpp"

namespace oobleck {

struct SimulationOptions {
  std::filesystem::path run_file;  // where run.h5 goes
  bool progress = true;            // progress line on stderr
  bool write_file = true;
  double overlap_limit = 0.5;      // max_overlap (h/ā) beyond this is a solver failure
  // Seconds on a monotonic clock, for run.checkpoint_wall; tests inject their own (empty: steady clock).
  std::function<double()> wall_clock;
  // Called between two integrator steps; tests raise the interrupt from it after K steps.
  std::function<void()> between_steps;
};

// The progress line's ETA: the strain left at the pace of this segment (a run, or one restart
// of it), i.e. the strain done since segment_start over its wall seconds; 0 before any strain.
double remaining_wall_seconds(double segment_start, double strain, double end_strain, double segment_seconds);

// The initial configuration of a case: its file, or a generated packing.
Configuration initial_configuration(const CaseParameters& p);

class Simulation {
 public:
  // A new run of the case.
  Simulation(const CaseParameters& p, const SimulationOptions& o);
  // Continue the run stored in run_file from its checkpoint; `strain` extends the total, `time`
  // sets run.time (units 1/rate). `overrides` change case keys for the continuation (then it is
  // no longer bit-identical).
  static std::unique_ptr<Simulation> resume(const std::filesystem::path& run_file, std::optional<double> strain,
                                            SimulationOptions o, const std::vector<std::string>& overrides = {},
                                            std::optional<double> time = std::nullopt);

  // Runs to the end (run.strain or run.time, the first reached; stress control: or jammed,
  // status "jammed"). Returns the exit code: 0 done or jammed, 3 solver failure, 130 signal.
  // On a signal the run file gets a checkpoint at the last complete step (a restart goes on
  // from there, to ~rtol of the uninterrupted series); run.checkpoint_wall adds one such
  // checkpoint every that many wall seconds without changing the run's own series.
  // A run file that cannot be written (disk full) throws std::runtime_error saying which
  // checkpoint the file on disk still holds (the command line: exit 3).
  int run();

  const RunRecord& record() const { return record_; }
  Suspension& suspension() { return *problem_; }
  Integrator& integrator() { return *integrator_; }
  nlohmann::json summary() const;

 private:
  Simulation() = default;
  void setup_series();
  void record_row(double t);
  void record_snapshot(double t);
  void record_checkpoint(double t, long next_output, long next_snapshot, long next_checkpoint);
  Checkpoint checkpoint_here(double t) const;  // the state reached, with the event counters as they are
  bool checkpoint_at_step_allowed(double t) const;  // not at or just before the next event (the events checkpoint there)
  void advance_between_events(double target);  // integrator_->advance, writing the wall-clock checkpoints due
  bool wall_checkpoint_due() const;
  double wall_seconds() const;
  void note_segment_progress();  // this segment's end strain, wall time and status in the provenance
  void start_segment();
  int advance_to_end();  // run() without the handling of a failed save or of unexpected exceptions
  int advance_recording_failures();  // advance_to_end, recording any exception but a failed save
  // Status failed, the diagnosis, saved, and (announce) printed on stderr: exit code 3.
  int record_failure(const std::string& what, bool announce = true);
  void save();
  IntegratorStats current_stats() const;
  void progress(double t, bool final);

  RunRecord record_;
  SimulationOptions options_;
  std::unique_ptr<Suspension> problem_;
  std::unique_ptr<Integrator> integrator_;
  IntegratorStats base_stats_;  // counters from before a resume
  double wall_start_ = 0, last_progress_ = -1e9;
  double last_checkpoint_wall_ = 0;  // wall_seconds() at the last checkpoint written (run.checkpoint_wall)
  double last_wall_checkpoint_at_ = 0;  // integrator time of the last wall checkpoint (or one not taken there)
  double segment_start_strain_ = 0;  // t where this run or restart began stepping (the ETA's origin)
  double segment_start_shear_ = 0;   // its strain (stress control, where t is time)
  long next_output_ = 0, next_snapshot_ = 0, next_checkpoint_ = 0;
  std::optional<double> saved_checkpoint_;  // strain of the checkpoint in the run file on disk
  std::unique_ptr<RunFileWriter> writer_;   // knows which snapshot files are on disk
};

// The summary quantities of kOutputQuantities (η_r and its components, N1, N2, Π, contacts,
// overlaps, ...) of the last row and their means over the last half, n, φ, strain and the
// counters of kIntegratorCounters (interface.md's --json object).
nlohmann::json run_summary(const RunRecord& r);
// The same quantities for one observation (oobleck evaluate), with the stress tensor.
nlohmann::json observation_summary(const Observation& o, double reference_rate, FlowControl control,
                                   const ContactClusters& clusters);

}  // namespace oobleck
