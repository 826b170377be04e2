// Running a batch of runs: what to do with each point given the files on disk, and the
// worker processes that do it.
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>

#include <fmt/format.h>

#include "oobleck/sweep/shell_quote.hpp"
#include "oobleck/sweep/job_pool.hpp"
#include "oobleck/sweep/sweep.hpp"
#include "oobleck/io/output_directory.hpp"
#include "oobleck/util/errors.hpp"
#include "oobleck/util/interrupt.hpp"

namespace oobleck {

namespace fs = std::filesystem;

namespace {

std::string command_line(const std::vector<std::string>& argv) {
  std::string s;
  for (const auto& a : argv) {
    if (!s.empty()) s += ' ';
    s += shell_quoted(a);
  }
  return s;
}

bool same_value(const ParameterValue& a, const ParameterValue& b) {
  auto num = [](const ParameterValue& v) -> std::optional<double> {
    if (const auto* d = std::get_if<double>(&v)) return *d;
    if (const auto* l = std::get_if<long>(&v)) return static_cast<double>(*l);
    return std::nullopt;
  };
  const auto x = num(a), y = num(b);
  if (x && y) return std::abs(*x - *y) <= 1e-12 * std::max({1e-300, std::abs(*x), std::abs(*y)});
  return a == b;
}

std::string shown(const ParameterValue& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::string>) return x.empty() ? "(none)" : x;
        else if constexpr (std::is_same_v<T, bool>) return x ? "true" : "false";
        else return fmt::format("{}", x);
      },
      v);
}

// Keys whose stored value differs from the point's ("" when they agree). The name, the
// output folder and the strain (a run can be extended) do not count.
std::string differences(const CaseParameters& stored, const CaseParameters& wanted) {
  std::map<std::string, ParameterValue> a, b;
  for (auto& [k, v] : flatten(stored)) a[k] = v;
  for (auto& [k, v] : flatten(wanted)) b[k] = v;
  std::vector<std::string> out;
  for (const auto& [k, v] : b) {
    if (k == "name" || k == "output.dir" || k == "run.strain") continue;
    const auto it = a.find(k);
    if (it == a.end()) out.push_back(fmt::format("{} (absent → {})", k, shown(v)));
    else if (!same_value(it->second, v)) out.push_back(fmt::format("{} ({} → {})", k, shown(it->second), shown(v)));
  }
  for (const auto& [k, v] : a)
    if (!b.count(k) && k != "name" && k != "output.dir" && k != "run.strain")
      out.push_back(fmt::format("{} ({} → absent)", k, shown(v)));
  std::string s;
  for (std::size_t k = 0; k < out.size() && k < 3; ++k) {
    if (k) s += ", ";
    s += out[k];
  }
  if (out.size() > 3) s += fmt::format(" and {} more", out.size() - 3);
  return s;
}

std::string now_text() {
  std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", std::localtime(&t));
  return buf;
}

}  // namespace

std::string to_string(RunAction a) {
  switch (a) {
    case RunAction::start: return "start";
    case RunAction::resume: return "resume";
    case RunAction::extend: return "extend";
    case RunAction::skip_finished: return "skip (finished)";
    case RunAction::skip_failed: return "skip (failed)";
    case RunAction::skip_changed: return "skip (parameters changed)";
  }
  return "?";
}

std::vector<PlannedRun> plan_batch(const fs::path& base_case, const std::vector<RunPoint>& points, const fs::path& root,
                                   const BatchOptions& o) {
  const fs::path exe = o.executable.empty() ? current_executable() : fs::absolute(o.executable);
  const fs::path base = fs::absolute(base_case);
  std::vector<PlannedRun> plan;
  for (const RunPoint& point : points) {
    PlannedRun p;
    p.point = point;
    p.dir = fs::absolute(root / point.name).lexically_normal();
    const CaseParameters wanted = load_case(base, point.overrides);
    p.strain = wanted.run.strain;
    const fs::path file = p.dir / "run.h5";
    auto start = [&](std::string reason) {
      p.action = RunAction::start;
      p.reason = std::move(reason);
      p.command = {exe.string(), "run", base.string()};
      for (const auto& s : point.overrides) p.command.insert(p.command.end(), {"--set", s});
      p.command.insert(p.command.end(), {"--out", p.dir.string(), "--quiet", "--force"});
    };
    auto restart = [&](RunAction action, std::string reason, std::optional<double> strain) {
      p.action = action;
      p.reason = std::move(reason);
      p.command = {exe.string(), "restart", file.string(), "--quiet"};
      if (strain) p.command.insert(p.command.end(), {"--strain", toml_value_text(*strain)});
    };
    if (o.rerun_all) {
      start(fs::exists(file) ? "run again (asked to)" : "new");
    } else if (!fs::exists(file)) {
      start("new");
    } else {
      RunRecord r;
      bool readable = true;
      try {
        r = read_run_file(file);
      } catch (const std::exception& e) {
        readable = false;
        start(fmt::format("run.h5 unreadable ({}): starting again", e.what()));
      }
      if (readable) {
        std::string changed;
        try {
          changed = differences(parse_case(r.case_toml, file), wanted);
        } catch (const InputError&) {
          changed = "";  // the stored case no longer loads (e.g. a moved file): trust the folder name
        }
        const double done = r.end_strain - r.start_strain;
        if (!changed.empty()) {
          if (o.rerun_changed) start("parameters changed: " + changed);
          else {
            p.action = RunAction::skip_changed;
            p.reason = "run.h5 was made with other parameters: " + changed +
                       " (delete the folder, or pass --rerun-changed)";
          }
        } else if (r.status == "finished" || r.status == "jammed") {  // jammed (stress control): a result too
          if (r.status == "finished" && p.strain > done * (1 + 1e-9) + 1e-12)
            restart(RunAction::extend, fmt::format("extend from strain {} to {}", done, p.strain), p.strain);
          else {
            p.action = RunAction::skip_finished;
            p.reason = r.status;
          }
        } else if (r.status == "failed") {
          if (o.retry_failed) start("failed before: starting again");
          else {
            p.action = RunAction::skip_failed;
            p.reason = r.diagnosis.empty() ? "failed" : r.diagnosis;
          }
        } else if (!r.checkpoint) {
          start(fmt::format("status '{}' without a checkpoint: starting again", r.status));
        } else {
          const bool longer = std::abs(p.strain - done) > 1e-9 * std::max(1.0, p.strain);
          restart(RunAction::resume,
                  fmt::format("{} at strain {:.4g}: resume from the checkpoint", r.status, r.checkpoint->strain - r.start_strain),
                  longer ? std::optional<double>(p.strain) : std::nullopt);
        }
      }
    }
    plan.push_back(std::move(p));
  }
  return plan;
}

std::string run_end_text(const fs::path& dir, int exit_code) {
  std::optional<RunRecord> r;
  std::string unreadable;  // a run that ended with a file `info` refuses has not finished
  try {
    r = read_run_file(dir / "run.h5");
  } catch (const std::exception& e) {
    unreadable = e.what();
  }
  const double reached =
      r && r->series.rows() && r->series.has("strain") ? r->series.column("strain").back() - r->start_strain : 0.0;
  if (exit_code == 0 && r && r->status == "finished") return fmt::format("finished at strain {:.6g}", reached);
  if (exit_code == 0 && r && r->status == "jammed") return fmt::format("jammed at strain {:.6g}", reached);
  if (exit_code == 130) {
    if (!r || !r->checkpoint) return fmt::format("interrupted at strain {:.6g}; no checkpoint written", reached);
    return fmt::format(
        "interrupted (last row at strain {:.6g}); checkpointed at strain {:.6g}: the same sweep resumes "
        "from there",
        reached, r->checkpoint->strain - r->start_strain);
  }
  std::string diagnosis = r ? r->diagnosis : std::string();
  if (!r && fs::exists(dir / "run.h5")) diagnosis = unreadable;
  if (diagnosis.empty()) {  // the last line of the log says why
    std::ifstream log(dir / "log.txt");
    for (std::string line; std::getline(log, line);)
      if (!line.empty() && line.rfind("==", 0) != 0) diagnosis = line;
  }
  return fmt::format("failed (exit {}) at strain {:.6g}: {}", exit_code, reached, diagnosis);
}

BatchResult run_batch(const std::vector<PlannedRun>& plan, const fs::path& root, const BatchOptions& o) {
  BatchResult result;
  result.exit_codes.assign(plan.size(), -1);
  fs::create_directories(root);
  // O_CLOEXEC: the workers do not inherit it, so a killed sweep's folder is free again at once.
  const fs::path lock_file = root / ".oobleck-batch.lock";
  const std::string what = fmt::format("the sweep or study folder {}", root.string());
  std::optional<ExclusiveLock> pool_lock;  // the local pool: the root is its own
  std::optional<SharedLock> task_lock;     // Slurm array tasks: shared among them
  if (o.share_root) task_lock.emplace(lock_file, what);
  else pool_lock.emplace(lock_file, what);
  std::vector<Job> jobs;
  std::vector<std::size_t> which;
  for (std::size_t k = 0; k < plan.size(); ++k) {
    if (plan[k].command.empty()) {
      ++result.skipped;
      continue;
    }
    jobs.push_back({plan[k].point.name, plan[k].command, plan[k].dir / "log.txt"});
    which.push_back(k);
  }
  result.ends.assign(plan.size(), "");
  const std::size_t total = jobs.size();
  std::size_t done = 0, launched = 0;
  JobCallbacks callbacks;
  callbacks.started = [&](std::size_t j) {  // before the worker exists: its output follows this line
    ++launched;
    const PlannedRun& p = plan[which[j]];
    fs::create_directories(p.dir);
    std::ofstream(p.dir / "command.txt") << command_line(p.command) << "\n";
    std::ofstream(p.dir / "log.txt", std::ios::app)
        << fmt::format("== {} {}: {}\n== {}\n", now_text(), to_string(p.action), p.reason, command_line(p.command));
    if (o.progress)
      std::fprintf(stderr, "[%zu/%zu] %s: %s (%s)\n", launched, total, jobs[j].label.c_str(),
                   to_string(p.action).c_str(), p.reason.c_str());
  };
  callbacks.finished = [&](std::size_t j, const JobOutcome& outcome) {
    ++done;
    const PlannedRun& p = plan[which[j]];
    result.exit_codes[which[j]] = outcome.exit_code;
    if (outcome.exit_code == 0)
      ++result.finished;
    else if (outcome.exit_code == 130)
      ++result.interrupted;
    else
      ++result.failed;
    const std::string what = run_end_text(p.dir, outcome.exit_code);
    result.ends[which[j]] = what;
    std::ofstream(p.dir / "log.txt", std::ios::app) << fmt::format("== {} end: {}\n", now_text(), what);
    if (o.progress)
      std::fprintf(stderr, "[%zu/%zu] %s: %s, %.1f s\n", done, total, p.point.name.c_str(), what.c_str(), outcome.wall_seconds);
  };
  const std::vector<JobOutcome> outcomes = run_jobs(jobs, o.jobs, callbacks);
  for (std::size_t j = 0; j < outcomes.size(); ++j) {
    if (outcomes[j].started)
      ++result.started;
    else
      ++result.not_started, result.ends[which[j]] = "not started";
  }
  result.was_interrupted = interrupt_requested() || result.interrupted > 0;
  return result;
}

}  // namespace oobleck
