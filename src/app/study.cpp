// Shared parts of the studies: option parsing, the prepared case, runs, outputs, figures.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include <fmt/format.h>

#include "oobleck/app/job_pool.hpp"
#include "oobleck/app/methods_command.hpp"
#include "oobleck/app/simulation.hpp"
#include "oobleck/io/case_file.hpp"
#include "oobleck/io/configuration_io.hpp"
#include "oobleck/util/errors.hpp"
#include "oobleck/util/interrupt.hpp"
#include "study_support.hpp"

namespace oobleck {

namespace fs = std::filesystem;

namespace {

double parse_positive(const std::string& s, const std::string& option) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || !(v > 0) || !std::isfinite(v))
    throw InputError(fmt::format("{}: '{}' is not a positive number", option, s));
  return v;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  const auto b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

std::vector<double> parse_range(const std::string& text, const std::string& option, double factor) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) return parse_number_list(text, option);
  const double a = parse_positive(trim(text.substr(0, colon)), option);
  const double b = parse_positive(trim(text.substr(colon + 1)), option);
  if (b > a) throw InputError(fmt::format("{} {}: the range runs from the largest to the smallest value (a:b, a ≥ b)", option, text));
  std::vector<double> out;
  for (double v = a; v >= b * (1 - 1e-9) && out.size() < 64; v /= factor) {
    // Decades: exact powers of ten times a's mantissa, not accumulated round-off.
    out.push_back(std::stod(fmt::format("{:.12g}", v)));
  }
  return out;
}

}  // namespace

std::vector<double> parse_number_list(const std::string& text, const std::string& option) {
  std::vector<double> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');)
    if (!trim(item).empty()) out.push_back(parse_positive(trim(item), option));
  if (out.empty()) throw InputError(fmt::format("{}: no values given", option));
  return out;
}

std::vector<double> parse_decades(const std::string& text, const std::string& option) {
  return parse_range(text, option, 10.0);
}
std::vector<double> parse_halvings(const std::string& text, const std::string& option) {
  return parse_range(text, option, 2.0);
}

double log_log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t k = 0; k < std::min(x.size(), y.size()); ++k) {
    if (!(x[k] > 0 && y[k] > 0) || !std::isfinite(x[k]) || !std::isfinite(y[k])) continue;
    const double lx = std::log(x[k]), ly = std::log(y[k]);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly, ++n;
  }
  if (n < 2) return std::nan("");
  const double d = n * sxx - sx * sx;
  return d > 0 ? (n * sxy - sx * sy) / d : std::nan("");
}

namespace study_detail {

StudyContext prepare(const StudyOptions& o, const std::string& kind) {
  StudyContext c;
  c.kind = kind;
  if (o.case_file.empty()) throw InputError("a case file is needed");
  c.parameters = load_case(o.case_file, o.overrides);
  c.overrides = o.overrides;
  c.strain = o.strain.value_or(c.parameters.run.strain);
  if (!(c.strain > 0)) throw InputError(fmt::format("--strain {}: must be > 0", c.strain));
  c.out_dir = !o.out_dir.empty() ? o.out_dir : fs::path("out") / fmt::format("study-{}-{}", kind, c.parameters.name);
  c.out_dir = fs::absolute(c.out_dir).lexically_normal();
  c.runs_dir = c.out_dir / "runs";
  fs::create_directories(c.runs_dir);
  if (!o.initial_run.empty()) {
    // A state reached by an earlier run (e.g. the thickened branch): its last snapshot.
    const RunRecord r = read_run_file(o.initial_run);
    if (r.snapshots.empty()) throw InputError(o.initial_run, 0, "--initial: the run file has no snapshot");
    const Snapshot& last = r.snapshots.back();
    const fs::path file =
        c.out_dir / fmt::format("initial-from-{}-strain{:g}.h5", o.initial_run.parent_path().filename().string(), last.strain);
    if (!fs::exists(file) || o.rerun) write_configuration(file, last.configuration);
    c.overrides.push_back("system.configuration=" + file.string());
    c.parameters = load_case(o.case_file, c.overrides);
    if (o.progress)
      std::fprintf(stderr, "%s study: starting from %s at strain %g (its last snapshot; contact stretches start at zero)\n",
                   kind.c_str(), o.initial_run.c_str(), last.strain);
  } else if (c.parameters.system.configuration.empty()) {
    // One packing for every run; its name carries what made it, so a changed case is noticed.
    const auto& s = c.parameters.system;
    const fs::path file = c.out_dir / fmt::format("initial-n{}-phi{:g}-ratio{:g}-seed{}-{}.h5", s.n, s.phi, s.size_ratio,
                                                  s.seed, s.box);
    if (!fs::exists(file) || o.rerun) {
      if (o.progress) std::fprintf(stderr, "%s study: generating the initial configuration %s\n", kind.c_str(), file.c_str());
      write_configuration(file, initial_configuration(c.parameters));
    }
    c.overrides.push_back("system.configuration=" + file.string());
    c.parameters = load_case(o.case_file, c.overrides);
  }
  c.batch.executable = o.executable;
  c.batch.jobs = std::max(1, o.jobs);
  c.batch.rerun_all = o.rerun;
  c.batch.retry_failed = false;
  c.batch.rerun_changed = true;  // a study's runs follow its case
  c.batch.progress = o.progress;
  return c;
}

std::vector<StudyRun> run_points(const StudyContext& c, const std::vector<RunPoint>& points, bool* interrupted) {
  std::vector<RunPoint> full = points;
  for (auto& p : full) {
    std::vector<std::string> o = c.overrides;
    o.insert(o.end(), p.overrides.begin(), p.overrides.end());
    o.push_back("name=\"" + p.name + "\"");
    p.overrides = o;
  }
  const auto plan = plan_batch(c.parameters.case_file, full, c.runs_dir, c.batch);
  const BatchResult result = run_batch(plan, c.runs_dir, c.batch);
  if (interrupted) *interrupted = result.was_interrupted;
  std::vector<StudyRun> runs;
  for (std::size_t k = 0; k < full.size(); ++k) {
    StudyRun r;
    r.name = full[k].name;
    r.exit_code = result.exit_codes[k];
    const fs::path file = c.runs_dir / r.name / "run.h5";
    if (fs::exists(file)) {
      try {
        r.record = read_run_file(file);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s study: cannot read %s: %s\n", c.kind.c_str(), file.c_str(), e.what());
      }
    }
    runs.push_back(std::move(r));
  }
  return runs;
}

PositionDistance position_distance(const Snapshot& a, const Snapshot& b) {
  PositionDistance d;
  const auto& xa = a.configuration.positions;
  const auto& xb = b.configuration.positions;
  if (xa.size() != xb.size() || xa.empty()) return {std::nan(""), std::nan("")};
  double sum = 0;
  for (std::size_t i = 0; i < xa.size(); ++i) {
    const double r = a.configuration.box.minimum_image(xa[i] - xb[i], a.strain).norm();
    sum += r * r;
    d.max = std::max(d.max, r);
  }
  d.rms = std::sqrt(sum / static_cast<double>(xa.size()));
  return d;
}

std::pair<double, std::size_t> contact_overlaps(const Snapshot& s, double* sum_out) {
  double sum = 0;
  std::size_t count = 0;
  const auto& conf = s.configuration;
  for (const auto& c : s.contacts) {
    const std::size_t i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
    if (i >= conf.size() || j >= conf.size()) continue;
    const double r = conf.box.minimum_image(conf.positions[j] - conf.positions[i], s.strain).norm();
    const double h = r - conf.radii[i] - conf.radii[j];
    if (h < 0) sum += -h / (0.5 * (conf.radii[i] + conf.radii[j])), ++count;
  }
  if (sum_out) *sum_out = sum;
  return {count ? sum / static_cast<double>(count) : std::nan(""), count};
}

namespace {

// analysis/study_plots.py: $OOBLECK_ANALYSIS_DIR, else beside the worker or this executable
// (../analysis from build/, ../share/oobleck/analysis when installed).
fs::path find_plot_script(const fs::path& executable) {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("OOBLECK_ANALYSIS_DIR")) candidates.push_back(fs::path(env) / "study_plots.py");
  for (const fs::path& exe : {executable.empty() ? current_executable() : fs::absolute(executable), current_executable()}) {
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

}  // namespace

void write_outputs(const StudyContext& c, const StudyOptions& o, const CsvTable& table, nlohmann::json& result,
                   const std::string& summary, const std::vector<std::pair<std::string, CsvTable>>& extra_tables) {
  table.write(c.out_dir / "study.csv");
  for (const auto& [name, t] : extra_tables) t.write(c.out_dir / name);
  result["summary"] = summary;
  result["integrators"] = integrator_rows_json();  // the plots read each method's kind and order here
  result["out_dir"] = c.out_dir.string();
  result["csv"] = (c.out_dir / "study.csv").string();
  std::ofstream(c.out_dir / "summary.txt") << summary << "\n";
  const fs::path json_file = c.out_dir / "study.json";
  std::ofstream(json_file) << result.dump(2) << "\n";
  if (!o.plot) return;
  const fs::path script = find_plot_script(o.executable);
  const fs::path python = "/usr/bin/python3";
  std::string problem;
  if (script.empty()) problem = "analysis/study_plots.py not found (set OOBLECK_ANALYSIS_DIR)";
  else if (!fs::exists(python)) problem = "/usr/bin/python3 not found";
  else {
    const fs::path log = c.out_dir / "plot.log";
    std::error_code ec;
    fs::remove(log, ec);
    const JobOutcome out = run_job({"plot", {python.string(), script.string(), c.kind, c.out_dir.string()}, log});
    if (out.exit_code != 0) problem = fmt::format("{} exited with {} (see {})", script.string(), out.exit_code, log.string());
  }
  if (problem.empty() && fs::exists(c.out_dir / "study.png")) {
    result["figure"] = {(c.out_dir / "study.png").string(), (c.out_dir / "study.pdf").string()};
  } else {
    if (problem.empty()) problem = "the plot script wrote no study.png";
    std::fprintf(stderr, "%s study: no figure: %s\n", c.kind.c_str(), problem.c_str());
    result["figure_problem"] = problem;
  }
  std::ofstream(json_file) << result.dump(2) << "\n";
}

int report(const StudyOptions& o, const nlohmann::json& result) {
  std::ostream& text = o.json ? std::cerr : std::cout;
  text << result.value("summary", std::string()) << "\n";
  text << fmt::format("Files: {}/study.csv, study.png, study.pdf, summary.txt, study.json\n",
                      result.value("out_dir", std::string()));
  if (o.json) std::cout << result.dump(2) << std::endl;
  return result.value("exit_code", 0);
}

std::string number(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  return fmt::format("{:.{}g}", v, digits);
}

std::string percent(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  return fmt::format("{:.{}g} %", 100 * v, digits);
}

}  // namespace study_detail

}  // namespace oobleck
