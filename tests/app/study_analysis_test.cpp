// The studies' analysis steps on hand-made run records, no simulation: errors with a known
// order give that order, the Richardson extrapolant of exact first-order data lands on the
// reference, points at the reference floor or off the nominal order are left out of the fit (and
// say why), the cost at an error is interpolated on a known work-precision line, an exponential
// divergence gives its rate, a shifted steady mean is a disagreement, a √k_n viscosity a
// stiffness-dependent branch.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "oobleck/study/convergence.hpp"
#include "oobleck/study/crosscheck.hpp"
#include "oobleck/study/stiffness.hpp"

using namespace oobleck;

namespace {

// A finished run whose series has these columns at these strains.
RunRecord record(const std::vector<double>& strain, const std::map<std::string, std::vector<double>>& columns) {
  RunRecord r;
  r.status = "finished";
  r.series.add_column("strain", "1");
  for (const auto& [name, values] : columns) r.series.add_column(name, "1");
  for (std::size_t k = 0; k < strain.size(); ++k) {
    std::map<std::string, double> row = {{"strain", strain[k]}};
    for (const auto& [name, values] : columns) row[name] = values[k];
    r.series.append(row);
  }
  r.start_strain = 0;
  r.end_strain = strain.back();
  return r;
}

// A snapshot of unit spheres in a box of side 10.
Snapshot snapshot(double strain, const std::vector<Vec3>& positions) {
  Snapshot s;
  s.strain = strain;
  s.configuration.box = Box(10, 10, 10);
  s.configuration.positions = positions;
  s.configuration.radii.assign(positions.size(), 1.0);
  return s;
}

StudyRun study_run(const std::string& name, RunRecord r) { return StudyRun{name, std::move(r), 0}; }

ConvergencePoint convergence_point(const std::string& method, const std::string& kind, double parameter) {
  ConvergencePoint p;
  p.method = method, p.kind = kind, p.parameter = parameter, p.run.name = method + std::to_string(parameter);
  return p;
}

// Euler at dt with η_r = 2 (1 + 0.1 dt) and one sphere displaced by dt: errors exactly 0.1 dt
// and dt; wall seconds 1e-5/dt, so the cost is 1e-6 / error.
StudyRun euler_run(double dt) {
  RunRecord r = record({0, 0.5, 1}, {{"viscosity", std::vector<double>(3, 2 * (1 + 0.1 * dt))}});
  r.snapshots = {snapshot(1, {Vec3(1 + dt, 1, 1)})};
  r.initial = r.snapshots.front().configuration;
  r.stats.wall_seconds = 1e-5 / dt;
  r.stats.rhs_evals = static_cast<long>(std::lround(1 / dt));
  return study_run("euler", r);
}

// A fixed-step run at dt with these η_r and position errors against the reference of
// exact_first_order_errors_give_order_one (η_r = 2, one sphere at (1, 1, 1)).
StudyRun run_with_errors(const std::string& method, double dt, double eta_error, double position_error) {
  RunRecord r = record({0, 0.5, 1}, {{"viscosity", std::vector<double>(3, 2 * (1 + eta_error))}});
  r.snapshots = {snapshot(1, {Vec3(1 + position_error, 1, 1)})};
  r.initial = r.snapshots.front().configuration;
  r.stats.wall_seconds = 1e-5 / dt;
  r.stats.rhs_evals = static_cast<long>(std::lround(1 / dt));
  return study_run(method, r);
}

RunRecord exact_reference() {
  RunRecord reference = record({0, 0.5, 1}, {{"viscosity", {2, 2, 2}}});
  reference.snapshots = {snapshot(1, {Vec3(1, 1, 1)})};
  reference.initial = reference.snapshots.front().configuration;
  return reference;
}

}  // namespace

TEST(ConvergencePlan, default_steps_divide_the_row_spacing_and_user_steps_are_snapped_to_divide_it) {
  std::vector<std::string> notes;
  const double rows = 2.5e-4;  // the n = 200 case: strain 0.005 over 20 rows
  const std::vector<double> steps = fixed_steps("", rows, notes);
  EXPECT_EQ(steps, (std::vector<double>{2.5e-4, 1.25e-4, 6.25e-5, 3.125e-5, 1.5625e-5}));
  for (double dt : steps) EXPECT_NEAR(rows / dt, std::round(rows / dt), 1e-9) << dt;
  EXPECT_TRUE(notes.empty());
  // The old default 4e-4:2.5e-5: 4e-4 and 2e-4 and 1e-4 would be cut at every row (steps of mixed sizes).
  const std::vector<double> snapped = fixed_steps("4e-4:2.5e-5", rows, notes);
  ASSERT_EQ(snapped.size(), 5u);
  EXPECT_DOUBLE_EQ(snapped[0], 2.5e-4);
  EXPECT_DOUBLE_EQ(snapped[1], 1.25e-4);
  EXPECT_DOUBLE_EQ(snapped[2], 2.5e-4 / 3);
  EXPECT_DOUBLE_EQ(snapped[3], 5e-5);
  EXPECT_DOUBLE_EQ(snapped[4], 2.5e-5);
  EXPECT_EQ(notes.size(), 3u) << "4e-4, 2e-4 and 1e-4 are snapped, 5e-5 and 2.5e-5 divide the rows";
  notes.clear();
  EXPECT_EQ(fixed_steps("5e-4,2.5e-4", rows, notes), (std::vector<double>{2.5e-4}))
      << "a step snapped onto another is run once";
}

TEST(ConvergenceAnalysis, points_at_the_reference_floor_are_left_out_of_the_fit_and_say_why) {
  ConvergencePlan plan;
  plan.window = 1;
  plan.methods = {"euler"};
  plan.points = {convergence_point("reference", "reference", 1e-12),
                 convergence_point("reference-check", "reference-check", 1e-11)};
  std::vector<StudyRun> runs = {study_run("reference", exact_reference()),
                                run_with_errors("reference-check", 1, 2e-3, 1e-6)};
  // Exact first-order errors 0.1 dt; the check's 2e-3 puts the reference's own error at 2e-4 and the floor at 2e-3.
  for (double dt : {0.1, 0.05, 0.025, 0.0125, 0.00625}) {
    plan.points.push_back(convergence_point("euler", "dt", dt));
    runs.push_back(run_with_errors("euler", dt, 0.1 * dt, dt));
  }
  const ConvergenceAnalysis a = analyse_convergence(plan, runs);
  EXPECT_NEAR(a.reference_eta_error, 2e-4, 1e-12);
  EXPECT_NEAR(a.eta_floor(), 2e-3, 1e-12);
  for (std::size_t k = 2; k < 5; ++k) EXPECT_TRUE(a.points[k].in_fit) << k << a.points[k].excluded_because;
  for (std::size_t k = 5; k < 7; ++k) {
    EXPECT_FALSE(a.points[k].in_fit) << k;
    EXPECT_EQ(a.points[k].excluded_because.rfind("reference floor", 0), 0u) << a.points[k].excluded_because;
  }
  EXPECT_EQ(a.orders[0].fitted, 3);
  EXPECT_EQ(a.orders[0].excluded, 2);
  EXPECT_NEAR(a.orders[0].eta, 1.0, 1e-9);
  EXPECT_TRUE(a.orders[0].asymptotic);
}

TEST(ConvergenceAnalysis, ends_whose_local_order_drifts_from_the_nominal_one_are_trimmed) {
  ConvergencePlan plan;
  plan.window = 1;
  plan.methods = {"predictor-corrector"};
  plan.points = {convergence_point("reference", "reference", 1e-12)};
  std::vector<StudyRun> runs = {study_run("reference", exact_reference())};
  // Second order 0.1 dt² except a pre-asymptotic coarse point (local order 0.5 to the next)
  // and a fine point flattened by something the check did not see (local order 0.2).
  const std::vector<std::pair<double, double>> errors = {{0.16, 0.1 * 0.08 * 0.08 * std::sqrt(2.0)},
                                                         {0.08, 0.1 * 0.08 * 0.08},
                                                         {0.04, 0.1 * 0.04 * 0.04},
                                                         {0.02, 0.1 * 0.02 * 0.02},
                                                         {0.01, 0.1 * 0.01 * 0.01},
                                                         {0.005, 0.1 * 0.01 * 0.01 / std::pow(2.0, 0.2)}};
  for (const auto& [dt, e] : errors) {
    plan.points.push_back(convergence_point("predictor-corrector", "dt", dt));
    runs.push_back(run_with_errors("predictor-corrector", dt, e, 10 * e));
  }
  const ConvergenceAnalysis a = analyse_convergence(plan, runs);
  EXPECT_FALSE(a.points[1].in_fit);
  EXPECT_NE(a.points[1].excluded_because.find("outside the asymptotic range"), std::string::npos);
  EXPECT_FALSE(a.points[6].in_fit);
  EXPECT_NE(a.points[6].excluded_because.find("outside the asymptotic range"), std::string::npos);
  for (std::size_t k = 2; k < 6; ++k) EXPECT_TRUE(a.points[k].in_fit) << k << a.points[k].excluded_because;
  EXPECT_NEAR(a.orders[0].eta, 2.0, 1e-9);
  EXPECT_NEAR(a.orders[0].position, 2.0, 1e-9);
  EXPECT_TRUE(a.orders[0].asymptotic);
  // Without the check run the floor is unknown, and no point is left out for it.
  EXPECT_TRUE(std::isnan(a.eta_floor()));
}

TEST(ConvergenceAnalysis, exact_first_order_errors_give_order_one_and_a_confirmed_reference) {
  ConvergencePlan plan;
  plan.window = 1;
  plan.methods = {"euler"};
  plan.target_errors = {0.5, 7.5e-3, 1e-6};
  plan.points = {convergence_point("reference", "reference", 1e-8), convergence_point("euler", "dt", 0.1),
                 convergence_point("euler", "dt", 0.05), convergence_point("euler", "dt", 0.025)};
  RunRecord reference = record({0, 0.5, 1}, {{"viscosity", {2, 2, 2}}});
  reference.snapshots = {snapshot(1, {Vec3(1, 1, 1)})};
  reference.initial = reference.snapshots.front().configuration;
  const std::vector<StudyRun> runs = {study_run("reference", reference), euler_run(0.1), euler_run(0.05),
                                      euler_run(0.025)};

  const ConvergenceAnalysis a = analyse_convergence(plan, runs);
  ASSERT_TRUE(a.have_reference);
  EXPECT_EQ(a.n, 1u);
  EXPECT_EQ(a.failed, 0);
  EXPECT_NEAR(a.points[1].eta_error, 0.01, 1e-12);
  EXPECT_NEAR(a.points[3].position_rms, 0.025, 1e-12);
  EXPECT_TRUE(std::isnan(a.points[1].local_order)) << "the first point of a method has no neighbour";
  EXPECT_NEAR(a.points[2].local_order, 1.0, 1e-9);
  ASSERT_EQ(a.orders.size(), 1u);
  EXPECT_FALSE(a.orders[0].adaptive);
  EXPECT_NEAR(a.orders[0].eta, 1.0, 1e-9);
  EXPECT_NEAR(a.orders[0].position, 1.0, 1e-9);
  // Order 1 and dt halved: the extrapolant 2 e(dt/2) − e(dt) of exact first-order data is the reference.
  ASSERT_EQ(a.richardson.size(), 1u);
  EXPECT_EQ(a.richardson[0].coarse_dt, 0.05);
  EXPECT_EQ(a.richardson[0].fine_dt, 0.025);
  EXPECT_LT(a.richardson[0].eta_distance, 1e-12);
  EXPECT_LT(a.richardson[0].position_distance, 1e-12);
  EXPECT_TRUE(a.reference_confirmed);
  EXPECT_EQ(a.best_method, "euler");
  // Cost: the cheapest run is better than 50 %; 0.75 % lies between 1 % and 0.5 % on cost = 1e-6/error.
  ASSERT_EQ(a.costs.size(), 1u);
  EXPECT_EQ(a.costs[0][0].bound, "upper");
  EXPECT_NEAR(a.costs[0][0].seconds_per_strain, 1e-4, 1e-12);
  EXPECT_EQ(a.costs[0][1].bound, "interpolated");
  EXPECT_NEAR(a.costs[0][1].seconds_per_strain, 1e-6 / 7.5e-3, 1e-9);
  EXPECT_EQ(a.costs[0][2].bound, "not reached");
  EXPECT_FALSE(a.costs[0][2].reached());
}

TEST(ConvergenceAnalysis, a_failed_reference_measures_no_error) {
  ConvergencePlan plan;
  plan.window = 1;
  plan.methods = {"euler"};
  plan.points = {convergence_point("reference", "reference", 1e-8), convergence_point("euler", "dt", 0.1)};
  RunRecord reference = record({0, 1}, {{"viscosity", {2, 2}}});
  reference.status = "failed";
  const ConvergenceAnalysis a = analyse_convergence(plan, {study_run("reference", reference), euler_run(0.1)});
  EXPECT_FALSE(a.have_reference);
  EXPECT_TRUE(std::isnan(a.points[1].eta_error));
  EXPECT_TRUE(a.richardson.empty());
  EXPECT_FALSE(a.reference_confirmed);
  EXPECT_EQ(a.points[0].status, "failed");
}

TEST(CrosscheckAnalysis, divergence_fit_recovers_the_rate_of_the_growth_phase_before_saturation) {
  std::vector<std::pair<double, double>> saturating, steep;
  for (int k = 0; k <= 20; ++k) {
    const double g = 0.1 * k;
    saturating.emplace_back(g, std::min(1e-12 * std::exp(20 * g), 1.0));  // saturates at 1 a1 from γ ≈ 1.4
  }
  for (double g : {0.0, 0.1, 0.2, 0.3})
    steep.emplace_back(g, 1e-8 * std::exp(25 * g));  // two points below 1 % of the largest
  const DivergenceFit fast = fit_divergence(saturating);
  EXPECT_NEAR(fast.growth_rate, 20, 1e-6);
  EXPECT_NEAR(fast.intercept, std::log(1e-12), 1e-6);
  EXPECT_LT(fast.to_strain, 1.4);
  const DivergenceFit fallback = fit_divergence(steep);  // fewer than three there: every point below 0.1 a1
  EXPECT_EQ(fallback.points, 4u);
  EXPECT_NEAR(fallback.growth_rate, 25, 1e-6);
  EXPECT_NEAR(fallback.e_folding_strain(), 0.04, 1e-9);
  EXPECT_TRUE(std::isnan(fit_divergence({{0, 1e-9}, {1, 1e-8}}).growth_rate)) << "no rate from two points";
}

TEST(CrosscheckAnalysis, a_viscosity_shifted_by_many_standard_errors_disagrees) {
  std::vector<double> strain, eta, n1, z;
  for (int k = 0; k < 64; ++k) {
    strain.push_back(k / 64.0);
    eta.push_back(3 + 0.01 * std::sin(1.7 * k));  // fluctuations that do not cancel within blocks
    n1.push_back(0.1 + 0.001 * std::sin(2.3 * k));
    z.push_back(2 + 0.1 * std::sin(0.9 * k));
  }
  std::vector<double> eta_shifted = eta;
  for (double& v : eta_shifted) v += 0.5;
  CrosscheckPlan plan;
  plan.reference = "bdf", plan.against = "euler", plan.window = 1, plan.agreement_sigmas = 2;
  const RunRecord a = record(strain, {{"viscosity", eta}, {"N1", n1}, {"contacts_per_particle", z}});
  const RunRecord b = record(strain, {{"viscosity", eta_shifted}, {"N1", n1}, {"contacts_per_particle", z}});
  const CrosscheckAnalysis same = analyse_crosscheck(plan, {study_run("a", a), study_run("b", a)}, 0.5, 8);
  EXPECT_EQ(same.verdict, CrosscheckVerdict::agree);
  EXPECT_EQ(same.max_eta_difference, 0);
  const CrosscheckAnalysis shifted = analyse_crosscheck(plan, {study_run("a", a), study_run("b", b)}, 0.5, 8);
  EXPECT_EQ(shifted.verdict, CrosscheckVerdict::disagree);
  EXPECT_EQ(shifted.worst_label, "η_r");
  ASSERT_NE(shifted.statistic("viscosity"), nullptr);
  EXPECT_NEAR(shifted.statistic("viscosity")->difference, 0.5, 1e-12);
  EXPECT_GT(shifted.statistic("viscosity")->sigmas, 10);
  EXPECT_NEAR(shifted.max_eta_difference, 0.5 / 3, 0.002);
  ASSERT_EQ(shifted.rows.size(), strain.size());
  RunRecord failed = b;
  failed.status = "failed";
  EXPECT_FALSE(analyse_crosscheck(plan, {study_run("a", a), study_run("b", failed)}, 0.5, 8).compared());
}

TEST(StiffnessAnalysis, a_square_root_viscosity_is_a_stiffness_dependent_branch) {
  StiffnessPlan plan;
  plan.window = 1, plan.kn = 1000, plan.kt = 500;
  std::vector<StudyRun> runs;
  for (double scale : {0.5, 1.0, 4.0}) {
    plan.levels.push_back({scale, scale * 1000, scale * 500, {}});
    std::vector<double> strain, eta;
    for (int k = 0; k < 64; ++k) {
      strain.push_back(k / 64.0);
      eta.push_back(std::sqrt(scale) * (2 + 1e-3 * std::sin(1.7 * k)));
    }
    runs.push_back(study_run("level", record(strain, {{"viscosity", eta}})));
  }
  const StiffnessAnalysis a = analyse_stiffness(plan, runs, 0.5, 8);
  EXPECT_EQ(a.finished, 3);
  EXPECT_EQ(a.reference, 1u) << "the level nearest scale 1";
  EXPECT_EQ(a.levels[1].deviation_sigmas, 0);
  EXPECT_EQ(a.largest_deviation_at, 2u);
  EXPECT_NEAR(a.slope, 0.5, 1e-9);
  EXPECT_EQ(a.verdict, StiffnessVerdict::dependent);
  EXPECT_TRUE(std::isnan(a.overlap_slope)) << "no contacts in these runs";
  runs[0].record->status = runs[2].record->status = "failed";
  EXPECT_EQ(analyse_stiffness(plan, runs, 0.5, 8).verdict, StiffnessVerdict::too_few_runs);
}

TEST(StiffnessAnalysis, weighted_slope_of_an_exact_line_has_the_error_its_weights_give) {
  const auto [slope, error] = weighted_slope({0, 1, 2}, {1, 1.5, 2}, {0.1, 0.1, 0.1});
  EXPECT_NEAR(slope, 0.5, 1e-12);
  EXPECT_NEAR(error, 0.1 / std::sqrt(2.0), 1e-12);  // σ / √Σ(x − x̄)²; χ² = 0 does not shrink it
  const auto [two, two_error] = weighted_slope({0, 1}, {1, 2}, {0, 0});
  EXPECT_NEAR(two, 1, 1e-12);
  EXPECT_TRUE(std::isnan(two_error)) << "unweighted through two points: no error";
}

namespace {

// A stiffness plan at these k_n whose runs have η_r = η_0 + c/k_n (with a small wiggle for error
// bars) and two spheres overlapping by `overlap(k_n)` (in units of the mean radius) in each snapshot.
struct StiffnessLevels {
  StiffnessPlan plan;
  std::vector<StudyRun> runs;
};
template <class Viscosity, class Overlap>
StiffnessLevels stiffness_levels(const std::vector<double>& kn, Viscosity eta, Overlap overlap) {
  StiffnessLevels s;
  s.plan.window = 1, s.plan.kn = kn.front(), s.plan.kt = kn.front() / 2;
  for (double k : kn) {
    s.plan.levels.push_back({k / kn.front(), k, k / 2, {}});
    std::vector<double> strain, viscosity, n2;
    for (int row = 0; row < 64; ++row) {
      strain.push_back(row / 64.0);
      viscosity.push_back(eta(k) + 1e-3 * std::sin(1.7 * row));
      n2.push_back(-0.5 * eta(k) + 1e-3 * std::cos(2.3 * row));
    }
    RunRecord r = record(strain, {{"viscosity", viscosity}, {"N2", n2}});
    for (double at : {0.6, 0.8, 1.0}) {
      Snapshot snap = snapshot(at, {Vec3(4, 5, 5), Vec3(6 - overlap(k), 5, 5)});
      snap.contacts.push_back(ContactRecord{0, 1, 0.0, Vec3::Zero(), Vec3::Zero(), false});
      r.snapshots.push_back(snap);
    }
    s.runs.push_back(study_run("level", r));
  }
  return s;
}

}  // namespace

TEST(StiffnessAnalysis, a_viscosity_linear_in_the_compliance_extrapolates_to_its_hard_sphere_value) {
  const auto eta = [](double kn) { return 40 + 2e5 / kn; };  // η_0 = 40
  const auto overlap = [](double kn) { return 30 / kn; };     // ∝ 1/k_n: the asymptotic regime
  const StiffnessLevels s = stiffness_levels({1e4, 3e4, 1e5, 3e5}, eta, overlap);
  const StiffnessAnalysis a = analyse_stiffness(s.plan, s.runs, 0.5, 8);
  ASSERT_NE(a.limit("viscosity"), nullptr);
  const LineFit& fit = a.limit("viscosity")->fit;
  EXPECT_EQ(fit.points, 4u);
  EXPECT_NEAR(fit.intercept, 40, 3 * fit.intercept_error + 1e-9);
  EXPECT_NEAR(fit.slope, 2e5, 0.01 * 2e5);
  EXPECT_GT(fit.intercept_error, 0);
  EXPECT_LT(fit.intercept_error, 0.01);  // the wiggle's standard error, not the 20-unit spread of the levels
  ASSERT_NE(a.limit("N2"), nullptr);
  EXPECT_NEAR(a.limit("N2")->fit.intercept, -20, 3 * a.limit("N2")->fit.intercept_error + 1e-9);
  EXPECT_NEAR(a.overlap_slope, -1, 1e-9);
  EXPECT_EQ(a.asymptotic.verdict, AsymptoticVerdict::asymptotic) << a.asymptotic.reason;
}

TEST(StiffnessAnalysis, overlaps_that_do_not_scale_as_the_compliance_are_not_asymptotic) {
  const auto eta = [](double kn) { return 40 + 2e5 / kn; };
  const auto soft = [](double kn) { return 3 / std::sqrt(kn); };  // k_n^-1/2: repulsion-dominated, not springs
  const StiffnessAnalysis a = analyse_stiffness(stiffness_levels({1e4, 1e5, 1e6}, eta, soft).plan,
                                                stiffness_levels({1e4, 1e5, 1e6}, eta, soft).runs, 0.5, 8);
  EXPECT_EQ(a.asymptotic.verdict, AsymptoticVerdict::not_asymptotic);
  EXPECT_NE(a.asymptotic.reason.find("k_n^-0.50"), std::string::npos) << a.asymptotic.reason;
}

TEST(StiffnessAnalysis, a_viscosity_curved_in_the_compliance_is_not_asymptotic_and_two_levels_cannot_tell) {
  const auto curved = [](double kn) { return 40 + 1e10 / (kn * kn); };  // not a line in 1/k_n
  const auto overlap = [](double kn) { return 30 / kn; };
  const StiffnessLevels s = stiffness_levels({1e4, 3e4, 1e5}, curved, overlap);
  const StiffnessAnalysis a = analyse_stiffness(s.plan, s.runs, 0.5, 8);
  EXPECT_EQ(a.asymptotic.verdict, AsymptoticVerdict::not_asymptotic) << a.asymptotic.reason;
  EXPECT_GT(a.limit("viscosity")->fit.reduced_chi2, AsymptoticCheck::max_reduced_chi2);
  const StiffnessLevels two = stiffness_levels({1e4, 1e5}, curved, overlap);
  const StiffnessAnalysis b = analyse_stiffness(two.plan, two.runs, 0.5, 8);
  EXPECT_EQ(b.asymptotic.verdict, AsymptoticVerdict::undetermined) << b.asymptotic.reason;
  EXPECT_TRUE(std::isnan(b.limit("viscosity")->fit.reduced_chi2));
}

TEST(StiffnessAnalysis, weighted_line_intercept_error_follows_from_the_weights) {
  // y = 1 + 0.5 x at x = 0, 1, 2 with σ = 0.1: var a = σ² Σx² / (n Σx² − (Σx)²) = 0.01·5/6.
  const LineFit fit = weighted_line({0, 1, 2}, {1, 1.5, 2}, {0.1, 0.1, 0.1});
  EXPECT_NEAR(fit.intercept, 1, 1e-12);
  EXPECT_NEAR(fit.intercept_error, std::sqrt(0.01 * 5 / 6), 1e-12);
  EXPECT_NEAR(fit.reduced_chi2, 0, 1e-12);
}
