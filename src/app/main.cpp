// oobleck: the command line. Parses arguments and turns exceptions into one line and
// an exit code (0 ok, 2 bad input, 3 solver failure, 130 interrupted).
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "oobleck/app/commands.hpp"
#include "oobleck/app/methods_command.hpp"
#include "oobleck/app/study.hpp"
#include "oobleck/app/sweep.hpp"
#include "oobleck/integrators/registry.hpp"
#include "oobleck/io/snapshot_export.hpp"
#include "oobleck/linalg/sparse_solver.hpp"
#include "oobleck/util/errors.hpp"
#include "oobleck/util/interrupt.hpp"

int main(int argc, char** argv) {
  using namespace oobleck;
  CLI::App app{"oobleck: dense frictional suspensions in simple shear (Seto, Mari, Morris & Denn 2013)"};
  app.set_version_flag("--version", OOBLECK_VERSION);
  app.require_subcommand(1);
  app.footer("Integrators (integrator.method = NAME; kind, step keys, events, form):\n" + integrator_table_text());
  const std::string every_method = integrator_names_where([](const IntegratorRow&) { return true; });

  RunCommand run;
  auto* run_cmd = app.add_subcommand("run", "integrate a case; writes DIR/run.h5");
  run_cmd->add_option("case", run.case_file, "case file (TOML)")->required();
  run_cmd->add_option("--set", run.overrides, "override a case key: --set flow.shear_rate=0.1");
  run_cmd->add_option("--out", run.out_dir, "output folder (default: [output] dir, else out/<name>)");
  run_cmd->add_flag("--json", run.json, "print a JSON summary on stdout at the end");
  run_cmd->add_flag("--force", run.force, "overwrite an existing run.h5");
  bool quiet = false;
  run_cmd->add_flag("--quiet", quiet, "no progress line");

  EvaluateCommand evaluate;
  auto* eval_cmd = app.add_subcommand("evaluate", "velocities, forces and stress at the initial configuration");
  eval_cmd->add_option("case", evaluate.case_file, "case file (TOML)")->required();
  eval_cmd->add_option("--set", evaluate.overrides, "override a case key");
  eval_cmd->add_flag("--json", evaluate.json, "print JSON");

  InitCommand init;
  auto* init_cmd = app.add_subcommand("init", "generate a random overlap-free bidisperse configuration");
  init_cmd->add_option("--n", init.n, "number of particles")->required();
  init_cmd->add_option("--phi", init.phi, "volume fraction")->required();
  init_cmd->add_option("--size-ratio", init.size_ratio, "a2/a1 (default 1.4)");
  init_cmd->add_option("--seed", init.seed, "random seed (default 1)");
  init_cmd->add_option("--box", init.box, "cubic | slab (default cubic)");
  init_cmd->add_option("--min-gap", init.min_gap, "smallest surface gap, a1 units (default 1e-3)");
  init_cmd->add_option("--out", init.out, "output file: .h5 (HDF5) or .dat (LF_DEM text)")->required();

  RestartCommand restart;
  auto* restart_cmd = app.add_subcommand("restart", "continue a run from its last checkpoint");
  restart_cmd->add_option("run", restart.run_file, "run.h5")->required();
  restart_cmd->add_option("--strain", restart.strain, "new total strain of the run");
  restart_cmd->add_option("--set", restart.overrides, "change a case key for the continuation (not bit-identical then)");
  restart_cmd->add_flag("--json", restart.json, "print a JSON summary at the end");
  restart_cmd->add_flag("--quiet", quiet, "no progress line");

  InfoCommand info;
  auto* info_cmd = app.add_subcommand("info", "summary of a finished or partial run");
  info_cmd->add_option("run", info.run_file, "run.h5")->required();
  info_cmd->add_flag("--json", info.json, "print JSON");

  bool methods_json = false;
  auto* methods_cmd =
      app.add_subcommand("methods", "the integrators: name, kind, step keys, events, form, description");
  methods_cmd->add_flag("--json", methods_json,
                        "print the table as a JSON array (what study.json's \"integrators\" holds)");

  ExportOptions exporting;
  auto* export_cmd = app.add_subcommand("export", "snapshots for OVITO (extended XYZ) and ParaView (VTK)");
  export_cmd->add_option("run", exporting.run_file, "run.h5")->required();
  export_cmd->add_option("--format", exporting.format, "xyz | vtk | both (default xyz)");
  export_cmd->add_option("--snapshot", exporting.snapshot, "snapshot index (default: all)");
  export_cmd->add_option("--out", exporting.out_dir, "output folder (default: <run folder>/export)");

  SweepCommand sweep;
  auto* sweep_cmd = app.add_subcommand("sweep", "run a grid of cases with K worker processes; writes ROOT/sweep.csv");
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
  sweep_cmd->add_flag("--quiet", quiet, "no line per run on stderr");

  auto* study_cmd = app.add_subcommand("study", "studies: convergence, stiffness, crosscheck (table, figure, conclusion)");
  study_cmd->require_subcommand(1);
  auto study_options = [&](CLI::App* cmd, StudyOptions& o) {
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
  };
  ConvergenceStudy convergence;
  auto* convergence_cmd = study_cmd->add_subcommand("convergence", "errors, observed orders and work-precision of the integrators");
  study_options(convergence_cmd, convergence.options);
  convergence_cmd
      ->add_option("--methods", convergence.methods, "comma-separated (default: every one, " + every_method + ")")
      ->delimiter(',');
  convergence_cmd->add_option("--rtol", convergence.rtol, "adaptive tolerances: a:b every decade from a to b, or a list (default 1e-3:1e-8)");
  convergence_cmd->add_option("--dt", convergence.dt, "fixed steps: a:b halving from a to b, or a list (default 4e-4:2.5e-5)");
  convergence_cmd->add_option("--reference-rtol", convergence.reference_rtol, "reference BDF rtol (default: smallest rtol / 100)");
  convergence_cmd->add_option("--atol-ratio", convergence.atol_ratio, "atol = ratio x rtol (default: the case's atol/rtol)");
  convergence_cmd->add_option("--rows", convergence.rows, "rows of the eta_r series over the window (default 20)");
  convergence_cmd->add_option("--target-errors", convergence.target_errors, "eta_r errors for the cost table (default 0.01,0.001)")
      ->delimiter(',');
  StiffnessStudy stiffness;
  auto* stiffness_cmd = study_cmd->add_subcommand("stiffness", "steady state against k_n (k_t scaled with it)");
  study_options(stiffness_cmd, stiffness.options);
  stiffness_cmd->add_option("--kn-scale", stiffness.kn_scale, "factors on k_n and k_t (default 0.5,1,1.5,2,4)");
  stiffness_cmd->add_option("--snapshots", stiffness.snapshots, "snapshots over the window, for contact overlaps (default 20)");
  CrosscheckStudy crosscheck;
  auto* crosscheck_cmd = study_cmd->add_subcommand("crosscheck", "two integrators on one case: divergence and steady agreement");
  study_options(crosscheck_cmd, crosscheck.options);
  crosscheck_cmd->add_option("--reference", crosscheck.reference,
                             "reference method (default bdf; one of " + every_method + ")");
  crosscheck_cmd->add_option("--against", crosscheck.against, "method checked (default predictor-corrector)");
  crosscheck_cmd->add_option("--disp-max", crosscheck.disp_max, "LF_DEM adaptive step rule for the fixed-step method");
  crosscheck_cmd->add_option("--dt", crosscheck.dt, "fixed step for the fixed-step method");
  crosscheck_cmd->add_option("--rtol", crosscheck.rtol, "rtol for the adaptive method(s)");
  crosscheck_cmd->add_option("--snapshots", crosscheck.snapshots, "strains at which positions are compared (default 50)");
  crosscheck_cmd->add_option("--sigmas", crosscheck.agreement_sigmas, "agreement threshold in standard errors (default 2)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  cap_solver_threads(solver_threads());
  install_interrupt_handlers();
  try {
    if (*run_cmd) {
      run.progress = !quiet;
      return command_run(run);
    }
    if (*eval_cmd) return command_evaluate(evaluate);
    if (*init_cmd) return command_init(init);
    if (*restart_cmd) {
      restart.progress = !quiet;
      return command_restart(restart);
    }
    if (*info_cmd) return command_info(info);
    if (*export_cmd) return command_export(exporting);
    if (*methods_cmd) return command_methods(methods_json);
    if (*sweep_cmd) {
      sweep.progress = !quiet;
      return command_sweep(sweep);
    }
    if (*convergence_cmd) {
      convergence.options.progress = !quiet;
      return command_study_convergence(convergence);
    }
    if (*stiffness_cmd) {
      stiffness.options.progress = !quiet;
      return command_study_stiffness(stiffness);
    }
    if (*crosscheck_cmd) {
      crosscheck.options.progress = !quiet;
      return command_study_crosscheck(crosscheck);
    }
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
  return 0;
}
