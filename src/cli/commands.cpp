#include "oobleck/cli/commands.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <iostream>

#include "oobleck/geometry/packing.hpp"
#include "oobleck/io/case_file.hpp"
#include "oobleck/io/configuration_io.hpp"
#include "oobleck/io/output_directory.hpp"
#include "oobleck/io/run_record.hpp"
#include "oobleck/run/case_settings.hpp"
#include "oobleck/run/simulation.hpp"
#include "oobleck/sweep/sweep.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

namespace fs = std::filesystem;

fs::path run_directory(const fs::path& out, const fs::path& case_dir, const std::string& name) {
  if (!out.empty()) return out;
  if (!case_dir.empty()) return case_dir;
  return fs::path("out") / name;
}

namespace {

// Indented JSON; a byte that is not UTF-8 (a path in an older file) shows as U+FFFD, not an exit 3.
std::string json_text(const nlohmann::json& j) { return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace); }

void refuse_to_overwrite(const fs::path& run_file, bool force) {
  if (fs::exists(run_file) && !force)
    throw InputError(fmt::format("{} exists: pass --force to overwrite it, or `oobleck restart {}` to continue it",
                                 run_file.string(), run_file.string()));
}

// Temporaries of the run file that a killed writer left (kill -9 between write and rename).
void remove_stale_temporaries_of(const fs::path& run_file) {
  for (const fs::path& stale : remove_stale_temporaries(run_file))
    std::fprintf(stderr, "oobleck: removed %s, left by a process killed while writing %s\n", stale.c_str(),
                 run_file.filename().c_str());
}

}  // namespace

int command_run(const RunCommand& c) {
  const CaseParameters p = load_case(c.case_file, c.overrides);
  const fs::path dir = run_directory(c.out_dir, p.output.dir, p.name);
  const fs::path run_file = dir / "run.h5";
  refuse_to_overwrite(run_file, c.force);
  // Restart reads the run file's path back through the case's TOML text: refuse one it cannot hold.
  path_override("system.configuration", fs::absolute(run_file), "the run file");
  // Validation and set-up happen before anything is written.
  SimulationOptions o;
  o.run_file = run_file;
  o.progress = c.progress;
  Simulation sim(p, o);
  fs::create_directories(dir);
  // One writer per run file: a second run or restart into it is refused (exit 2) while this one runs.
  const ExclusiveLock lock(run_lock_file(run_file), run_file.string());
  refuse_to_overwrite(run_file, c.force);  // again: another run may have finished it meanwhile
  remove_stale_temporaries_of(run_file);
  require_own_snapshot_folder(run_file);
  const int code = sim.run();
  if (c.json) std::cout << json_text(run_summary(sim.record())) << std::endl;
  return code;
}

int command_restart(const RestartCommand& c) {
  SimulationOptions o;
  o.progress = c.progress;
  if (!fs::exists(c.run_file)) throw InputError(c.run_file, 0, "run file not found");
  const ExclusiveLock lock(run_lock_file(c.run_file), c.run_file.string());
  remove_stale_temporaries_of(c.run_file);
  require_own_snapshot_folder(c.run_file);
  if (!c.strain && !c.time) {  // a finished (or jammed) run continued to its own end would only rewrite its file
    const RunRecord r = read_run_file(c.run_file);
    if (r.status == "finished" || r.status == "jammed") {
      const double done = r.series.rows() ? r.series.column("strain").back() - r.start_strain : 0.0;
      const std::string note = fmt::format(
          "{} at strain {:.6g}: nothing to do; `oobleck restart {} --strain S` runs "
          "it further (or --time T)",
          r.status, done, c.run_file.string());
      std::fprintf(stderr, "%s\n", note.c_str());
      if (c.json) {
        nlohmann::json j = run_summary(r);
        j["note"] = note;
        std::cout << json_text(j) << std::endl;
      }
      return 0;
    }
  }
  auto sim = Simulation::resume(c.run_file, c.strain, o, c.overrides, c.time);
  const int code = sim->run();
  if (c.json) std::cout << json_text(run_summary(sim->record())) << std::endl;
  return code;
}

int command_evaluate(const EvaluateCommand& c) {
  const CaseParameters p = load_case(c.case_file, c.overrides);
  const Configuration conf = initial_configuration(p);
  const SuspensionSettings settings = settings_from_case(p);
  Suspension s(conf, settings);
  const std::vector<double> y = s.state();
  const Observation o = [&] {
    try {
      return s.observe(conf.strain, y.data());
    } catch (const RecoverableFailure& e) {  // no smaller step to try here
      throw SolverError(fmt::format("at the initial state (strain {:.6g}): {}", conf.strain, e.what()));
    }
  }();
  const nlohmann::json j = observation_summary(o, settings.reference_rate, settings.control, observed_clusters(s));
  if (c.json) {
    std::cout << json_text(j) << std::endl;
    return 0;
  }
  const auto& r = o.rheology;
  std::cout << fmt::format("{}: n = {}, phi = {:.4f}, shear rate {:.4g}\n", p.name, o.particles, o.phi,
                           o.shear_rate * settings.reference_rate);
  std::cout << fmt::format("eta_r = {:.6g}  (solvent {:.4g}, einstein {:.4g}, hydro {:.4g}, contact {:.4g}, dashpot {:.4g}, "
                           "repulsion {:.4g})\n",
                           r.viscosity, r.solvent, r.einstein, r.hydro, r.contact, r.dashpot, r.repulsion);
  std::cout << fmt::format("N1 = {:.4g}, N2 = {:.4g}, pressure = {:.4g}; contacts/particle {:.3f}, max overlap {:.3g}\n", r.n1,
                           r.n2, r.pressure, 2.0 * o.counts.contacts / o.particles, o.counts.max_overlap);
  return 0;
}

int command_init(const InitCommand& c) {
  PackingOptions o;
  o.n = c.n;
  o.phi = c.phi;
  o.size_ratio = c.size_ratio;
  o.seed = c.seed;
  o.min_gap = c.min_gap;
  try {
    o.box = parse_box_shape(c.box);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("--box: {}", e.what()));
  }
  PackingReport report;
  Configuration conf;
  try {
    conf = generate_packing(o, &report);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("init: {}", e.what()));
  }
  write_configuration(c.out, conf);
  std::cout << fmt::format("{}: {} particles ({} small + {} large), phi = {:.6f}, box {:.6g} x {:.6g} x {:.6g}, "
                           "min gap {:.3g}, {:.2f} s\n",
                           c.out.string(), conf.size(), report.small_count, report.large_count, report.phi,
                           conf.box.lx(), conf.box.ly(), conf.box.lz(), report.min_gap, report.seconds);
  return 0;
}

namespace {

// Whether the last half is steady (drift of η_r between its halves) and the overlaps small:
// one line of `info`, and its --json "checks" object.
nlohmann::json steady_checks(const RunStatistics& s) {
  nlohmann::json j;
  j["viscosity_drift_sigmas"] =
      std::isnan(s.viscosity_drift_sigmas) ? nlohmann::json() : nlohmann::json(s.viscosity_drift_sigmas);
  j["max_overlap_peak"] = std::isnan(s.max_overlap_peak) ? nlohmann::json() : nlohmann::json(s.max_overlap_peak);
  j["flags"] = s.flags;
  return j;
}

std::string steady_checks_line(const RunStatistics& s) {
  const std::string drift =
      std::isnan(s.viscosity_drift_sigmas)
          ? "drift of eta_r between the halves of the last half: too few rows to test"
          : fmt::format("drift of eta_r between the halves of the last half {:.2g} sigma ({})",
                        s.viscosity_drift_sigmas,
                        s.viscosity_drift_sigmas > kDriftFlagSigmas
                            ? fmt::format("DRIFTING: above {:g} sigma, not a steady mean", kDriftFlagSigmas)
                            : "steady");
  const std::string overlap = std::isnan(s.max_overlap_peak)
                                  ? ""
                                  : fmt::format("; max overlap {:.2f}% of the mean radius{}", 100 * s.max_overlap_peak,
                                                s.max_overlap_peak > kOverlapFlagFraction
                                                    ? fmt::format(" (FLAGGED: above {:g}%)", 100 * kOverlapFlagFraction)
                                                    : "");
  const std::string unsettled =
      s.stats.unsettled_slips > 0
          ? fmt::format("; UNSETTLED: {} sliding-contact re-checks still switching at their last pass", s.stats.unsettled_slips)
          : "";
  return "  " + drift + overlap + unsettled + "\n";
}

}  // namespace

int command_info(const InfoCommand& c) {
  const RunRecord r = read_run_file(c.run_file);
  nlohmann::json j = run_summary(r);
  const RunStatistics steady = run_statistics(r);
  j["checks"] = steady_checks(steady);
  j["provenance"] = provenance_json(r.provenance);
  if (c.json) {
    std::cout << json_text(j) << std::endl;
    return 0;
  }
  std::cout << fmt::format("{}: {} ({}), n = {}, phi = {:.4f}\n", c.run_file.string(), r.parameters.name.empty() ? "run" : r.parameters.name,
                           r.status, r.initial.size(), r.initial.volume_fraction());
  if (!r.diagnosis.empty()) std::cout << "  " << r.diagnosis << "\n";
  std::cout << provenance_text(r.provenance);
  if (r.series.rows() == 0) return 0;
  std::cout << fmt::format("  strain {:.4g} of {:.4g}, {} rows, {} snapshots, checkpoint at {:.4g}\n",
                           r.series.column("strain").back() - r.start_strain, r.end_strain - r.start_strain,
                           r.series.rows(), r.snapshots.size(), r.checkpoint ? r.checkpoint->strain : 0.0);
  const auto key = [](QuantityName q) { return std::string(q.quantity().summary_key()); };
  std::cout << fmt::format("  eta_r now {:.5g}, mean over the last half {:.5g}; contacts/particle {:.3f}\n",
                           j[key("viscosity")].get<double>(), j["mean"][key("viscosity")].get<double>(),
                           j[key("contacts_per_particle")].get<double>());
  std::cout << steady_checks_line(steady);
  for (const CounterGroup group : {CounterGroup::solver, CounterGroup::cost}) {
    std::string line;
    for (const IntegratorCounter& counter : kIntegratorCounters) {
      if (counter.group != group) continue;
      line += line.empty() ? (group == CounterGroup::cost ? "  cost: " : "  ") : ", ";
      line += counter.count ? fmt::format("{} {}", counter.name, r.stats.*counter.count)
                            : fmt::format("{} {:.3g} s", counter.name, r.stats.*counter.seconds);
    }
    std::cout << line << "\n";
  }
  return 0;
}

int command_summarize(const SummarizeCommand& c) {
  check_steady_options(c.skip_fraction, c.blocks);
  for (const fs::path& path : c.run_files) {
    const fs::path file = fs::is_directory(path) ? path / "run.h5" : path;
    RunRecord r = read_run_file(file);
    // A live run saves over the file at its next checkpoint: the two writers would race.
    if (r.status == "running")
      throw InputError(file, 0, "its status is 'running': finish or restart the run first (its saves write /summary)");
    r.summary_window = {c.skip_fraction, c.blocks};
    write_run_file(file, r);
    std::cout << fmt::format("{}: steady summary over the last {:g} % of the strain, errors from {} blocks\n",
                             file.string(), 100 * (1 - c.skip_fraction), c.blocks);
  }
  return 0;
}

}  // namespace oobleck
