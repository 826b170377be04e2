// Parameter sweeps: a grid file (TOML: a base case, lists of values for dotted case keys,
// rules and named variants) expanded into one run per combination, run by K local worker
// processes (finished runs skipped, interrupted ones resumed, failures recorded) or by the
// tasks of a Slurm job array, and collected into one CSV table of steady means with
// block-average error bars.
// Not the simulation (run/simulation.hpp) nor the figures (analysis/); the studies reuse it.
#pragma once

#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "oobleck/io/run_record.hpp"
#include "oobleck/io/case_file.hpp"
#include "oobleck/io/steady_summary.hpp"

namespace oobleck {

// ---- steady statistics ----------------------------------------------------------------------

// steady_mean, drift_sigmas and the flag thresholds: io/steady_summary.hpp (the one implementation).

// The time-series columns every sweep row reports as mean ± error: the summary quantities of
// kOutputQuantities (io/output_quantities.hpp), in table order.
const std::vector<std::string>& steady_columns();

// Steady statistics of one run file: its steady_summary over this window (the numbers of its
// /summary, bit for bit, when the window is the file's), arranged for sweep.csv and `info`.
struct RunStatistics {
  std::string status, diagnosis;
  std::size_t n = 0, rows = 0;
  double phi = 0, strain_done = 0, from_strain = 0;  // strain since the run's start
  std::map<std::string, SteadyMean> means;           // by time-series column (steady_columns())
  double max_overlap_peak = std::numeric_limits<double>::quiet_NaN();  // over the steady part
  double viscosity_drift_sigmas = std::numeric_limits<double>::quiet_NaN();  // drift_sigmas of η_r
  // "drift", "overlap" (both over the averaged window), "unsettled" (exact events: stats.unsettled_slips
  // > 0 over the whole run), joined by ';', or ""
  // (kDriftFlagSigmas, kOverlapFlagFraction)
  std::string flags;
  IntegratorStats stats;
};
RunStatistics run_statistics(const RunRecord& record, double skip_fraction = 0.5, int blocks = 8);

// Throws InputError naming --skip-fraction or --blocks and the accepted range unless
// 0 ≤ skip_fraction < 1 and 2 ≤ blocks ≤ kMaxBlocks (NaN refused): 1 or more drops every row,
// and fewer than 2 blocks give no error bar. What sweep and every study check first.
inline constexpr int kMaxBlocks = 1000000;
void check_steady_options(double skip_fraction, int blocks);

// ---- CSV tables -----------------------------------------------------------------------------

// Rows of named cells; columns in first-seen order. Numbers are written in their shortest exact
// form (Python's repr of a float reads them back equal), NaN as an empty cell.
class CsvTable {
 public:
  void add_row() { rows_.emplace_back(); }
  void set(const std::string& column, const std::string& text);
  void set(const std::string& column, double value);
  void set(const std::string& column, const SteadyMean& value);  // column and column_err
  std::size_t rows() const { return rows_.size(); }
  const std::vector<std::string>& columns() const { return columns_; }
  std::string cell(std::size_t row, const std::string& column) const;
  void write(const std::filesystem::path& file) const;

 private:
  std::vector<std::string> columns_;
  std::vector<std::map<std::string, std::string>> rows_;
};

// ---- grid files -----------------------------------------------------------------------------

// A test on a case key: any of `values` (TOML value text; numbers compare with relative
// tolerance 1e-9), or a range min ≤ value ≤ max.
struct GridCondition {
  std::string key;
  std::vector<std::string> values;
  std::optional<double> min, max;
};

struct GridRule {  // `set` applies where every condition holds
  std::vector<GridCondition> where;
  std::vector<std::pair<std::string, std::string>> set;  // dotted key, TOML value text
  long line = 0;
};

struct GridVariant {  // one more copy of the grid, with changes; `where` limits it
  std::string name;
  std::vector<GridCondition> where;
  std::vector<std::pair<std::string, std::string>> set;
  std::vector<std::pair<std::string, double>> scale;  // key → factor on its resolved value
  long line = 0;                                      // of its [variant.NAME] header
};

struct GridAxis {
  std::string key, label;           // dotted case key; folder-name label (default: last part)
  std::vector<std::string> values;  // TOML value text, in order
};

// The [slurm] table of a grid file and the sweep's --time, --mem, ... options: what the sbatch
// script of `sweep --slurm` asks for. Empty strings: the cluster's default.
struct SlurmSettings {
  std::string partition, account;
  std::string time;    // sbatch --time: M, M:S, H:M:S, D-H, D-H:M or D-H:M:S
  std::string memory;  // sbatch --mem: MB, or a number with K, M, G or T
  int cpus_per_task = 1;
  int throttle = 0;           // at most this many array tasks at once (%K); 0: no limit
  int signal_seconds = 300;   // SIGTERM this long before the time limit (the run checkpoints and is requeued)
  int max_requeues = 20;      // an interrupted task requeues itself while SLURM_RESTART_COUNT is below this
};

// Sets one [slurm] key from its text (a TOML string's content or a whole number). A bad key
// or value is an InputError naming file:line (or, with an empty file, the option --KEY) and
// the accepted values.
void apply_slurm_setting(SlurmSettings& s, const std::string& key, const std::string& text,
                         const std::filesystem::path& file, long line);

struct Grid {
  std::filesystem::path file;       // the grid file
  std::string name;                 // default: the grid file's stem
  std::filesystem::path base_case;  // absolute
  std::filesystem::path out;        // default output root (empty: out/<name> in the working folder)
  std::vector<std::pair<std::string, std::string>> set;  // for every run
  std::vector<GridAxis> axes;
  std::vector<GridRule> rules;
  std::vector<GridVariant> variants;  // empty: no variant column
  SlurmSettings slurm;                // [slurm]: defaults when absent
};

// Reads and checks a grid file (layout: cases/prl2013/README.md). Every problem is an
// InputError naming file:line.
Grid load_grid(const std::filesystem::path& file);
Grid parse_grid(const std::string& toml_text, const std::filesystem::path& origin);

// One run of a batch: its folder name, its coordinates (axis key, or "variant" → value text)
// and the --set overrides (in order) that turn the base case into it.
struct RunPoint {
  std::string name;
  std::vector<std::pair<std::string, std::string>> coordinates;
  std::vector<std::string> overrides;
};

// Every combination of the axes (the last axis varies fastest), for each variant in file
// order. Overrides: [set], the axis values, the rules whose conditions hold (in order), the
// variant's set, then its scaled keys. Conditions are tested on the case resolved so far.
// Each point's case is loaded once, so a bad value fails here (InputError), before any run.
std::vector<RunPoint> expand_grid(const Grid& grid);

// ---- running a batch of runs ----------------------------------------------------------------

enum class RunAction { start, resume, extend, skip_finished, skip_failed, skip_changed };
std::string to_string(RunAction a);

struct BatchOptions {
  std::filesystem::path executable;  // the oobleck binary (empty: this executable)
  int jobs = 1;                      // worker processes
  bool retry_failed = false;         // start failed runs again from scratch
  bool rerun_changed = false;        // start again runs whose stored case differs from the point's
  bool rerun_all = false;            // start every run from scratch
  bool progress = true;              // a line on stderr per run started and ended
  bool share_root = false;           // a Slurm array task: many share the root (see run_batch)
};

struct PlannedRun {
  RunPoint point;
  std::filesystem::path dir;       // root/name
  RunAction action = RunAction::start;
  std::string reason;              // why (for skips and dry runs)
  double strain = 0;               // the run's total strain as asked
  std::vector<std::string> command;  // the worker's argv (empty for skips)
};

// What to do with each point given what is on disk under root.
std::vector<PlannedRun> plan_batch(const std::filesystem::path& base_case, const std::vector<RunPoint>& points,
                                   const std::filesystem::path& root, const BatchOptions& options);

struct BatchResult {
  std::vector<int> exit_codes;  // per planned run: -1 skipped or not started
  std::vector<std::string> ends;  // per planned run: run_end_text, "not started", or "" (skipped)
  int started = 0, finished = 0, failed = 0, interrupted = 0, skipped = 0, not_started = 0;
  bool was_interrupted = false;
};

// What a worker's run left on disk, read from DIR/run.h5 (and DIR/log.txt for a failure that
// wrote no run file): "finished at strain X", "interrupted ...; checkpointed at strain X" (or
// that no checkpoint was written), "failed (exit E) at strain X: diagnosis". Strains since the run's start.
std::string run_end_text(const std::filesystem::path& dir, int exit_code);

// Runs the planned runs with options.jobs workers; each run's output goes to DIR/log.txt,
// between a "== <time> <action>: <reason>" line when it starts and "== <time> end: <run_end_text>"
// when it ends (a run that never started leaves no log).
// Holds an exclusive lock on root/.oobleck-batch.lock while running (a second sweep of the
// same root is refused with an InputError); with options.share_root a shared one (Slurm array
// tasks run side by side, and a local sweep of the same root is refused while they do).
BatchResult run_batch(const std::vector<PlannedRun>& plan, const std::filesystem::path& root,
                      const BatchOptions& options);

// ---- the sweep command ----------------------------------------------------------------------

struct SweepCommand {
  std::filesystem::path grid_file;
  std::filesystem::path out_root;  // empty: the grid's out, else out/<grid name>
  int jobs = 0;                    // 0: one per core
  bool dry_run = false, collect_only = false, json = false;
  bool retry_failed = false, rerun_changed = false, progress = true;
  double skip_fraction = 0.5;
  int blocks = 8;
  std::filesystem::path executable;  // empty: this executable
  // Slurm: --slurm writes ROOT/slurm/<name>.sbatch (one array task per pending run), --submit
  // also submits it; --task I is what an array task runs (grid point I).
  bool slurm = false, submit = false;
  std::optional<std::size_t> task;
  std::vector<std::pair<std::string, std::string>> slurm_settings;  // --time=..., applied over [slurm]
};

// One row per point: coordinates, status, identity, steady means ± errors (steady_columns()),
// overlap peak, the counters marked in_sweep. Points without a run file get status "missing".
CsvTable sweep_table(const std::vector<RunPoint>& points, const std::filesystem::path& root,
                     double skip_fraction = 0.5, int blocks = 8);

// Expands, runs (unless dry_run or collect_only), writes ROOT/sweep.csv, prints a summary.
// Exit code: 0 every run finished, 3 some failed, 130 interrupted, 2 bad input.
int command_sweep(const SweepCommand& c);

// ---- Slurm job arrays (slurm.cpp) ------------------------------------------------------------

// The sbatch script for the grid points `indices` (into expand_grid's list; they are the array
// indices): --array with throttle, resources, --signal=B:TERM@signal_seconds, --requeue, and a
// body that runs `EXE sweep GRID --out ROOT --task $SLURM_ARRAY_TASK_ID` (plus `task_options`),
// forwards the signal to it, and requeues the array element when it exits 130.
std::string slurm_script(const Grid& grid, const SlurmSettings& settings, const std::filesystem::path& root,
                         const std::vector<std::size_t>& indices, const std::filesystem::path& executable,
                         const std::vector<std::string>& task_options);

// "0-3,5,9-11" (%K appended when throttle > 0): sbatch --array for sorted, distinct indices.
std::string slurm_array_spec(const std::vector<std::size_t>& indices, int throttle);

// `sweep --slurm` / `--submit` and `sweep --task I` (called by command_sweep).
int command_sweep_slurm(const SweepCommand& c, const Grid& grid, const std::vector<RunPoint>& points,
                        const std::filesystem::path& root);
int command_sweep_task(const SweepCommand& c, const Grid& grid, const std::vector<RunPoint>& points,
                       const std::filesystem::path& root);

// Writes ROOT/sweep.csv for the points (sweep_table) and returns the table.
CsvTable write_sweep_table(const std::vector<RunPoint>& points, const std::filesystem::path& root,
                           double skip_fraction, int blocks);

// Formats a TOML value for --set / folder names / CSV cells.
std::string toml_value_text(double v);

}  // namespace oobleck
