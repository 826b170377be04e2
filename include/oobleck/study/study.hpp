// Studies as commands: convergence (orders, work-precision), stiffness (k_n dependence of the
// steady state) and crosscheck (two integrators on one case): their options and entry points.
// Each study is a typed plan, a run step over the sweep machinery, a typed analysis and writers
// (study/runs.hpp, convergence.hpp, stiffness.hpp, crosscheck.hpp); it writes
// DIR/study.csv, study.json, summary.txt and (through analysis/study_plots.py) study.png/.pdf.
// Not the batch machinery (sweep/sweep.hpp) nor the plotting (analysis/study_plots.py).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace oobleck {

// What every study takes.
struct StudyOptions {
  std::filesystem::path case_file;
  std::vector<std::string> overrides;  // --set KEY=VALUE on the case, before the study's own
  std::filesystem::path out_dir;       // empty: out/study-<kind>-<case name>
  int jobs = 1;                        // worker processes (timings are fair only with jobs ≤ cores)
  std::optional<double> strain;        // strain window (default: the case's run.strain)
  std::filesystem::path initial_run;   // start from this run file's last snapshot (stretches start at zero)
  bool json = false;                   // print the result object on stdout (the summary goes to stderr)
  bool rerun = false;                  // run everything again (default: reuse finished runs with the same case)
  bool plot = true;                    // make study.png/.pdf with /usr/bin/python3
  bool progress = true;                // a line per run on stderr
  std::filesystem::path executable;    // the oobleck binary for the workers (empty: this executable)
  double skip_fraction = 0.5;          // steady means: transient dropped
  int blocks = 8;                      //               block averages
};

// The names of every row of the integrator table (integrators/registry.hpp), in its order.
std::vector<std::string> every_integrator_name();

// Every method from the same initial state over the strain window; errors of the final
// positions (minimum image) and of the η_r series against a BDF reference at a far tighter
// tolerance (checked by Richardson extrapolation of the fixed-step runs); observed orders
// (slope of log error against log dt, or log rtol for the adaptive methods); work-precision.
struct ConvergenceStudy {
  StudyOptions options;
  std::vector<std::string> methods = every_integrator_name();  // adaptive rows by rtol, fixed-step rows by dt
  std::string rtol = "1e-3:1e-8";                              // a:b = every decade from a to b; or a list "1e-3,1e-5"
  std::string dt;                                              // a:b halving, or a list; empty: the row spacing
                                                               // and 4 halvings (steps snapped to divide the rows)
  std::optional<double> reference_rtol;              // default: smallest rtol / 100, ≤ 1e-12 with fixed steps
  std::optional<double> atol_ratio;                  // atol = ratio × rtol (default: the case's atol/rtol)
  int rows = 20;                                     // time-series rows over the window (the η_r series)
  std::vector<double> target_errors = {1e-2, 1e-3};  // cost per unit strain at these η_r errors
};

// The steady state against k_n (k_t scaled with it): η_r, overlaps, contacts, friction.
struct StiffnessStudy {
  StudyOptions options;
  std::string kn_scale = "0.5,1,1.5,2,4";
  int snapshots = 20;  // snapshots over the window (mean contact overlap from the steady ones)
};

// Two integrators on one case: divergence of the trajectories with strain and agreement of
// the steady statistics within their error bars.
struct CrosscheckStudy {
  StudyOptions options;
  std::string reference = "bdf", against = "predictor-corrector";
  std::optional<double> disp_max, dt, rtol;  // for the fixed-step (disp_max, dt) or adaptive (rtol) runs
  int snapshots = 50;                        // divergence sampled at this many strains
  double agreement_sigmas = 2;               // steady means agree if |a − b| ≤ this × combined error
};

// Each runs the study, writes its files and returns the result object (what --json prints).
nlohmann::json run_convergence_study(const ConvergenceStudy& s);
nlohmann::json run_stiffness_study(const StiffnessStudy& s);
nlohmann::json run_crosscheck_study(const CrosscheckStudy& s);

// The commands: run the study, print the summary (stdout, or stderr with --json) and the
// JSON object with --json. Exit code 0, 3 if a run failed, 130 if interrupted, 2 bad input.
int command_study_convergence(const ConvergenceStudy& s);
int command_study_stiffness(const StiffnessStudy& s);
int command_study_crosscheck(const CrosscheckStudy& s);

// "a:b" as decades (a, a/10, ... ≥ b) or as halvings (a, a/2, ... ≥ b), or a comma list.
std::vector<double> parse_decades(const std::string& text, const std::string& option);
std::vector<double> parse_halvings(const std::string& text, const std::string& option);
std::vector<double> parse_number_list(const std::string& text, const std::string& option);

// Least-squares slope of log y against log x over the points with x, y > 0 (NaN if < 2).
double log_log_slope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace oobleck
