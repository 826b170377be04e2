// The studies' output boundary: result files, the figure through analysis/study_plots.py, the
// command's printout, number formatting.
#include "output.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>

#include "oobleck/study/integrator_rows.hpp"
#include "oobleck/sweep/job_pool.hpp"

namespace oobleck::study_detail {

namespace fs = std::filesystem;

namespace {

// analysis/study_plots.py: $OOBLECK_ANALYSIS_DIR, else beside the worker or this executable
// (../analysis from build/, ../share/oobleck/analysis when installed).
fs::path find_plot_script(const fs::path& executable) {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("OOBLECK_ANALYSIS_DIR")) candidates.push_back(fs::path(env) / "study_plots.py");
  for (const fs::path& exe :
       {executable.empty() ? current_executable() : fs::absolute(executable), current_executable()}) {
    fs::path dir = exe.parent_path();
    for (int up = 0; up < 3 && !dir.empty(); ++up, dir = dir.parent_path()) {
      candidates.push_back(dir / "analysis" / "study_plots.py");
      candidates.push_back(dir / "share" / "oobleck" / "analysis" / "study_plots.py");
    }
  }
  for (const auto& p : candidates)
    if (fs::exists(p)) return p;
  return {};
}

// Runs the plot script on the study folder; returns what went wrong (empty: nothing).
std::string draw_figure(const StudyContext& c, const StudyOptions& o) {
  const fs::path script = find_plot_script(o.executable);
  const fs::path python = "/usr/bin/python3";
  if (script.empty()) return "analysis/study_plots.py not found (set OOBLECK_ANALYSIS_DIR)";
  if (!fs::exists(python)) return "/usr/bin/python3 not found";
  const fs::path log = c.out_dir / "plot.log";
  std::error_code ec;
  fs::remove(log, ec);
  const JobOutcome out = run_job({"plot", {python.string(), script.string(), c.kind, c.out_dir.string()}, log});
  if (out.exit_code != 0)
    return fmt::format("{} exited with {} (see {})", script.string(), out.exit_code, log.string());
  if (!fs::exists(c.out_dir / "study.png")) return "the plot script wrote no study.png";
  return {};
}

}  // namespace

void write_study_files(const StudyContext& c, const StudyOptions& o, StudyDocument& d) {
  d.out_dir = c.out_dir;
  d.table.write(c.out_dir / "study.csv");
  for (const auto& [name, t] : d.extra_tables) t.write(c.out_dir / name);
  d.result["summary"] = d.summary;
  d.result["integrators"] = integrator_rows_json();  // the plots read each method's kind and order here
  d.result["out_dir"] = c.out_dir.string();
  d.result["csv"] = (c.out_dir / "study.csv").string();
  d.result["exit_code"] = d.exit_code;
  std::ofstream(c.out_dir / "summary.txt") << d.summary << "\n";
  const fs::path json_file = c.out_dir / "study.json";
  std::ofstream(json_file) << d.result.dump(2) << "\n";
  if (!o.plot) return;
  const std::string problem = draw_figure(c, o);  // the script reads study.csv and study.json
  if (problem.empty()) {
    d.result["figure"] = {(c.out_dir / "study.png").string(), (c.out_dir / "study.pdf").string()};
  } else {
    std::fprintf(stderr, "%s study: no figure: %s\n", c.kind.c_str(), problem.c_str());
    d.result["figure_problem"] = problem;
  }
  std::ofstream(json_file) << d.result.dump(2) << "\n";
}

int print_study(const StudyOptions& o, const StudyDocument& d) {
  std::ostream& text = o.json ? std::cerr : std::cout;
  text << d.summary << "\n";
  text << fmt::format("Files: {}/study.csv, study.png, study.pdf, summary.txt, study.json\n", d.out_dir.string());
  if (o.json) std::cout << d.result.dump(2) << std::endl;
  return d.exit_code;
}

std::string number(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  return fmt::format("{:.{}g}", v, digits);
}

std::string percent(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  return fmt::format("{:.{}g} %", 100 * v, digits);
}

nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json json_mean(const SteadyMean& m) {
  return {{"mean", json_number(m.mean)}, {"error", json_number(m.error)}};
}

}  // namespace oobleck::study_detail
