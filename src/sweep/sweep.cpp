// Steady statistics, CSV tables, and the sweep command.
#include "oobleck/sweep/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <numeric>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "oobleck/io/output_directory.hpp"
#include "oobleck/linalg/sparse_solver.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

namespace fs = std::filesystem;

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
}

const std::vector<std::string>& steady_columns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> names;
    for (const OutputQuantity* q : quantities_reported_in(QuantityReport::summary)) names.emplace_back(q->name);
    return names;
  }();
  return columns;
}

RunStatistics run_statistics(const RunRecord& r, double skip_fraction, int blocks) {
  RunStatistics s;
  s.status = r.status;
  s.diagnosis = r.diagnosis;
  s.n = r.initial.size();
  s.phi = r.initial.size() ? r.initial.volume_fraction() : nan;
  s.stats = r.stats;
  s.rows = r.series.rows();
  if (s.rows == 0 || !r.series.has("strain")) return s;
  const SteadySummary summary = steady_summary(r.series, r.stats, {skip_fraction, blocks});
  s.strain_done = r.series.column("strain").back() - r.start_strain;
  s.from_strain = summary.from_strain - r.start_strain;
  for (const auto& c : steady_columns())
    if (const QuantitySummary* q = summary.find(c)) s.means[c] = q->steady;
  s.max_overlap_peak = summary.max_overlap_peak;
  if (const QuantitySummary* eta = summary.find(QuantityName("viscosity").str()))
    s.viscosity_drift_sigmas = eta->drift_sigmas;
  s.flags = summary.flags;
  return s;
}

// --- CSV ----------------------------------------------------------------------------------------

void CsvTable::set(const std::string& column, const std::string& text) {
  if (rows_.empty()) add_row();
  if (std::find(columns_.begin(), columns_.end(), column) == columns_.end()) columns_.push_back(column);
  rows_.back()[column] = text;
}

void CsvTable::set(const std::string& column, double value) {
  set(column, std::isnan(value) ? std::string() : toml_value_text(value));
}

void CsvTable::set(const std::string& column, const SteadyMean& value) {
  set(column, value.mean);
  set(column + "_err", value.error);
}

std::string CsvTable::cell(std::size_t row, const std::string& column) const {
  const auto it = rows_.at(row).find(column);
  return it == rows_[row].end() ? std::string() : it->second;
}

void CsvTable::write(const fs::path& file) const {
  if (file.has_parent_path()) fs::create_directories(file.parent_path());
  auto field = [](const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  std::ostringstream out;
  for (std::size_t c = 0; c < columns_.size(); ++c) out << (c ? "," : "") << field(columns_[c]);
  out << "\n";
  for (const auto& row : rows_) {
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      const auto it = row.find(columns_[c]);
      out << (c ? "," : "") << (it == row.end() ? std::string() : field(it->second));
    }
    out << "\n";
  }
  write_file_atomically(file, out.str());  // <file>.tmp<pid>, fsync, rename: the old table or the new one
}

// --- the sweep ----------------------------------------------------------------------------------

namespace {

// The stored case of a run file (its configuration is in the file itself, as for restarts).
std::optional<CaseParameters> stored_case(const RunRecord& r, const fs::path& file) {
  try {
    return parse_case(r.case_toml, file, {"system.configuration=" + fs::absolute(file).string()});
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// What the last attempt at a run folder ended with, from its log.txt ("== <time> end: <what>",
// run_batch's last line of an attempt): "" when none ended or one has started since.
std::string last_attempt_end(const fs::path& dir) {
  std::ifstream log(dir / "log.txt");
  std::string end;
  for (std::string line; std::getline(log, line);) {
    if (line.rfind("== ", 0) != 0) continue;
    const auto at = line.find(" end: ");
    if (at != std::string::npos) end = line.substr(at + 6);
    else if (line.find(": ") != std::string::npos) end.clear();  // "== <time> <action>: <reason>": a new attempt
  }
  return end;
}

std::string unquoted(const std::string& text) {
  if (text.size() >= 2 && text.front() == '"' && text.back() == '"') return text.substr(1, text.size() - 2);
  return text;
}

// One line per run: status, steady η_r ± error, contacts per particle, overlap peak.
void print_runs(std::ostream& info, const CsvTable& table) {
  info << fmt::format("\n{:<40} {:<11} {:>22} {:>7} {:>9}  {}\n", "run", "status", "eta_r (mean ± s.e.)", "Z",
                      "overlap", "flags");
  const std::string eta = QuantityName("viscosity").str(), z = QuantityName("contacts_per_particle").str();
  for (std::size_t k = 0; k < table.rows(); ++k) {
    const auto num = [&](const std::string& col) {
      const std::string s = table.cell(k, col);
      return s.empty() ? nan : std::stod(s);
    };
    info << fmt::format(
        "{:<40} {:<11} {:>22} {:>7} {:>9}  {}\n", table.cell(k, "run"), table.cell(k, "status"),
        std::isnan(num(eta)) ? "" : fmt::format("{:.4g} ± {:.2g}", num(eta), num(eta + "_err")),
        std::isnan(num(z)) ? "" : fmt::format("{:.2f}", num(z)),
        std::isnan(num("max_overlap_peak")) ? "" : fmt::format("{:.2f}%", 100 * num("max_overlap_peak")),
        table.cell(k, "flags"));
  }
}

// The --json object of a sweep: where, how many of each status, and every row of the table.
nlohmann::json sweep_json(const std::string& name, const fs::path& root, const fs::path& csv,
                          const std::map<std::string, int>& statuses, const BatchResult& result, const CsvTable& table) {
  nlohmann::json j;
  j["name"] = name;
  j["root"] = fs::absolute(root).string();
  j["csv"] = fs::absolute(csv).string();
  j["counts"] = statuses;
  j["this_time"] = {{"started", result.started},         {"finished", result.finished},
                    {"failed", result.failed},           {"interrupted", result.interrupted},
                    {"skipped", result.skipped},         {"not_started", result.not_started}};
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t k = 0; k < table.rows(); ++k) {
    nlohmann::json row;
    for (const auto& col : table.columns()) {
      const std::string s = table.cell(k, col);
      char* end = nullptr;
      const double x = s.empty() ? nan : std::strtod(s.c_str(), &end);
      if (s.empty()) row[col] = nullptr;
      else if (end && *end == '\0') row[col] = x;
      else row[col] = s;
    }
    rows.push_back(row);
  }
  j["runs"] = rows;
  return j;
}

// The --dry-run --json array: per planned run its name, folder, overrides, what is on disk
// (pending: no run file; else its stored status) and what a sweep would do with it.
nlohmann::json planned_runs_json(const std::vector<PlannedRun>& plan) {
  nlohmann::json runs = nlohmann::json::array();
  for (const PlannedRun& p : plan) {
    std::string status = "pending";
    if (fs::exists(p.dir / "run.h5")) {
      try {
        status = read_run_file(p.dir / "run.h5").status;
      } catch (const std::exception&) {
        status = "unreadable";
      }
    }
    runs.push_back({{"name", p.point.name},
                    {"folder", p.dir.string()},
                    {"overrides", p.point.overrides},
                    {"status", status},
                    {"action", to_string(p.action)},
                    {"reason", p.reason},
                    {"command", p.command}});
  }
  return runs;
}

}  // namespace

CsvTable sweep_table(const std::vector<RunPoint>& points, const fs::path& root, double skip_fraction, int blocks) {
  CsvTable t;
  for (const RunPoint& p : points) {
    t.add_row();
    t.set("run", p.name);
    for (const auto& [k, v] : p.coordinates) t.set(k, unquoted(v));
    const fs::path file = root / p.name / "run.h5";
    if (!fs::exists(file)) {
      t.set("status", "missing");
      t.set("diagnosis", last_attempt_end(root / p.name));  // e.g. a worker refused its input (exit 2)
      continue;
    }
    RunRecord r;
    try {
      r = read_run_file(file);
    } catch (const std::exception& e) {
      t.set("status", "unreadable");
      t.set("diagnosis", e.what());
      continue;
    }
    const RunStatistics s = run_statistics(r, skip_fraction, blocks);
    t.set("status", s.status);
    t.set("strain", s.strain_done);
    t.set("rows", static_cast<double>(s.rows));
    t.set("from_strain", s.from_strain);
    t.set("n", static_cast<double>(s.n));
    t.set("phi", s.phi);
    const auto c = stored_case(r, file);
    t.set("mu", c ? c->contact.mu : nan);
    t.set("kn", c ? c->contact.kn : nan);
    t.set("kt", c ? c->contact.tangential_stiffness() : nan);
    t.set("target_rate", c && c->flow.control == FlowControl::rate ? c->flow.shear_rate : nan);
    t.set("target_stress", c && c->flow.control == FlowControl::stress ? c->flow.stress : nan);
    t.set("method", c ? c->integrator.method : std::string());
    for (const auto& col : steady_columns()) t.set(col, s.means.count(col) ? s.means.at(col) : SteadyMean{});
    t.set("max_overlap_peak", s.max_overlap_peak);
    t.set("viscosity_drift_sigmas", s.viscosity_drift_sigmas);
    t.set("flags", s.flags);
    const std::string eta = QuantityName("viscosity").str();
    t.set("samples", static_cast<double>(s.means.count(eta) ? s.means.at(eta).samples : 0));
    for (const IntegratorCounter& counter : kIntegratorCounters)
      if (counter.in_sweep) t.set(std::string(counter.name), counter.value(s.stats));
    t.set("commit", r.provenance ? r.provenance->build.commit : std::string("not recorded"));
    t.set("host", r.provenance ? r.provenance->last().host : std::string("not recorded"));
    t.set("diagnosis", s.diagnosis);
  }
  return t;
}

CsvTable write_sweep_table(const std::vector<RunPoint>& points, const fs::path& root, double skip_fraction, int blocks) {
  const CsvTable table = sweep_table(points, root, skip_fraction, blocks);
  fs::create_directories(root);
  table.write(root / "sweep.csv");
  return table;
}

void check_steady_options(double skip_fraction, int blocks) {
  if (!(skip_fraction >= 0 && skip_fraction < 1))
    throw InputError(
        fmt::format("--skip-fraction = {} is out of range (accepted: 0 <= fraction < 1, the share of the "
                    "strain range dropped as transient)",
                    skip_fraction));
  if (blocks < 2 || blocks > kMaxBlocks)
    throw InputError(
        fmt::format("--blocks = {} is out of range (accepted: a whole number 2 to {}, the block means "
                    "an error bar is taken from)",
                    blocks, kMaxBlocks));
}

int command_sweep(const SweepCommand& c) {
  check_steady_options(c.skip_fraction, c.blocks);
  const Grid grid = load_grid(c.grid_file);
  const std::vector<RunPoint> points = expand_grid(grid);
  const fs::path root = !c.out_root.empty() ? c.out_root : !grid.out.empty() ? grid.out : fs::path("out") / grid.name;
  if (c.task) return command_sweep_task(c, grid, points, root);
  if (c.slurm || c.submit) return command_sweep_slurm(c, grid, points, root);
  if (!c.slurm_settings.empty())
    throw InputError(fmt::format("--{} is an sbatch resource: it needs --slurm or --submit", c.slurm_settings.front().first));
  BatchOptions o;
  o.executable = c.executable;
  o.jobs = c.jobs > 0 ? c.jobs : std::max(1, available_cores() / std::max(1, solver_threads()));
  o.retry_failed = c.retry_failed;
  o.rerun_changed = c.rerun_changed;
  o.progress = c.progress;
  const std::vector<PlannedRun> plan = plan_batch(grid.base_case, points, root, o);
  std::map<RunAction, int> count;
  for (const auto& p : plan) ++count[p.action];
  std::ostream& info = c.json ? std::cerr : std::cout;
  info << fmt::format("sweep {}: {} runs under {} (base case {})\n", grid.name, plan.size(), root.string(),
                      grid.base_case.string());
  info << fmt::format("  to start {}, to resume {}, to extend {}; finished {}, failed {} and changed {} (skipped)\n",
                      count[RunAction::start], count[RunAction::resume], count[RunAction::extend],
                      count[RunAction::skip_finished], count[RunAction::skip_failed], count[RunAction::skip_changed]);
  if (c.dry_run) {
    for (const auto& p : plan) {
      info << fmt::format("  {:<40} {:<26} {}\n", p.point.name, to_string(p.action), p.reason);
      if (!p.command.empty()) {
        std::string line;
        for (const auto& a : p.command) {
          if (!line.empty()) line += ' ';
          line += a;
        }
        info << "      " << line << "\n";
      }
    }
    if (c.json)
      std::cout << nlohmann::json{{"name", grid.name},
                                  {"root", fs::absolute(root).string()},
                                  {"runs", planned_runs_json(plan)}}
                       .dump(2)
                << std::endl;
    return 0;
  }
  BatchResult result;
  if (!c.collect_only) {
    if (o.jobs > available_cores())
      std::fprintf(stderr, "sweep: %d workers on %d cores: runs will share cores (and their wall times grow)\n", o.jobs,
                   available_cores());
    result = run_batch(plan, root, o);
  }
  const CsvTable table = write_sweep_table(points, root, c.skip_fraction, c.blocks);
  const fs::path csv = root / "sweep.csv";

  std::map<std::string, int> statuses;
  for (std::size_t k = 0; k < table.rows(); ++k) ++statuses[table.cell(k, "status")];
  print_runs(info, table);
  std::string counts;
  for (const auto& [s, n] : statuses) counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", n, s);
  info << fmt::format("\n{} runs: {}. Table: {}\n", table.rows(), counts, csv.string());
  if (!c.collect_only)
    info << fmt::format("this time: {} started ({} finished, {} failed, {} interrupted), {} skipped, {} not started\n",
                        result.started, result.finished, result.failed, result.interrupted, result.skipped,
                        result.not_started);
  if (result.was_interrupted) {
    info << "interrupted; what each run of this sweep left on disk:\n";
    for (std::size_t k = 0; k < plan.size(); ++k)
      if (!result.ends[k].empty()) info << fmt::format("  {}: {}\n", plan[k].point.name, result.ends[k]);
  }
  for (std::size_t k = 0; k < table.rows(); ++k)
    if (table.cell(k, "status") == "failed" || (table.cell(k, "status") == "missing" && !table.cell(k, "diagnosis").empty()))
      info << fmt::format("  {}: {}: {}\n", table.cell(k, "status"), table.cell(k, "run"), table.cell(k, "diagnosis"));

  if (c.json) std::cout << sweep_json(grid.name, root, csv, statuses, result, table).dump(2) << std::endl;
  if (result.was_interrupted) return 130;
  if (statuses["failed"] > 0 || result.failed > 0) return 3;
  return 0;
}

}  // namespace oobleck
