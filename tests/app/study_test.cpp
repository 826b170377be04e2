// The studies on tiny systems: measured orders (Euler 1, predictor-corrector 2, backward
// Euler 1, BDF error shrinking with rtol; with the default steps 1 and 2 within 0.05, a loose
// reference's floor points left out) on a smooth case, contact overlaps ∝ 1/k_n on a
// pair pushed into contact, agreement of two integrators, and the files and JSON they write.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/app_test_cases.hpp"
#include "oobleck/study/integrator_rows.hpp"
#include "oobleck/study/study.hpp"
#include "oobleck/util/errors.hpp"
#include "test_support.hpp"

using namespace oobleck;
namespace fs = std::filesystem;

namespace {

bool have_python() { return fs::exists("/usr/bin/python3"); }

// Figures cost seconds of matplotlib each: the fast tests check the numbers and the files;
// the longer PhysicsStudyFigures test draws the three figures.
StudyOptions options(const fs::path& case_file, const fs::path& out, bool plot = false) {
  StudyOptions o;
  o.case_file = case_file;
  o.out_dir = out;
  o.jobs = 2;
  o.progress = false;
  o.plot = plot && have_python();
  o.executable = OOBLECK_BINARY;
  return o;
}

void expect_outputs(const fs::path& dir, const nlohmann::json& result, bool plot = false) {
  for (const char* f : {"study.csv", "study.json", "summary.txt"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
    EXPECT_GT(fs::file_size(dir / f), 0u) << f;
  }
  EXPECT_FALSE(result.value("summary", std::string()).empty());
  EXPECT_EQ(result.at("integrators"), integrator_rows_json()) << "study.json carries the integrator table for the plots";
  if (plot && have_python()) {
    EXPECT_TRUE(result.contains("figure")) << result.value("figure_problem", std::string());
    EXPECT_GT(fs::file_size(dir / "study.png"), 1000u);
    EXPECT_GT(fs::file_size(dir / "study.pdf"), 1000u);
  }
}

double at(const nlohmann::json& j, const char* key) { return j.at(key).is_null() ? std::nan("") : j.at(key).get<double>(); }

}  // namespace

TEST(StudyOptions, ranges_expand_to_decades_and_halvings) {
  EXPECT_EQ(parse_decades("1e-3:1e-8", "--rtol"), (std::vector<double>{1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8}));
  EXPECT_EQ(parse_halvings("4e-4:2.5e-5", "--dt"), (std::vector<double>{4e-4, 2e-4, 1e-4, 5e-5, 2.5e-5}));
  EXPECT_EQ(parse_number_list("0.5, 1,4", "--kn-scale"), (std::vector<double>{0.5, 1, 4}));
  EXPECT_EQ(parse_decades("1e-3,1e-6", "--rtol"), (std::vector<double>{1e-3, 1e-6}));
  EXPECT_THROW(parse_decades("1e-8:1e-3", "--rtol"), InputError);
  EXPECT_THROW(parse_number_list("1,x", "--kn-scale"), InputError);
  EXPECT_THROW(parse_halvings("-1:0.5", "--dt"), InputError);
  EXPECT_NEAR(log_log_slope({1, 2, 4}, {3, 12, 48}), 2.0, 1e-12);
}

TEST(ConvergenceStudy, measures_the_orders_of_every_method_on_a_smooth_case) {
  const fs::path dir = oobleck::testing::temp_dir("study_convergence");
  ConvergenceStudy s;
  s.options = options(oobleck::testing::write_smooth_case(dir), dir / "out");
  s.methods = {"euler", "predictor-corrector", "backward-euler", "bdf"};
  s.dt = "1e-2:2.5e-3";
  s.rtol = "1e-3,1e-6";
  s.rows = 10;
  const nlohmann::json j = run_convergence_study(s);
  EXPECT_EQ(j.at("exit_code"), 0) << j.dump(2);
  EXPECT_NEAR(at(j["orders"], "euler"), 1.0, 0.2);
  EXPECT_NEAR(at(j["orders"], "predictor-corrector"), 2.0, 0.2);
  EXPECT_NEAR(at(j["orders"], "backward-euler"), 1.0, 0.2);
  EXPECT_NEAR(at(j["position_orders"], "euler"), 1.0, 0.2);
  EXPECT_NEAR(at(j["position_orders"], "predictor-corrector"), 2.0, 0.2);
  EXPECT_TRUE(j.at("reference_confirmed").get<bool>()) << j["richardson"].dump(2);
  ASSERT_EQ(j.at("work_precision").size(), 3u * 3u + 2u);
  std::map<double, double> bdf_error;
  for (const auto& p : j["work_precision"]) {
    EXPECT_EQ(p.at("status"), "finished");
    EXPECT_GT(at(p, "error"), 0);
    EXPECT_GT(at(p, "wall_seconds"), 0);
    EXPECT_GT(at(p, "rhs_evals"), 0);
    if (p["method"] == "bdf") bdf_error[p["tolerance_or_dt"].get<double>()] = at(p, "error");
  }
  EXPECT_LT(bdf_error.at(1e-6), bdf_error.at(1e-3));  // BDF error shrinks with rtol
  EXPECT_TRUE(j.at("cost_at_error").contains("euler"));
  expect_outputs(dir / "out", j);
  // Reusing the finished runs gives the same numbers.
  const nlohmann::json again = run_convergence_study(s);
  EXPECT_EQ(again["orders"], j["orders"]);
}

// The default plan: steps from the row spacing down by halving (none cut at a row) and exact
// force-balance solves give the nominal orders at every point; a loose reference floors the
// finest predictor-corrector runs, which the study leaves out of the fit and says so.
TEST(ConvergenceStudy, default_steps_give_orders_one_and_two_and_floor_points_are_left_out) {
  const fs::path dir = oobleck::testing::temp_dir("study_convergence_default_steps");
  ConvergenceStudy s;
  s.options = options(oobleck::testing::write_smooth_case(dir), dir / "out");
  s.methods = {"euler", "predictor-corrector"};
  s.rows = 10;  // row spacing 0.01
  const nlohmann::json j = run_convergence_study(s);
  EXPECT_EQ(j.at("exit_code"), 0) << j.dump(2);
  EXPECT_NEAR(at(j["orders"], "euler"), 1.0, 0.05);
  EXPECT_NEAR(at(j["orders"], "predictor-corrector"), 2.0, 0.05);
  ASSERT_EQ(j.at("work_precision").size(), 10u);
  for (const auto& p : j["work_precision"]) {
    const double steps_per_row = 0.01 / p.at("tolerance_or_dt").get<double>();
    EXPECT_NEAR(steps_per_row, std::round(steps_per_row), 1e-9);
    EXPECT_TRUE(p.at("in_fit").get<bool>()) << p.dump();
  }
  EXPECT_TRUE(j["fits"]["predictor-corrector"].at("asymptotic").get<bool>());
  EXPECT_EQ(j["reference"].at("rhs_tolerance"), 0);
  EXPECT_GT(at(j["reference"], "eta_error_estimate"), 0);

  ConvergenceStudy loose = s;
  loose.options.out_dir = dir / "loose";
  loose.reference_rtol = 1e-6;
  const nlohmann::json l = run_convergence_study(loose);
  int floored = 0;
  for (const auto& p : l["work_precision"])
    floored += p.at("excluded_because").get<std::string>().rfind("reference floor", 0) == 0;
  EXPECT_GT(floored, 0) << l["work_precision"].dump(2);
  EXPECT_NE(l.at("summary").get<std::string>().find("reference floor"), std::string::npos) << l["summary"];
  std::ifstream csv(dir / "loose" / "study.csv");
  const std::string text((std::istreambuf_iterator<char>(csv)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("excluded_because"), std::string::npos);
  EXPECT_NE(text.find("reference floor"), std::string::npos);
}

TEST(StiffnessStudy, contact_overlaps_fall_as_one_over_kn_and_the_hard_sphere_viscosity_stays) {
  const fs::path dir = oobleck::testing::temp_dir("study_stiffness");
  StiffnessStudy s;
  s.options = options(oobleck::testing::write_contact_case(dir), dir / "out");
  s.kn_scale = "1,2,4";
  const nlohmann::json j = run_stiffness_study(s);
  EXPECT_EQ(j.at("exit_code"), 0) << j.dump(2);
  ASSERT_EQ(j.at("levels").size(), 3u);
  const double eta_soft = at(j["levels"][0]["viscosity"], "mean");
  for (const auto& l : j["levels"]) {
    EXPECT_EQ(l.at("status"), "finished");
    EXPECT_NEAR(at(l["contacts_per_particle"], "mean"), 1.0, 1e-9);  // one contact between two spheres
    EXPECT_GT(at(l["frictional_fraction"], "mean"), 0.9);
    EXPECT_NEAR(at(l["viscosity"], "mean"), eta_soft, 0.01 * eta_soft);
    EXPECT_GT(at(l, "contact_overlap_mean"), 0);
  }
  EXPECT_NEAR(at(j, "overlap_slope"), -1.0, 0.3);
  EXPECT_FALSE(j.at("verdict").get<std::string>().empty());
  // The hard-sphere limit: η_r at 1/k_n → 0 from the three levels, within 1 % of the softest.
  const nlohmann::json& limit = j.at("hard_sphere").at("limits").at("viscosity");
  EXPECT_EQ(limit.at("levels"), 3);
  EXPECT_NEAR(at(limit, "value"), eta_soft, 0.01 * eta_soft);
  EXPECT_FALSE(j["hard_sphere"].at("asymptotic_reason").get<std::string>().empty());
  expect_outputs(dir / "out", j);
}

TEST(CrosscheckStudy, two_integrators_agree_on_a_smooth_case) {
  const fs::path dir = oobleck::testing::temp_dir("study_crosscheck");
  CrosscheckStudy s;
  s.options = options(oobleck::testing::write_smooth_case(dir), dir / "out");
  s.reference = "bdf";
  s.against = "predictor-corrector";
  s.dt = 1e-3;
  s.snapshots = 10;
  const nlohmann::json j = run_crosscheck_study(s);
  EXPECT_EQ(j.at("exit_code"), 0) << j.dump(2);
  EXPECT_TRUE(j.at("agree").get<bool>()) << j["verdict"];
  EXPECT_EQ(j.at("verdict").get<std::string>().rfind("AGREE", 0), 0u);
  EXPECT_LT(at(j["divergence"], "final_rms"), 1e-5);
  EXPECT_EQ(j.at("statistics").size(), 5u);
  EXPECT_TRUE(fs::exists(dir / "out" / "statistics.csv"));
  expect_outputs(dir / "out", j);
}

TEST(StudyCommand, prints_one_json_object_with_orders_and_work_precision) {
  const fs::path dir = oobleck::testing::temp_dir("study_command");
  const fs::path case_file = oobleck::testing::write_smooth_case(dir);
  const fs::path out = dir / "stdout.json";
  const std::string cmd = std::string(OOBLECK_BINARY) + " study convergence " + case_file.string() +
                          " --methods euler --dt 1e-2:5e-3 --rtol 1e-4 --rows 5 --no-plot --quiet --json --out " +
                          (dir / "out").string() + " > " + out.string() + " 2> " + (dir / "stderr.txt").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_TRUE(j.at("orders").contains("euler"));
  ASSERT_EQ(j.at("work_precision").size(), 2u);
  for (const char* key : {"method", "tolerance_or_dt", "error", "wall_seconds", "rhs_evals"})
    EXPECT_TRUE(j["work_precision"][0].contains(key)) << key;
  // A bad option is bad input: exit code 2.
  const std::string bad = std::string(OOBLECK_BINARY) + " study convergence " + case_file.string() +
                          " --methods rk4 --no-plot --out " + (dir / "bad").string() + " > /dev/null 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(bad.c_str())), 2);
}

TEST(PhysicsStudyFigures, every_study_draws_its_figure) {
  if (!have_python()) GTEST_SKIP() << "/usr/bin/python3 absent";
  const fs::path dir = oobleck::testing::temp_dir("study_figures");
  ConvergenceStudy convergence;
  convergence.options = options(oobleck::testing::write_smooth_case(dir), dir / "convergence", true);
  convergence.methods = {"euler", "bdf"};
  convergence.dt = "1e-2:5e-3";
  convergence.rtol = "1e-4";
  convergence.rows = 5;
  expect_outputs(dir / "convergence", run_convergence_study(convergence), true);
  StiffnessStudy stiffness;
  stiffness.options = options(oobleck::testing::write_contact_case(dir), dir / "stiffness", true);
  stiffness.kn_scale = "1,2";
  expect_outputs(dir / "stiffness", run_stiffness_study(stiffness), true);
  CrosscheckStudy crosscheck;
  crosscheck.options = options(oobleck::testing::write_smooth_case(dir), dir / "crosscheck", true);
  crosscheck.dt = 1e-3;
  crosscheck.snapshots = 5;
  expect_outputs(dir / "crosscheck", run_crosscheck_study(crosscheck), true);
}
