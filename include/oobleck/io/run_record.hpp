// Everything a run produces, in memory, and its self-describing HDF5 file (run.h5):
// parameters, time series with units and descriptions, the exact-restart checkpoint,
// counters, and links to its snapshots, each in its own file (run_snapshots/<k>.h5).
// Every file is replaced atomically (temporary + rename). Not the simulation loop.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "oobleck/io/output_quantities.hpp"
#include "oobleck/contacts/contact_law.hpp"
#include "oobleck/geometry/configuration.hpp"
#include "oobleck/geometry/pair_list.hpp"
#include "oobleck/integrators/integrator.hpp"
#include "oobleck/io/case_file.hpp"
#include "oobleck/io/provenance.hpp"
#include "oobleck/io/steady_summary.hpp"
#include "oobleck/state/contact_history.hpp"

namespace oobleck {

// Named columns of equal length, each with units and a description (from the quantity table
// when a run records them, from the file when one is read). Lookups take a QuantityName: a
// literal that names no output quantity does not compile.
class TimeSeries {
 public:
  // Adds an empty column (NaN for the rows already there); an existing name is kept as it is.
  void add_column(const std::string& name, const std::string& units, const std::string& description = "");
  void add_column(const OutputQuantity& q);
  // Throws std::invalid_argument if the row lacks a column or has one the series does not.
  void append(const std::map<std::string, double>& row);
  std::size_t rows() const { return rows_; }
  void truncate(std::size_t rows);
  const std::vector<std::string>& names() const { return names_; }  // in the order added
  // Throws std::out_of_range (naming the column) if the series lacks it.
  const std::vector<double>& column(QuantityName name) const;
  bool has(QuantityName name) const { return columns_.count(name.str()) > 0; }
  // By the name a file gives (any name, also one this version does not know).
  const std::vector<double>& stored_column(const std::string& name) const;
  const std::string& units(const std::string& name) const { return units_.at(name); }
  const std::string& description(const std::string& name) const { return descriptions_.at(name); }

 private:
  std::vector<std::string> names_;
  std::map<std::string, std::vector<double>> columns_;
  std::map<std::string, std::string> units_, descriptions_;
  std::size_t rows_ = 0;
};

struct ContactRecord {
  int i, j;
  double normal_force;       // spring, case force units F_R*
  Vec3 tangential_force;     // on i, F_R*
  Vec3 stretch;              // tangential stretch, a1
  bool sliding;
};

struct Snapshot {
  double strain = 0, time = 0;
  Configuration configuration;  // wrapped
  std::vector<ContactRecord> contacts;
  // Per particle; empty when read from files written before they were recorded (0 or n entries).
  // Velocities and angular velocities relative to the imposed flow U∞ = γ̇ z x̂ and Ω∞ = (γ̇/2) ŷ,
  // in a1 γ̇_ref and γ̇_ref; the particle's share of the particle stress over η0 γ̇ (the sums of
  // the xz entries over all particles are η_r − 1, the solvent's 1 being no particle's).
  std::vector<Vec3> velocities, angular_velocities;
  std::vector<Mat3> particle_stress;
};

// The complete state at a restart point (the integrator re-initializes there in the
// original run too, so a resumed run repeats it bit for bit).
struct Checkpoint {
  double strain = 0, time = 0;
  Configuration configuration;  // reference positions, wrapped at `strain`
  ContactHistory history;  // the contact law's H values per touching pair, by pair id
  std::vector<std::pair<PairId, ContactMode>> modes;  // exact events only
  IntegratorStats stats;
  std::size_t rows = 0, snapshots = 0;
  long next_output = 0, next_snapshot = 0, next_checkpoint = 0;  // indices k of t0 + kΔ
};

// A random nonzero 64-bit id for a new run.
std::uint64_t new_run_id();

struct RunRecord {
  CaseParameters parameters;
  std::string case_toml;  // the resolved case, re-read on restart
  double start_strain = 0, end_strain = 0;
  Configuration initial;
  TimeSeries series;
  std::vector<Snapshot> snapshots;
  std::optional<Checkpoint> checkpoint;
  IntegratorStats stats;
  std::string status = "running";  // running | finished | interrupted | failed
  std::string diagnosis;           // what failed, where
  std::string version = OOBLECK_VERSION;
  std::uint64_t run_id = new_run_id();  // ties the snapshot files to their run file
  std::optional<Provenance> provenance;  // /provenance; absent in files of older versions
  SteadyWindow summary_window;  // every save writes /summary over it (a file read keeps its own)
  std::optional<SteadySummary> summary;  // /summary as read; absent in files of older versions
};

// The folder beside a run file that holds its snapshot files (run.h5 → run_snapshots/).
std::filesystem::path snapshot_folder(const std::filesystem::path& run_file);
// Throws InputError naming the folder when it exists but is a symbolic link or not a folder:
// snapshot files are written, deleted and read only in the run's own folder (a link to another
// run's would overwrite its files and then delete them as unlinked).
void require_own_snapshot_folder(const std::filesystem::path& run_file);

// Saves a run as it grows, with the steady summary of its series (/summary) at every save. Each snapshot is written once to its own file (all or nothing,
// before the run file links it); every save rewrites only run.h5 (parameters, series,
// checkpoint, links), so a save needs free space for that and its new snapshots, not for the
// whole run. The first save also removes snapshot files no run file links any more.
class RunFileWriter {
 public:
  explicit RunFileWriter(std::filesystem::path file) : file_(std::move(file)) {}
  void save(const RunRecord& record);

 private:
  std::filesystem::path file_;
  std::size_t snapshots_on_disk_ = 0;  // snapshots 0..k−1 written by this writer
  bool swept_ = false;
};

// All of a record at once (a RunFileWriter's first save).
void write_run_file(const std::filesystem::path& file, const RunRecord& record);
// Throws InputError naming the dataset when the file disagrees with itself (a length, range,
// cross-reference or non-finite value); older files (variable-length strings, no checksums) read.
RunRecord read_run_file(const std::filesystem::path& file);

// Throws InputError unless the checkpoint's next event indices k (of t0 + kΔ) are the events
// just after its strain for these intervals: from far-off ones a restart loops or skips events.
void check_checkpoint_events(const std::filesystem::path& file, const RunRecord& record, const RunParameters& run);

}  // namespace oobleck
