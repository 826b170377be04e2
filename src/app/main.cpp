// oobleck: the command line. Parses arguments and turns exceptions into one line and
// an exit code (0 ok, 2 bad input, 3 solver failure, 130 interrupted).
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "oobleck/app/commands.hpp"
#include "oobleck/io/snapshot_export.hpp"
#include "oobleck/linalg/sparse_solver.hpp"
#include "oobleck/util/errors.hpp"
#include "oobleck/util/interrupt.hpp"

int main(int argc, char** argv) {
  using namespace oobleck;
  CLI::App app{"oobleck: dense frictional suspensions in simple shear (Seto, Mari, Morris & Denn 2013)"};
  app.set_version_flag("--version", OOBLECK_VERSION);
  app.require_subcommand(1);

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

  ExportOptions exporting;
  auto* export_cmd = app.add_subcommand("export", "snapshots for OVITO (extended XYZ) and ParaView (VTK)");
  export_cmd->add_option("run", exporting.run_file, "run.h5")->required();
  export_cmd->add_option("--format", exporting.format, "xyz | vtk | both (default xyz)");
  export_cmd->add_option("--snapshot", exporting.snapshot, "snapshot index (default: all)");
  export_cmd->add_option("--out", exporting.out_dir, "output folder (default: <run folder>/export)");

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
