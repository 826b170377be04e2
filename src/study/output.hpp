// The studies' output boundary (private to src/study/*.cpp): the document a study writes
// (tables, the JSON result object, the summary paragraph, the exit code), the files and the
// figure, the command's printout, and number formatting. Not an analysis: see study/*.hpp.
#pragma once

#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "oobleck/study/runs.hpp"
#include "oobleck/sweep/sweep.hpp"

namespace oobleck::study_detail {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// What a study writes: built from its plan and analysis by its writers.
struct StudyDocument {
  CsvTable table;                                              // study.csv
  std::vector<std::pair<std::string, CsvTable>> extra_tables;  // (file name, table)
  nlohmann::json result;                                       // study.json (what --json prints)
  std::string summary;                                         // summary.txt
  int exit_code = 0;
  std::filesystem::path out_dir;  // set by write_study_files
};

// Writes study.csv (and the extra tables), summary.txt and study.json (adding "summary",
// "integrators", "out_dir", "csv" and "exit_code"), then the figure unless o.plot is false
// (adding "figure" or "figure_problem" and writing study.json again).
void write_study_files(const StudyContext& c, const StudyOptions& o, StudyDocument& d);

// Prints the summary and the file list (stdout, or stderr with --json) and the JSON object with
// --json; returns the exit code.
int print_study(const StudyOptions& o, const StudyDocument& d);

std::string number(double v, int digits = 3);  // "1.23e-05", "0.0123", "n/a" for NaN
std::string percent(double v, int digits = 2);
nlohmann::json json_number(double v);           // null for NaN and infinities
nlohmann::json json_mean(const SteadyMean& m);  // {"mean", "error"}

}  // namespace oobleck::study_detail
