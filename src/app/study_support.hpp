// What the three studies share (private to src/app/study*.cpp): the prepared case and output
// folder, running a list of points through the batch machinery, reading positions back, and
// writing the result files and the figure. Not a public interface: see app/study.hpp.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "oobleck/io/run_record.hpp"
#include "oobleck/app/study.hpp"
#include "oobleck/app/sweep.hpp"
#include "oobleck/io/parameters.hpp"

namespace oobleck::study_detail {

struct StudyContext {
  std::string kind;                       // convergence | stiffness | crosscheck
  CaseParameters parameters;              // the case with the user's overrides
  std::filesystem::path out_dir, runs_dir;
  std::vector<std::string> overrides;     // the user's, plus the shared initial configuration
  double strain = 0;                      // the window
  BatchOptions batch;
};

// Loads the case, fixes the window and the folders, and writes the initial configuration
// once (runs of a generated case then all start from the same file).
StudyContext prepare(const StudyOptions& o, const std::string& kind);

struct StudyRun {
  std::string name;
  std::optional<RunRecord> record;  // absent: no run file
  int exit_code = -1;               // -1: not run this time (reused or skipped)
  bool finished() const { return record && record->status == "finished"; }
};

// Runs the points (each gets the context's overrides first) and reads their run files.
// Sets *interrupted when a signal stopped the batch.
std::vector<StudyRun> run_points(const StudyContext& c, const std::vector<RunPoint>& points, bool* interrupted);

// Positions of the last snapshot, and the minimum-image RMS and largest distance between
// two position sets at one strain (a1 units).
struct PositionDistance {
  double rms = 0, max = 0;
};
PositionDistance position_distance(const Snapshot& a, const Snapshot& b);
// Mean overlap (−h/ā) of the contacts of a snapshot (NaN without contacts) and their count.
std::pair<double, std::size_t> contact_overlaps(const Snapshot& s, double* sum = nullptr);

// Writes study.csv, study.json, summary.txt, then the figure (unless o.plot is false).
void write_outputs(const StudyContext& c, const StudyOptions& o, const CsvTable& table, nlohmann::json& result,
                   const std::string& summary, const std::vector<std::pair<std::string, CsvTable>>& extra_tables = {});

// Prints the summary (and the JSON object) as the command does; returns the exit code.
int report(const StudyOptions& o, const nlohmann::json& result);

// Formatting helpers for summaries.
std::string number(double v, int digits = 3);  // "1.23e-05", "0.0123", "n/a" for NaN
std::string percent(double v, int digits = 2);

}  // namespace oobleck::study_detail
