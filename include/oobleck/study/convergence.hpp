// The convergence study in typed steps: the plan (a tight BDF reference, then every method by
// rtol or by dt), the analysis of the runs' records (errors against the reference, observed
// orders, the Richardson check of the reference, cost at target errors) and nothing else.
// Not the run step (study/runs.hpp) nor the files and prose (src/study/convergence_output.cpp).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "oobleck/study/runs.hpp"
#include "oobleck/study/study.hpp"
#include "oobleck/sweep/sweep.hpp"

namespace oobleck {

// One run of the plan.
struct ConvergencePoint {
  std::string method;    // "reference" for the reference run and its check
  std::string kind;      // reference | reference-check | rtol | dt
  double parameter = 0;  // the rtol or the dt
  RunPoint run;          // folder name and the study's overrides
};

struct ConvergencePlan {
  double window = 0;       // strain window
  double row_spacing = 0;  // strain between the η_r rows: every fixed step divides it
  double atol_ratio = 0, reference_rtol = 0;
  std::vector<std::string> methods;
  std::vector<double> target_errors;
  std::vector<ConvergencePoint> points;  // points[0] is the reference; the check (if any) is kind reference-check
  std::vector<std::string> notes;        // what the plan changed in the user's request (snapped steps)
};

// BDF at this multiple of the reference rtol measures the reference's own error: error ∝ rtol,
// so the reference's is the check's error / kReferenceCheckFactor.
constexpr double kReferenceCheckFactor = 10;
// A point within this factor of the reference's error estimate is at the reference floor.
constexpr double kFloorFactor = 10;
// A fixed-step point whose local order differs from the method's nominal order by more than
// this is outside the asymptotic range (trimmed from the ends of the fitted range).
constexpr double kOrderMargin = 0.3;
// A run whose η_r series is off by more than this fits the stability cliff, not the order.
constexpr double kAsymptoticError = 0.1;

// The fixed steps of the plan: empty text gives the row spacing and 4 halvings; a user's
// step that does not divide the row spacing is snapped to the largest one ≤ it that does
// (a step cut at every row mixes sizes and lowers the observed order), with a note.
std::vector<double> fixed_steps(const std::string& text, double row_spacing, std::vector<std::string>& notes);

// Throws InputError for a bad method, range or row count (before any folder is made).
void check_convergence_study(const ConvergenceStudy& s);
// The runs: the reference (BDF at reference_rtol) and its check (BDF at kReferenceCheckFactor
// × reference_rtol), both with exact force-balance solves, then per method every rtol (adaptive
// rows of the integrator table, at the case's solve tolerance) or every dt (fixed-step rows,
// exact solves: an iterative solve's residual would floor their errors).
ConvergencePlan plan_convergence(const ConvergenceStudy& s, const StudyContext& c);

// One run against the reference (NaN where unknown).
struct ConvergenceMeasurement {
  static constexpr double unknown = std::numeric_limits<double>::quiet_NaN();
  std::string status = "missing";
  double eta_error = unknown;                             // relative L2 distance of the η_r series
  double position_rms = unknown, position_max = unknown;  // final positions, minimum image, a1
  double local_order = unknown;                           // slope to the previous point of its method
  bool in_fit = false;                                    // used in its method's order fit
  std::string excluded_because;                           // why not, if it has an error
  double wall = unknown, rhs = unknown, steps = unknown, newton = unknown;
  double error_test_fails = unknown, nonlinear_fails = unknown, final_viscosity = unknown;
};

// Slopes of log error against log dt (or log rtol) over the asymptotic range.
struct ObservedOrder {
  std::string method;
  bool adaptive = false;
  double eta = ConvergenceMeasurement::unknown, position = ConvergenceMeasurement::unknown;
  int excluded = 0;         // runs with an error left out of the fit (each point says why)
  int fitted = 0;           // runs in the fit
  bool asymptotic = false;  // fixed step: every local order in the fit within kOrderMargin of nominal
};

// Richardson extrapolation of the two finest finished runs of a fixed-step method, compared with the reference.
struct RichardsonCheck {
  std::string method;
  int order_used = 0;
  double coarse_dt = 0, fine_dt = 0;
  double eta_distance = 0, finest_eta_error = 0;  // extrapolant and finest run, to the reference
  double position_distance = 0, finest_position_error = 0;
  double eta_ratio() const { return eta_distance / finest_eta_error; }
  double position_ratio() const { return position_distance / finest_position_error; }
};

// Cost per unit strain to reach one η_r error along a method's curve.
struct CostAtError {
  double target_error = 0;
  double seconds_per_strain = ConvergenceMeasurement::unknown, rhs_evals_per_strain = ConvergenceMeasurement::unknown;
  std::string bound;  // interpolated | upper (the cheapest run is already better) | not reached | no data
  bool reached() const { return bound == "interpolated" || bound == "upper"; }
};

struct ConvergenceAnalysis {
  std::size_t n = 0;  // particles and volume fraction of the reference run
  double phi = ConvergenceMeasurement::unknown;
  bool have_reference = false;  // the reference finished with a final snapshot
  // The reference's own error (the check's error / kReferenceCheckFactor; NaN without a check)
  // and the floor below which a point's error is not trusted (kFloorFactor times it).
  double reference_eta_error = ConvergenceMeasurement::unknown,
         reference_position_error = ConvergenceMeasurement::unknown;
  double eta_floor() const { return kFloorFactor * reference_eta_error; }
  double position_floor() const { return kFloorFactor * reference_position_error; }
  std::vector<ConvergenceMeasurement> points;   // as plan.points
  std::vector<ObservedOrder> orders;            // as plan.methods
  std::vector<RichardsonCheck> richardson;      // fixed-step methods with two finished runs
  std::vector<std::vector<CostAtError>> costs;  // [method of plan.methods][target of plan.target_errors]
  std::string best_method;                      // the Richardson check closest to the reference
  double best_ratio = ConvergenceMeasurement::unknown;
  bool reference_confirmed = false;  // best_ratio < 0.3: the reference is far better than the finest runs
  int failed = 0;                    // runs other than the reference that did not finish
};

// The numbers from the runs (runs[k] is plan.points[k]).
ConvergenceAnalysis analyse_convergence(const ConvergencePlan& plan, const std::vector<StudyRun>& runs);

// Cost per unit strain at `target` from (error, wall, rhs) points: interpolated in log-log
// between the first pair (in order of cost) that brackets it; an upper bound when the cheapest is better.
CostAtError cost_at_error(const std::vector<const ConvergenceMeasurement*>& points, double target, double strain);

}  // namespace oobleck
