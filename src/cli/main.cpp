// oobleck: the command line. Parses arguments and turns exceptions into one line and
// an exit code (0 ok, 2 bad input, 3 solver failure, 130 interrupted).
#include <cstdio>
#include <exception>
#include <functional>
#include <memory>
#include <vector>

#include <CLI/CLI.hpp>

#include "oobleck/cli/commands.hpp"
#include "oobleck/cli/methods_command.hpp"
#include "oobleck/integrators/registry.hpp"
#include "oobleck/io/provenance.hpp"
#include "oobleck/io/snapshot_export.hpp"
#include "oobleck/linalg/sparse_solver.hpp"
#include "oobleck/study/stepsize.hpp"
#include "oobleck/study/study.hpp"
#include "oobleck/sweep/sweep.hpp"
#include "oobleck/util/errors.hpp"
#include "oobleck/util/interrupt.hpp"

namespace {

using namespace oobleck;

// A command as parsed: its CLI11 subcommand, and what runs it once the parse is done.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

// The parse's state: the commands in the order they were added (`oobleck --help`'s) and every
// command's arguments, which each add_*_command makes for itself (CLI11 keeps pointers into
// them, so they live in main for the whole parse).
struct CommandLine {
  bool quiet = false;  // --quiet of every command with a progress line
  std::vector<Command> commands;
  std::vector<std::shared_ptr<void>> arguments;

  template <class Arguments>
  Arguments& make() {
    auto made = std::make_shared<Arguments>();
    arguments.push_back(made);
    return *made;
  }
  void add(CLI::App* app, std::function<int()> run) { commands.push_back({app, std::move(run)}); }
};

void add_run_command(CLI::App& app, CommandLine& cli) {
  RunCommand& run = cli.make<RunCommand>();
  auto* run_cmd = app.add_subcommand("run", "integrate a case; writes DIR/run.h5");
  run_cmd->add_option("case", run.case_file, "case file (TOML)")->required();
  run_cmd->add_option("--set", run.overrides, "override a case key: --set flow.shear_rate=0.1");
  run_cmd->add_option("--out", run.out_dir, "output folder (default: [output] dir, else out/<name>)");
  run_cmd->add_flag("--json", run.json, "print a JSON summary on stdout at the end");
  run_cmd->add_flag("--force", run.force, "overwrite an existing run.h5");
  run_cmd->add_flag("--quiet", cli.quiet, "no progress line");
  cli.add(run_cmd, [&run, &cli] {
    run.progress = !cli.quiet;
    return command_run(run);
  });
}

void add_evaluate_command(CLI::App& app, CommandLine& cli) {
  EvaluateCommand& evaluate = cli.make<EvaluateCommand>();
  auto* eval_cmd =
      app.add_subcommand("evaluate", "velocities, forces and stress at the initial configuration");
  eval_cmd->add_option("case", evaluate.case_file, "case file (TOML)")->required();
  eval_cmd->add_option("--set", evaluate.overrides, "override a case key");
  eval_cmd->add_flag("--json", evaluate.json, "print JSON");
  cli.add(eval_cmd, [&evaluate] { return command_evaluate(evaluate); });
}

void add_init_command(CLI::App& app, CommandLine& cli) {
  InitCommand& init = cli.make<InitCommand>();
  auto* init_cmd =
      app.add_subcommand("init", "generate a random overlap-free bidisperse configuration");
  init_cmd->add_option("--n", init.n, "number of particles")->required();
  init_cmd->add_option("--phi", init.phi, "volume fraction")->required();
  init_cmd->add_option("--size-ratio", init.size_ratio, "a2/a1 (default 1.4)");
  init_cmd->add_option("--seed", init.seed, "random seed (default 1)");
  init_cmd->add_option("--box", init.box, "cubic | slab (default cubic)");
  init_cmd->add_option("--min-gap", init.min_gap, "smallest surface gap, a1 units (default 1e-3)");
  init_cmd->add_option("--out", init.out, "output file: .h5 (HDF5) or .dat (LF_DEM text)")->required();
  cli.add(init_cmd, [&init] { return command_init(init); });
}

void add_restart_command(CLI::App& app, CommandLine& cli) {
  RestartCommand& restart = cli.make<RestartCommand>();
  auto* restart_cmd = app.add_subcommand("restart", "continue a run from its last checkpoint");
  restart_cmd->add_option("run", restart.run_file, "run.h5")->required();
  restart_cmd->add_option("--strain", restart.strain, "new total strain of the run");
  restart_cmd->add_option("--time", restart.time, "new total time of the run (run.time, units 1/rate)");
  restart_cmd->add_option("--set", restart.overrides, "change a case key for the continuation (not bit-identical then)");
  restart_cmd->add_flag("--json", restart.json, "print a JSON summary at the end");
  restart_cmd->add_flag("--quiet", cli.quiet, "no progress line");
  cli.add(restart_cmd, [&restart, &cli] {
    restart.progress = !cli.quiet;
    return command_restart(restart);
  });
}

void add_info_command(CLI::App& app, CommandLine& cli) {
  InfoCommand& info = cli.make<InfoCommand>();
  auto* info_cmd = app.add_subcommand("info", "summary of a finished or partial run");
  info_cmd->add_option("run", info.run_file, "run.h5")->required();
  info_cmd->add_flag("--json", info.json, "print JSON");
  cli.add(info_cmd, [&info] { return command_info(info); });
}

void add_summarize_command(CLI::App& app, CommandLine& cli) {
  SummarizeCommand& summarize = cli.make<SummarizeCommand>();
  auto* cmd = app.add_subcommand("summarize", "rewrite run files' steady means (/summary) over another window");
  cmd->add_option("runs", summarize.run_files, "run.h5 files or their folders")->required();
  cmd->add_option("--skip-fraction", summarize.skip_fraction, "transient fraction dropped from the means (default 0.5)");
  cmd->add_option("--blocks", summarize.blocks, "blocks for the standard errors (default 8)");
  cli.add(cmd, [&summarize] { return command_summarize(summarize); });
}

void add_methods_command(CLI::App& app, CommandLine& cli) {
  bool& json = cli.make<bool>();
  auto* methods_cmd =
      app.add_subcommand("methods", "the integrators: name, kind, step keys, events, form, description");
  methods_cmd->add_flag("--json", json,
                        "print the table as a JSON array (what study.json's \"integrators\" holds)");
  cli.add(methods_cmd, [&json] { return command_methods(json); });
}

void add_export_command(CLI::App& app, CommandLine& cli) {
  ExportOptions& exporting = cli.make<ExportOptions>();
  auto* export_cmd =
      app.add_subcommand("export", "snapshots for OVITO (extended XYZ) and ParaView (VTK)");
  export_cmd->add_option("run", exporting.run_file, "run.h5")->required();
  export_cmd->add_option("--format", exporting.format,
                         "xyz | vtk (legacy ASCII) | vtp (XML binary) | both (xyz, vtk) | all (xyz, vtp); default xyz");
  export_cmd->add_option("--snapshot", exporting.snapshot, "snapshot index (default: all)");
  export_cmd->add_option("--out", exporting.out_dir, "output folder (default: <run folder>/export)");
  cli.add(export_cmd, [&exporting] { return command_export(exporting); });
}

// Slurm job arrays (docs/cluster.md): the script, its submission, the sbatch resources, and the array task.
void add_sweep_slurm_options(CLI::App* sweep_cmd, SweepCommand& sweep) {
  const std::string group = "Slurm (docs/cluster.md)";
  sweep_cmd->add_flag("--slurm", sweep.slurm, "write ROOT/slurm/<name>.sbatch: one array task per pending run")->group(group);
  sweep_cmd->add_flag("--submit", sweep.submit, "--slurm, then submit the script with sbatch (prints the job id)")->group(group);
  const std::vector<std::pair<std::string, std::string>> resources = {
      {"time", "time limit per run (sbatch --time; [slurm] time)"},
      {"mem", "memory per run (sbatch --mem; [slurm] mem)"},
      {"cpus-per-task", "CPUs per run, its solver threads (default 1; [slurm] cpus_per_task)"},
      {"partition", "partition (sbatch --partition; [slurm] partition)"},
      {"account", "account (sbatch --account; [slurm] account)"},
      {"throttle", "at most K runs at once (--array=...%K; [slurm] throttle)"},
      {"signal-seconds", "SIGTERM this long before the time limit (default 300; [slurm] signal_seconds)"},
      {"max-requeues", "requeues of an interrupted run (default 20; [slurm] max_requeues)"}};
  for (const auto& [key, help] : resources)
    sweep_cmd
        ->add_option_function<std::string>(
            "--" + key, [&sweep, key = key](const std::string& v) { sweep.slurm_settings.emplace_back(key, v); }, help)
        ->group(group);
  // What an array task runs (written into the script, not typed): grid point I.
  sweep_cmd->add_option("--task", sweep.task, "run grid point I as a Slurm array task")->group("");
}

void add_sweep_command(CLI::App& app, CommandLine& cli) {
  SweepCommand& sweep = cli.make<SweepCommand>();
  auto* sweep_cmd =
      app.add_subcommand("sweep", "run a grid of cases with K worker processes; writes ROOT/sweep.csv");
  sweep_cmd->add_option("grid", sweep.grid_file, "grid file (TOML: base case, [grid] lists of values; cases/prl2013/README.md)")
      ->required();
  sweep_cmd->add_option("--jobs,-j", sweep.jobs, "worker processes (default: one per core)");
  sweep_cmd->add_option("--out", sweep.out_root, "output root (default: the grid's out, else out/<grid name>)");
  sweep_cmd->add_flag("--dry-run", sweep.dry_run, "list the runs and what would be done; run nothing");
  sweep_cmd->add_flag("--collect-only", sweep.collect_only, "run nothing; collect ROOT/sweep.csv from the run files present");
  sweep_cmd->add_flag("--retry-failed", sweep.retry_failed, "start failed runs again from scratch");
  sweep_cmd->add_flag("--rerun-changed", sweep.rerun_changed, "start again runs whose stored case differs from the grid's");
  sweep_cmd->add_option("--skip-fraction", sweep.skip_fraction, "transient fraction dropped from the means (default 0.5)");
  sweep_cmd->add_option("--blocks", sweep.blocks, "blocks for the standard errors (default 8)");
  sweep_cmd->add_flag("--json", sweep.json, "print the table as JSON on stdout (the summary goes to stderr)");
  sweep_cmd->add_flag("--quiet", cli.quiet, "no line per run on stderr");
  add_sweep_slurm_options(sweep_cmd, sweep);
  cli.add(sweep_cmd, [&sweep, &cli] {
    sweep.progress = !cli.quiet;
    return command_sweep(sweep);
  });
}

// The options every study shares (case, overrides, output, workers, window, statistics).
void add_study_options(CLI::App* cmd, StudyOptions& o, bool& quiet) {
  cmd->add_option("case", o.case_file, "case file (TOML)")->required();
  cmd->add_option("--set", o.overrides, "override a case key for every run");
  cmd->add_option("--out", o.out_dir, "output folder (default: out/study-<kind>-<case name>)");
  cmd->add_option("--jobs,-j", o.jobs, "worker processes (default 1; timings are fair with jobs <= cores)");
  cmd->add_option("--strain", o.strain, "strain window (default: the case's run.strain)");
  cmd->add_option("--initial", o.initial_run, "start every run from this run.h5's last snapshot (e.g. a thickened state)");
  cmd->add_option("--skip-fraction", o.skip_fraction, "transient fraction dropped from steady means (default 0.5)");
  cmd->add_option("--blocks", o.blocks, "blocks for the standard errors (default 8)");
  cmd->add_flag("--rerun", o.rerun, "run everything again (default: reuse finished runs of the same case)");
  cmd->add_flag("--no-plot", [&o](std::int64_t) { o.plot = false; }, "no figure (no Python)");
  cmd->add_flag("--json", o.json, "print the result as one JSON object on stdout (the summary goes to stderr)");
  cmd->add_flag("--quiet", quiet, "no line per run on stderr");
}

void add_convergence_study(CLI::App* study_cmd, CommandLine& cli, const std::string& every_method) {
  ConvergenceStudy& convergence = cli.make<ConvergenceStudy>();
  auto* convergence_cmd =
      study_cmd->add_subcommand("convergence", "errors, observed orders and work-precision of the integrators");
  add_study_options(convergence_cmd, convergence.options, cli.quiet);
  convergence_cmd
      ->add_option("--methods", convergence.methods, "comma-separated (default: every one, " + every_method + ")")
      ->delimiter(',');
  convergence_cmd->add_option("--rtol", convergence.rtol, "adaptive tolerances: a:b every decade from a to b, or a list (default 1e-3:1e-8)");
  convergence_cmd->add_option("--dt", convergence.dt, "fixed steps: a:b halving from a to b, or a list, snapped to divide the row spacing (default: the row spacing and 4 halvings)");
  convergence_cmd->add_option("--reference-rtol", convergence.reference_rtol, "reference BDF rtol (default: smallest rtol / 100, at most 1e-12 with fixed-step methods)");
  convergence_cmd->add_option("--atol-ratio", convergence.atol_ratio, "atol = ratio x rtol (default: the case's atol/rtol)");
  convergence_cmd->add_option("--rows", convergence.rows, "rows of the eta_r series over the window (default 20)");
  convergence_cmd->add_option("--target-errors", convergence.target_errors, "eta_r errors for the cost table (default 0.01,0.001)")
      ->delimiter(',');
  cli.add(convergence_cmd, [&convergence, &cli] {
    convergence.options.progress = !cli.quiet;
    return command_study_convergence(convergence);
  });
}

void add_stiffness_study(CLI::App* study_cmd, CommandLine& cli) {
  StiffnessStudy& stiffness = cli.make<StiffnessStudy>();
  auto* stiffness_cmd =
      study_cmd->add_subcommand("stiffness", "steady state against k_n (k_t scaled with it)");
  add_study_options(stiffness_cmd, stiffness.options, cli.quiet);
  stiffness_cmd->add_option("--kn-scale", stiffness.kn_scale, "factors on k_n and k_t (default 0.5,1,1.5,2,4)");
  stiffness_cmd->add_option("--snapshots", stiffness.snapshots, "snapshots over the window, for contact overlaps (default 20)");
  cli.add(stiffness_cmd, [&stiffness, &cli] {
    stiffness.options.progress = !cli.quiet;
    return command_study_stiffness(stiffness);
  });
}

void add_crosscheck_study(CLI::App* study_cmd, CommandLine& cli, const std::string& every_method) {
  CrosscheckStudy& crosscheck = cli.make<CrosscheckStudy>();
  auto* crosscheck_cmd =
      study_cmd->add_subcommand("crosscheck", "two integrators on one case: divergence and steady agreement");
  add_study_options(crosscheck_cmd, crosscheck.options, cli.quiet);
  crosscheck_cmd->add_option("--reference", crosscheck.reference,
                             "reference method (default bdf; one of " + every_method + ")");
  crosscheck_cmd->add_option("--against", crosscheck.against, "method checked (default predictor-corrector)");
  crosscheck_cmd->add_option("--disp-max", crosscheck.disp_max, "LF_DEM adaptive step rule for the fixed-step method");
  crosscheck_cmd->add_option("--dt", crosscheck.dt, "fixed step for the fixed-step method");
  crosscheck_cmd->add_option("--rtol", crosscheck.rtol, "rtol for the adaptive method(s)");
  crosscheck_cmd->add_option("--snapshots", crosscheck.snapshots, "strains at which positions are compared (default 50)");
  crosscheck_cmd->add_option("--sigmas", crosscheck.agreement_sigmas, "agreement threshold in standard errors (default 2)");
  cli.add(crosscheck_cmd, [&crosscheck, &cli] {
    crosscheck.options.progress = !cli.quiet;
    return command_study_crosscheck(crosscheck);
  });
}

void add_stepsize_study(CLI::App* study_cmd, CommandLine& cli) {
  StepsizeStudy& st = cli.make<StepsizeStudy>();
  auto* cmd = study_cmd->add_subcommand(
      "stepsize", "BDF and a fixed-step method at several disp_max: departure from the converged run, thickening");
  add_study_options(cmd, st.options, cli.quiet);
  cmd->add_option("--disp-max", st.disp_max, "disp_max values of the fixed-step runs (default 1e-3,3e-4,1e-4)");
  cmd->add_option("--fixed-method", st.fixed_method, "the fixed-step method (default predictor-corrector)");
  cmd->add_option("--fixed-schemes", st.fixed_schemes,
                  "integrator.scheme of the fixed-step runs: lfdem or oobleck, each at every --disp-max or as "
                  "SCHEME:D[/D...] (default lfdem,oobleck:1e-3)");
  cmd->add_flag("--stability-cap", st.stability_cap,
               "keep the fixed-step runs' stability cap (default: LF_DEM's plain dt = disp_max / max speed)");
  cmd->add_option("--rtol", st.rtol, "the BDF run's rtol (default 1e-3)");
  cmd->add_option("--reference-rtol", st.reference_rtol, "the reference: BDF at this rtol (default: rtol / 10)");
  cmd->add_flag("--reference-finest", st.reference_finest, "the reference: the fixed-step run at the smallest disp_max");
  cmd->add_option("--threshold", st.departure_threshold, "departure: relative η_r difference above this (default 0.1)");
  cmd->add_option("--sustain", st.departure_sustain, "... at every row over this strain (default 0.02)");
  cmd->add_option("--thick-eta", st.thickened_eta, "thickened: late mean η_r above this (default 80)");
  cmd->add_option("--thick-z", st.thickened_contacts, "... or late mean contacts per particle above this (default 2)");
  cmd->add_option("--lfdem", st.lfdem_files, "LF_DEM data_*.dat series to draw with the runs");
  cli.add(cmd, [&st, &cli] {
    st.options.progress = !cli.quiet;
    return command_study_stepsize(st);
  });
}

void add_study_commands(CLI::App& app, CommandLine& cli) {
  const std::string every_method = integrator_names_where([](const IntegratorRow&) { return true; });
  auto* study_cmd = app.add_subcommand("study", "studies: convergence, stiffness, crosscheck, stepsize (table, figure, conclusion)");
  study_cmd->require_subcommand(1);
  add_convergence_study(study_cmd, cli, every_method);
  add_stiffness_study(study_cmd, cli);
  add_crosscheck_study(study_cmd, cli, every_method);
  add_stepsize_study(study_cmd, cli);
}

// Every command, in the order `oobleck --help` lists them.
void add_commands(CLI::App& app, CommandLine& cli) {
  add_run_command(app, cli);
  add_evaluate_command(app, cli);
  add_init_command(app, cli);
  add_restart_command(app, cli);
  add_info_command(app, cli);
  add_summarize_command(app, cli);
  add_methods_command(app, cli);
  add_export_command(app, cli);
  add_sweep_command(app, cli);
  add_study_commands(app, cli);
}

// Runs the command that was parsed; its exit code (0 when none matched).
int run_parsed_command(const CommandLine& cli) {
  for (const Command& command : cli.commands)
    if (*command.app) return command.run();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // First: a SIGTERM during start-up (CLI parsing, solver set-up) killed us with 143, not 130.
  install_interrupt_handlers();
  CLI::App app{"oobleck: dense frictional suspensions in simple shear (Seto, Mari, Morris & Denn 2013)"};
  app.set_version_flag("--version", OOBLECK_VERSION);
  app.require_subcommand(1);
  app.footer("Integrators (integrator.method = NAME; kind, step keys, events, form):\n" + integrator_table_text());
  CommandLine cli;
  add_commands(app, cli);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  cap_solver_threads(solver_threads());
  set_command_line(argc, argv);  // what every run file's provenance records
  if (interrupt_requested()) {  // before the command began: nothing was written
    std::fprintf(stderr, "oobleck: interrupted before the command started; nothing was written\n");
    return 130;
  }
  try {
    return run_parsed_command(cli);
  } catch (const InputError& e) {
    std::fprintf(stderr, "oobleck: %s\n", e.what());
    return 2;
  } catch (const SolverError& e) {
    std::fprintf(stderr, "oobleck: solver failure: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "oobleck: error: %s\n", e.what());
    return 3;
  }
}
