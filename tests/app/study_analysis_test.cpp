// The studies' analysis steps on hand-made run records, no simulation: errors with a known
// order give that order, the Richardson extrapolant of exact first-order data lands on the
// reference, the cost at an error is interpolated on a known work-precision line, an exponential
// divergence gives its rate, a shifted steady mean is a disagreement, a √k_n viscosity a
// stiffness-dependent branch.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "oobleck/app/study_convergence.hpp"
#include "oobleck/app/study_crosscheck.hpp"
#include "oobleck/app/study_stiffness.hpp"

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

}  // namespace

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
