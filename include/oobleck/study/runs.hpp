// The run step every study shares: the prepared case and output folder, the study's runs
// through the sweep machinery (plan_batch/run_batch: finished runs reused, --jobs workers), and
// the distances between snapshots the analyses use. Not a study's plan or analysis
// (study/convergence.hpp, stiffness.hpp, crosscheck.hpp) nor the batch runner (sweep/sweep.hpp).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "oobleck/io/parameters.hpp"
#include "oobleck/io/run_record.hpp"
#include "oobleck/study/study.hpp"
#include "oobleck/sweep/sweep.hpp"

namespace oobleck {

// The case and folders of one study.
struct StudyContext {
  std::string kind;           // convergence | stiffness | crosscheck
  CaseParameters parameters;  // the case with the user's overrides
  std::filesystem::path out_dir, runs_dir;
  std::vector<std::string> overrides;  // the user's, plus the shared initial configuration
  double strain = 0;                   // the window
  BatchOptions batch;
};

// Loads the case, fixes the window and the folders, and writes the initial configuration
// once (runs of a generated case then all start from the same file).
StudyContext prepare_study(const StudyOptions& o, const std::string& kind);

// One run of a study as read back from its folder.
struct StudyRun {
  std::string name;
  std::optional<RunRecord> record;  // absent: no (readable) run file
  int exit_code = -1;               // -1: not run this time (reused or skipped)
  bool finished() const { return record && record->status == "finished"; }
};

struct StudyRuns {
  std::vector<StudyRun> runs;  // one per point, in order
  bool interrupted = false;    // a signal stopped the batch
};

// Runs the points with the batch machinery (each gets the context's overrides first and its
// name) and reads their run files.
StudyRuns run_study_points(const StudyContext& c, const std::vector<RunPoint>& points);

// 130 if interrupted, 3 if the study has nothing to conclude from, else 0.
int study_exit_code(bool interrupted, bool concluded);

// The minimum-image RMS and largest distance between two position sets at one strain (a1).
struct PositionDistance {
  double rms = 0, max = 0;
};
PositionDistance position_distance(const Snapshot& a, const Snapshot& b);

// The contacts of a snapshot that overlap: the sum of their overlaps −h/ā and their count.
struct ContactOverlaps {
  double sum = 0;
  std::size_t count = 0;
  double mean() const;  // NaN without overlapping contacts
};
ContactOverlaps contact_overlaps(const Snapshot& s);

}  // namespace oobleck
