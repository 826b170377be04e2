// The oobleck subcommands (run, evaluate, init, restart, info) as functions returning
// exit codes, so tests can call them in-process. Not argument parsing (src/cli/main.cpp).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace oobleck {

struct RunCommand {
  std::filesystem::path case_file;
  std::vector<std::string> overrides;
  std::filesystem::path out_dir;  // empty: [output] dir, else out/<name>
  bool json = false, force = false, progress = true;
};
int command_run(const RunCommand& c);

struct EvaluateCommand {
  std::filesystem::path case_file;
  std::vector<std::string> overrides;
  bool json = false;
};
int command_evaluate(const EvaluateCommand& c);

struct InitCommand {
  int n = 0;
  double phi = 0, size_ratio = 1.4, min_gap = 1e-3;
  unsigned seed = 1;
  std::string box = "cubic";
  std::filesystem::path out;
};
int command_init(const InitCommand& c);

struct RestartCommand {
  std::filesystem::path run_file;
  std::optional<double> strain;
  std::optional<double> time;  // new run.time (units 1/rate)
  std::vector<std::string> overrides;
  bool json = false, progress = true;
};
int command_restart(const RestartCommand& c);

struct InfoCommand {
  std::filesystem::path run_file;
  bool json = false;
};
int command_info(const InfoCommand& c);

// `oobleck summarize`: rewrites each run file's steady summary (/summary, what analysis/ reads)
// over this window, or adds it to a file from before it; the series are not touched.
struct SummarizeCommand {
  std::vector<std::filesystem::path> run_files;  // run.h5 or its folder
  double skip_fraction = 0.5;
  int blocks = 8;
};
int command_summarize(const SummarizeCommand& c);

// `oobleck export`: snapshots of a run file as visualization files in out_dir.
struct ExportOptions {
  std::filesystem::path run_file;
  std::filesystem::path out_dir;  // created if absent; empty: <run file's directory>/export
  std::string format = "xyz";     // xyz | vtk | vtp | both (xyz and vtk) | all (xyz and vtp)
  std::optional<int> snapshot;    // index 0..N-1; absent: all snapshots
};

// Reads the run file, validates the options (InputError: unknown format, snapshot index out
// of range, a run file without snapshots), and writes into out_dir
//   xyz, one snapshot k:  snapshot_<k>.xyz
//   xyz, all snapshots:   trajectory.xyz (one frame per snapshot, OVITO reads it as an animation)
//   vtk, each snapshot k: snapshot_<k>_{particles,contacts,cell}.vtk (legacy ASCII), and with
//                         all snapshots {particles,contacts,cell}.vtk.series (strain as time)
//   vtp, each snapshot k: snapshot_<k>_{particles,contacts,cell}.vtp (XML, appended raw binary),
//                         and with all snapshots {particles,contacts,cell}.pvd (strain as time)
// Prints one line per file written to stdout and returns 0.
int command_export(const ExportOptions& options);

// Where a case's run goes: --out, else [output] dir, else out/<name> (relative to cwd).
std::filesystem::path run_directory(const std::filesystem::path& out, const std::filesystem::path& case_dir,
                                    const std::string& name);

}  // namespace oobleck
