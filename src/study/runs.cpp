// The studies' run step: the prepared case and folders, the runs through the batch machinery,
// and the distances between snapshots.
#include "oobleck/study/runs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "oobleck/io/case_file.hpp"
#include "oobleck/io/configuration_io.hpp"
#include "oobleck/run/simulation.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

namespace fs = std::filesystem;

namespace {

// A state reached by an earlier run (e.g. the thickened branch): its last snapshot, written
// once into the study folder; returns the file.
fs::path write_initial_from_run(const StudyOptions& o, const StudyContext& c) {
  const RunRecord r = read_run_file(o.initial_run);
  if (r.snapshots.empty()) throw InputError(o.initial_run, 0, "--initial: the run file has no snapshot");
  const Snapshot& last = r.snapshots.back();
  const fs::path file = c.out_dir / fmt::format("initial-from-{}-strain{:g}.h5",
                                                o.initial_run.parent_path().filename().string(), last.strain);
  if (!fs::exists(file) || o.rerun) write_configuration(file, last.configuration);
  if (o.progress)
    std::fprintf(stderr,
                 "%s study: starting from %s at strain %g (its last snapshot; contact stretches start at zero)\n",
                 c.kind.c_str(), o.initial_run.c_str(), last.strain);
  return file;
}

// One packing for every run; its name carries what made it, so a changed case is noticed.
fs::path write_generated_initial(const StudyOptions& o, const StudyContext& c) {
  const auto& s = c.parameters.system;
  const fs::path file =
      c.out_dir / fmt::format("initial-n{}-phi{:g}-ratio{:g}-seed{}-{}.h5", s.n, s.phi, s.size_ratio, s.seed, s.box);
  if (!fs::exists(file) || o.rerun) {
    if (o.progress)
      std::fprintf(stderr, "%s study: generating the initial configuration %s\n", c.kind.c_str(), file.c_str());
    write_configuration(file, initial_configuration(c.parameters));
  }
  return file;
}

}  // namespace

StudyContext prepare_study(const StudyOptions& o, const std::string& kind) {
  StudyContext c;
  c.kind = kind;
  if (o.case_file.empty()) throw InputError("a case file is needed");
  check_steady_options(o.skip_fraction, o.blocks);
  c.parameters = load_case(o.case_file, o.overrides);
  c.overrides = o.overrides;
  c.strain = o.strain.value_or(c.parameters.run.strain);
  if (!(c.strain > 0)) throw InputError(fmt::format("--strain {}: must be > 0", c.strain));
  c.out_dir = !o.out_dir.empty() ? o.out_dir : fs::path("out") / fmt::format("study-{}-{}", kind, c.parameters.name);
  c.out_dir = fs::absolute(c.out_dir).lexically_normal();
  c.runs_dir = c.out_dir / "runs";
  fs::create_directories(c.runs_dir);
  fs::path initial;
  if (!o.initial_run.empty())
    initial = write_initial_from_run(o, c);
  else if (c.parameters.system.configuration.empty())
    initial = write_generated_initial(o, c);
  if (!initial.empty()) {
    c.overrides.push_back("system.configuration=" + initial.string());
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

StudyRuns run_study_points(const StudyContext& c, const std::vector<RunPoint>& points) {
  std::vector<RunPoint> full = points;
  for (auto& p : full) {
    std::vector<std::string> o = c.overrides;
    o.insert(o.end(), p.overrides.begin(), p.overrides.end());
    o.push_back("name=\"" + p.name + "\"");
    p.overrides = o;
  }
  const auto plan = plan_batch(c.parameters.case_file, full, c.runs_dir, c.batch);
  const BatchResult result = run_batch(plan, c.runs_dir, c.batch);
  StudyRuns out;
  out.interrupted = result.was_interrupted;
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
    out.runs.push_back(std::move(r));
  }
  return out;
}

int study_exit_code(bool interrupted, bool concluded) { return interrupted ? 130 : concluded ? 0 : 3; }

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

double ContactOverlaps::mean() const { return count ? sum / static_cast<double>(count) : std::nan(""); }

ContactOverlaps contact_overlaps(const Snapshot& s) {
  ContactOverlaps o;
  const auto& conf = s.configuration;
  for (const auto& c : s.contacts) {
    const std::size_t i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
    if (i >= conf.size() || j >= conf.size()) continue;
    const double r = conf.box.minimum_image(conf.positions[j] - conf.positions[i], s.strain).norm();
    const double h = r - conf.radii[i] - conf.radii[j];
    if (h < 0) o.sum += -h / (0.5 * (conf.radii[i] + conf.radii[j])), ++o.count;
  }
  return o;
}

}  // namespace oobleck
