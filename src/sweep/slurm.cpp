// Sweeps as Slurm job arrays: the [slurm] keys, the sbatch script of `sweep --slurm`, its
// submission, and `sweep --task I`, what one array task runs.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>

#include "oobleck/io/output_directory.hpp"
#include "oobleck/sweep/job_pool.hpp"
#include "oobleck/sweep/shell_quote.hpp"
#include "oobleck/sweep/sweep.hpp"
#include "oobleck/util/errors.hpp"
#include "oobleck/util/interrupt.hpp"

namespace oobleck {

namespace fs = std::filesystem;

namespace {

// One [slurm] key: its accepted text (a regex), what that means for the message, and where it goes.
struct SlurmKey {
  const char* name;
  const char* pattern;
  const char* accepted;
  std::function<void(SlurmSettings&, const std::string&)> store;
  long min = 0, max = 0;  // for whole numbers (min < max): the range
};

const std::vector<SlurmKey>& slurm_keys() {
  static const std::vector<SlurmKey> keys = {
      {"partition", R"([A-Za-z0-9_.,-]{1,128})", "a partition name (A-Z a-z 0-9 _ . -), or several joined by ','",
       [](SlurmSettings& s, const std::string& v) { s.partition = v; }},
      {"account", R"([A-Za-z0-9_.-]{1,128})", "an account name (A-Z a-z 0-9 _ . -)",
       [](SlurmSettings& s, const std::string& v) { s.account = v; }},
      // At most 9 digits a field: the seconds then fit a long (stol overflowed, exit 3 without file:line).
      {"time", R"([0-9]{1,9}(:[0-9]{1,9}){0,2}|[0-9]{1,9}-[0-9]{1,9}(:[0-9]{1,9}){0,2})",
       "an sbatch time limit: minutes, M:S, H:M:S, D-H, D-H:M or D-H:M:S, of at most 365 days",
       [](SlurmSettings& s, const std::string& v) { s.time = v; }},
      {"mem", R"([0-9]+[KMGT]?)", "an sbatch memory per node: megabytes, or a whole number with K, M, G or T",
       [](SlurmSettings& s, const std::string& v) { s.memory = v; }},
      {"cpus_per_task", R"([0-9]{1,9})", "a whole number 1 to 4096 (the run's solver threads, OOBLECK_THREADS)",
       [](SlurmSettings& s, const std::string& v) { s.cpus_per_task = std::stoi(v); }, 1, 4096},
      {"throttle", R"([0-9]{1,9})", "a whole number 1 to 1000000 (array tasks at once, sbatch --array=...%K)",
       [](SlurmSettings& s, const std::string& v) { s.throttle = std::stoi(v); }, 1, 1000000},
      {"signal_seconds", R"([0-9]{1,9})", "a whole number 1 to 65535 (seconds before the time limit; Slurm's maximum)",
       [](SlurmSettings& s, const std::string& v) { s.signal_seconds = std::stoi(v); }, 1, 65535},
      {"max_requeues", R"([0-9]{1,9})", "a whole number 0 to 1000",
       [](SlurmSettings& s, const std::string& v) { s.max_requeues = std::stoi(v); }, 0, 1000},
  };
  return keys;
}

std::string key_names() {
  std::string s;
  for (const SlurmKey& k : slurm_keys()) {  // += : GCC 12 warns falsely on the + chain (PR 105329)
    if (!s.empty()) s += ", ";
    s += k.name;
  }
  return s;
}

constexpr long kMaxTimeLimitSeconds = 365L * 86400;  // "time": longer than any partition's limit

// An sbatch time limit in seconds (the text matched slurm_keys()'s "time" pattern: fields of at most 9 digits).
long time_limit_seconds(const std::string& text) {
  long days = 0;
  std::string rest = text;
  const auto dash = text.find('-');
  if (dash != std::string::npos) days = std::stol(text.substr(0, dash)), rest = text.substr(dash + 1);
  std::vector<long> parts;
  for (std::size_t at = 0; at <= rest.size();) {
    const auto colon = std::min(rest.find(':', at), rest.size());
    parts.push_back(std::stol(rest.substr(at, colon - at)));
    at = colon + 1;
  }
  if (dash != std::string::npos) {  // D-H, D-H:M, D-H:M:S
    parts.resize(3, 0);
    return days * 86400 + parts[0] * 3600 + parts[1] * 60 + parts[2];
  }
  if (parts.size() == 1) return parts[0] * 60;             // M
  if (parts.size() == 2) return parts[0] * 60 + parts[1];  // M:S
  return parts[0] * 3600 + parts[1] * 60 + parts[2];       // H:M:S
}

std::string now_text() {
  std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", std::localtime(&t));
  return buf;
}

BatchOptions batch_options(const SweepCommand& c) {
  BatchOptions o;
  o.executable = c.executable;
  o.jobs = 1;
  o.retry_failed = c.retry_failed;
  o.rerun_changed = c.rerun_changed;
  o.progress = c.progress;
  o.share_root = true;
  return o;
}

// The grid's [slurm] with the command line's --time, --mem, ... over it; the signal must come before the limit.
SlurmSettings merged_settings(const SweepCommand& c, const Grid& grid) {
  SlurmSettings s = grid.slurm;
  for (const auto& [key, text] : c.slurm_settings) apply_slurm_setting(s, key, text, {}, 0);
  if (!s.time.empty() && s.signal_seconds >= time_limit_seconds(s.time))
    throw InputError(
        fmt::format("slurm signal_seconds = {} is not shorter than time = \"{}\" ({} s): the run would be "
                    "signalled before it starts (accepted: signal_seconds below the time limit)",
                    s.signal_seconds, s.time, time_limit_seconds(s.time)));
  return s;
}

// sbatch --parsable SCRIPT; the job id it prints.
std::string submit(const fs::path& script) {
  const std::string command = "sbatch --parsable " + script_word("the sbatch script's path", script.string());
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) throw InputError(fmt::format("cannot run `{}`", command));
  std::string out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, pipe)) out += buf;
  const int status = ::pclose(pipe);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  if (status != 0 || out.empty())
    throw InputError(
        fmt::format("`{}` failed (status {}{}): is Slurm installed here, and SLURM_CONF set if it needs "
                    "it? The script is written: submit it with sbatch yourself",
                    command, status, out.empty() ? "" : ", output " + out));
  return out.substr(0, out.find(';'));  // "jobid;cluster" on a federation
}

}  // namespace

void apply_slurm_setting(SlurmSettings& s, const std::string& key, const std::string& text, const fs::path& file,
                         long line) {
  std::string name = key;
  for (char& ch : name)
    if (ch == '-') ch = '_';
  std::string shown = file.empty() ? "--" : "[slurm] ";  // as the option or key was typed
  shown += key;
  const auto it =
      std::find_if(slurm_keys().begin(), slurm_keys().end(), [&](const SlurmKey& k) { return name == k.name; });
  if (it == slurm_keys().end())
    throw InputError(file, line, fmt::format("{}: unknown Slurm key (accepted: {})", shown, key_names()));
  bool ok = std::regex_match(text, std::regex(it->pattern));
  if (ok && it->min < it->max) ok = std::stol(text) >= it->min && std::stol(text) <= it->max;
  if (ok && name == "time") ok = time_limit_seconds(text) <= kMaxTimeLimitSeconds;
  if (!ok)
    throw InputError(file, line, fmt::format("{} = \"{}\" is out of range (accepted: {})", shown, text, it->accepted));
  it->store(s, text);
}

std::string slurm_array_spec(const std::vector<std::size_t>& indices, int throttle) {
  std::string spec;
  for (std::size_t k = 0; k < indices.size();) {
    std::size_t end = k;
    while (end + 1 < indices.size() && indices[end + 1] == indices[end] + 1) ++end;
    if (!spec.empty()) spec += ',';
    spec += end == k ? fmt::format("{}", indices[k]) : fmt::format("{}-{}", indices[k], indices[end]);
    k = end + 1;
  }
  if (throttle > 0) spec += fmt::format("%{}", throttle);
  return spec;
}

namespace {

// One #SBATCH line: `--option=value`, the value as one script_word. Slurm up to 20.11 reads "hetjob" or
// "packjob" anywhere in the line as the start of another component of a heterogeneous job.
std::string sbatch_directive(const std::string& option, std::string_view what, const std::string& value) {
  std::string lower = value;
  for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (lower.find("hetjob") != std::string::npos || lower.find("packjob") != std::string::npos)
    throw InputError(
        fmt::format("{} \"{}\" holds \"hetjob\" or \"packjob\", which sbatch reads as the start of "
                    "another job in #SBATCH --{} (accepted: a value without those words)",
                    what, visible_text(value), option));
  return fmt::format("#SBATCH --{}={}\n", option, script_word(what, value));
}

// The --output pattern ROOT/slurm/%A_%a.out. Slurm expands % in the whole path (%% is a % sign) and
// takes a path with a backslash literally (%A_%a too: every task would share one file).
std::string output_pattern(const fs::path& out) {
  const std::string root = out.string();
  if (root.find('\\') != std::string::npos)
    throw InputError(
        fmt::format("the output root \"{}\" (--out, or the grid's out) holds a backslash, which makes "
                    "Slurm take its --output pattern literally (accepted: an output root without \\)",
                    visible_text(root)));
  std::string escaped;
  for (const char c : root) escaped += c == '%' ? std::string("%%") : std::string(1, c);
  return escaped + "/slurm/%A_%a.out";
}

}  // namespace

std::string slurm_script(const Grid& grid, const SlurmSettings& s, const fs::path& root,
                         const std::vector<std::size_t>& indices, const fs::path& executable,
                         const std::vector<std::string>& task_options) {
  // Every value below is a script_word (refused with a control character, else quoted for bash and sbatch) or
  // a number: nothing a path or name holds can end a line or run.
  if (root.empty()) throw InputError("the output root is empty (accepted: a folder's path)");  // fs::absolute throws
  const fs::path out = fs::absolute(root).lexically_normal();
  const std::string grid_file = script_word("the grid file's path", grid.file.string());
  std::string t = "#!/bin/bash\n";
  t += fmt::format("# oobleck sweep {}: one Slurm array task per pending run ({} runs), written {} by\n",
                   script_word("the grid's name", grid.name), indices.size(), now_text());
  t += fmt::format("#   oobleck sweep {} --slurm\n", grid_file);
  t += "# The array index is the grid point's place in the grid (`oobleck sweep GRID --dry-run` lists them in\n"
       "# order). After failures or time limits, `oobleck sweep GRID --slurm` again writes the script for\n"
       "# what is left; `oobleck sweep GRID --collect-only` tabulates what is there (docs/cluster.md).\n";
  t += sbatch_directive("job-name", "the grid's name", "oobleck-" + grid.name);
  t += fmt::format("#SBATCH --array={}\n", slurm_array_spec(indices, s.throttle));
  t += sbatch_directive("output", "the output root (--out, or the grid's out)", output_pattern(out));
  t += "#SBATCH --open-mode=append\n";
  t += fmt::format("#SBATCH --cpus-per-task={}\n", s.cpus_per_task);
  if (!s.time.empty()) t += sbatch_directive("time", "[slurm] time", s.time);
  if (!s.memory.empty()) t += sbatch_directive("mem", "[slurm] mem", s.memory);
  if (!s.partition.empty()) t += sbatch_directive("partition", "[slurm] partition", s.partition);
  if (!s.account.empty()) t += sbatch_directive("account", "[slurm] account", s.account);
  // B: the signal goes to this shell, not to job steps (there are none: the task is a plain child).
  t += fmt::format("#SBATCH --signal=B:TERM@{}\n", s.signal_seconds);
  t += "#SBATCH --requeue\n";
  t += "set -u\n";
  t += "export OOBLECK_THREADS=${SLURM_CPUS_PER_TASK:-1}\n";
  std::string command = fmt::format("{} sweep {} --out {} --task \"$SLURM_ARRAY_TASK_ID\"",
                                    script_word("the oobleck executable's path", executable.string()), grid_file,
                                    script_word("the output root (--out, or the grid's out)", out.string()));
  for (const auto& o : task_options) {
    command += ' ';
    command += script_word("a task option", o);
  }
  t += "# A time limit's signal, a preemption or `scancel --batch --signal=TERM` reaches this shell: pass it\n"
       "# on to the task, whose run writes its checkpoint and exits 130.\n";
  t += command + " &\n";
  t += "task=$!\n";
  t += "trap 'kill -TERM \"$task\" 2>/dev/null' TERM INT\n";
  t += "while kill -0 \"$task\" 2>/dev/null; do wait \"$task\"; done  # a trapped signal ends a wait early\n";
  t += "wait \"$task\"\ncode=$?\n";
  t += "# SLURM_JOB_ID of the last element is the whole array's id: name the element.\n";
  t += "element=\"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\"\n";
  t += fmt::format(
      "if [ \"$code\" -eq 130 ] && [ \"${{SLURM_RESTART_COUNT:-0}}\" -lt {} ]; then\n"
      "  # Interrupted with a checkpoint: back in the queue, where the task resumes the run. Not after\n"
      "  # an scancel (the job is COMPLETING then, RUNNING at a --signal), nor while Slurm requeues it.\n"
      "  state=$(squeue -h -j \"$element\" -o %T 2>/dev/null)\n"
      "  if [ \"$state\" = RUNNING ]; then\n"
      "    echo \"oobleck: interrupted; requeueing $element\" >&2\n"
      "    scontrol requeue \"$element\" && exit 0\n"
      "  fi\n"
      "  echo \"oobleck: interrupted; not requeued (job state '$state')\" >&2\n"
      "fi\n",
      s.max_requeues);
  t += "exit \"$code\"\n";
  return t;
}

int command_sweep_slurm(const SweepCommand& c, const Grid& grid, const std::vector<RunPoint>& points,
                        const fs::path& root) {
  const SlurmSettings settings = merged_settings(c, grid);
  const std::vector<PlannedRun> plan = plan_batch(grid.base_case, points, root, batch_options(c));
  std::vector<std::size_t> pending;
  for (std::size_t k = 0; k < plan.size(); ++k)
    if (!plan[k].command.empty()) pending.push_back(k);
  std::ostream& info = c.json ? std::cerr : std::cout;
  info << fmt::format("sweep {}: {} runs under {}, {} to run\n", grid.name, plan.size(), root.string(), pending.size());
  for (const PlannedRun& p : plan)
    if (p.command.empty()) info << fmt::format("  {:<40} {}\n", p.point.name, p.reason);
  if (pending.empty()) {
    write_sweep_table(points, root, c.skip_fraction, c.blocks);
    info << fmt::format("nothing to submit; table: {}\n", (root / "sweep.csv").string());
    return 0;
  }
  std::vector<std::string> task_options = {"--skip-fraction", toml_value_text(c.skip_fraction), "--blocks",
                                           std::to_string(c.blocks)};
  if (c.retry_failed) task_options.push_back("--retry-failed");
  if (c.rerun_changed) task_options.push_back("--rerun-changed");
  const fs::path exe = c.executable.empty() ? current_executable() : fs::absolute(c.executable);
  const fs::path script = root / "slurm" / (grid.name + ".sbatch");
  const std::string text = slurm_script(grid, settings, root, pending, exe, task_options);  // refused: no folder
  fs::create_directories(script.parent_path());
  write_file_atomically(script, text);
  fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  info << fmt::format("sbatch script: {} (array {})\n", script.string(), slurm_array_spec(pending, settings.throttle));
  if (!c.submit) {
    info << fmt::format("submit it with: sbatch {}\n", script.string());
    return 0;
  }
  const std::string job = submit(script);
  info << fmt::format("submitted: Slurm job {} ({} array tasks); watch with squeue -j {}; task output in {}\n", job,
                      pending.size(), job, (root / "slurm").string());
  if (c.json)
    std::cout
        << nlohmann::json{{"job", job}, {"script", fs::absolute(script).string()}, {"tasks", pending.size()}}.dump(2)
        << std::endl;
  return 0;
}

int command_sweep_task(const SweepCommand& c, const Grid& grid, const std::vector<RunPoint>& points,
                       const fs::path& root) {
  const std::size_t index = *c.task;
  if (index >= points.size())
    throw InputError(
        fmt::format("--task {}: the grid {} has {} points (accepted: 0 to {}); was the grid file edited "
                    "after the script was written? Write it again with --slurm",
                    index, grid.file.string(), points.size(), points.size() - 1));
  const RunPoint& point = points[index];
  const fs::path dir = fs::absolute(root / point.name).lexically_normal();
  fs::create_directories(dir);
  std::fprintf(stderr, "oobleck task %zu: run %s (%s)\n", index, point.name.c_str(), dir.c_str());
  const BatchOptions o = batch_options(c);
  int code = 0;
  {
    // From the plan to the run's end: a second task of this point (another submission) is refused.
    const ExclusiveLock lock(run_folder_lock_file(dir), fmt::format("the run folder {}", dir.string()));
    const std::vector<PlannedRun> plan = plan_batch(grid.base_case, {point}, root, o);
    if (plan.front().command.empty()) {
      std::fprintf(stderr, "oobleck task %zu: nothing to do (%s)\n", index, plan.front().reason.c_str());
    } else {
      const BatchResult result = run_batch(plan, root, o);
      code =
          result.exit_codes.front() < 0 ? 130 : result.exit_codes.front();  // < 0: an interrupt came before the start
    }
  }
  if (code == 130 || interrupt_requested()) return 130;
  // The last task to end writes the table: nothing is left to run once every run folder is finished, failed or changed.
  const std::vector<PlannedRun> left = plan_batch(grid.base_case, points, root, o);
  const auto pending = std::count_if(left.begin(), left.end(), [](const PlannedRun& p) { return !p.command.empty(); });
  if (pending == 0) {
    write_sweep_table(points, root, c.skip_fraction, c.blocks);
    std::fprintf(stderr, "oobleck task %zu: the last run of the sweep has ended; table %s\n", index,
                 (root / "sweep.csv").c_str());
  } else {
    std::fprintf(stderr, "oobleck task %zu: %ld runs of the sweep still to run or running\n", index,
                 static_cast<long>(pending));
  }
  return code;
}

}  // namespace oobleck
