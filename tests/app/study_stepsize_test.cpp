// The stepsize study: its analysis on hand-made series (departure from the reference, late-window
// means, the thickened criterion) and the whole study on a tiny smooth case (runs, files, JSON).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "app/app_test_cases.hpp"
#include "oobleck/study/stepsize.hpp"
#include "oobleck/util/errors.hpp"
#include "test_support.hpp"

using namespace oobleck;
namespace fs = std::filesystem;

namespace {

// Rows every 0.01 over [0, 0.3]; value(g) gives each row.
template <class F>
StrainSeries series(F value) {
  StrainSeries s;
  for (int k = 0; k <= 30; ++k) s.strain.push_back(0.01 * k), s.value.push_back(value(0.01 * k));
  return s;
}

const StrainSeries flat_reference = series([](double) { return 10.0; });

}  // namespace

TEST(StepsizeAnalysis, interpolates_between_rows_and_not_beyond_them) {
  const StrainSeries s{{0.0, 0.1, 0.2}, {1.0, 3.0, 2.0}};
  EXPECT_DOUBLE_EQ(interpolate(s, 0.05), 2.0);
  EXPECT_DOUBLE_EQ(interpolate(s, 0.2), 2.0);
  EXPECT_DOUBLE_EQ(interpolate(s, 0.0), 1.0);
  EXPECT_TRUE(std::isnan(interpolate(s, 0.25)));
}

TEST(StepsizeAnalysis, departure_is_the_first_sustained_excess_over_the_threshold) {
  // 20 % above the reference from strain 0.12 on: departs there.
  const StrainSeries late_rise = series([](double g) { return g >= 0.12 - 1e-9 ? 12.0 : 10.0; });
  EXPECT_NEAR(departure_strain(late_rise, flat_reference, 0.1, 0.02), 0.12, 1e-12);
  // The same excess is not a departure at a 25 % threshold.
  EXPECT_TRUE(std::isnan(departure_strain(late_rise, flat_reference, 0.25, 0.02)));
  // A one-row spike at 0.05 is not sustained; the rise at 0.2 is.
  const StrainSeries spike = series([](double g) {
    return std::abs(g - 0.05) < 1e-9 || g >= 0.2 - 1e-9 ? 8.5 : 10.0;
  });
  EXPECT_NEAR(departure_strain(spike, flat_reference, 0.1, 0.02), 0.2, 1e-12);
  // Below the reference counts too; without sustain, the spike itself departs.
  EXPECT_NEAR(departure_strain(spike, flat_reference, 0.1, 0.0), 0.05, 1e-12);
  // An excess only in the last 0.01 cannot be confirmed over 0.02.
  const StrainSeries at_end = series([](double g) { return g >= 0.29 - 1e-9 ? 20.0 : 10.0; });
  EXPECT_TRUE(std::isnan(departure_strain(at_end, flat_reference, 0.1, 0.02)));
  // A reference on other strains (every 0.02) is interpolated: a 5 % wiggle stays within 10 %.
  StrainSeries coarse_reference;
  for (int k = 0; k <= 15; ++k) coarse_reference.strain.push_back(0.02 * k), coarse_reference.value.push_back(10 + 0.5 * k);
  const StrainSeries close = series([](double g) { return 1.05 * (10 + 25 * g); });
  EXPECT_TRUE(std::isnan(departure_strain(close, coarse_reference, 0.1, 0.02)));
  EXPECT_NEAR(departure_strain(close, coarse_reference, 0.04, 0.02), 0.0, 1e-12);
}

TEST(StepsizeAnalysis, late_window_mean_and_thickened_criterion) {
  const StrainSeries eta = series([](double g) { return g < 0.15 - 1e-9 ? 20.0 : 100.0 + 100 * (g - 0.15); });
  const WindowMean late = window_mean(eta, 0.15);
  EXPECT_EQ(late.rows, 16u);
  EXPECT_NEAR(late.mean, 107.5, 1e-9);
  EXPECT_NEAR(late.min, 100.0, 1e-9);
  EXPECT_NEAR(late.max, 115.0, 1e-9);
  const WindowMean few_contacts = window_mean(series([](double) { return 1.0; }), 0.15);
  const WindowMean many_contacts = window_mean(series([](double) { return 2.6; }), 0.15);
  const WindowMean unthickened = window_mean(series([](double) { return 50.0; }), 0.15);
  EXPECT_TRUE(thickened(late, few_contacts, 80, 2));          // by η_r
  EXPECT_TRUE(thickened(unthickened, many_contacts, 80, 2));  // by contacts
  EXPECT_FALSE(thickened(unthickened, few_contacts, 80, 2));
  EXPECT_FALSE(thickened(WindowMean{}, WindowMean{}, 80, 2));  // no rows: not thickened
}

TEST(StepsizeStudy, runs_every_method_on_a_smooth_case_and_writes_its_files) {
  const fs::path dir = oobleck::testing::temp_dir("study_stepsize");
  StepsizeStudy s;
  s.options.case_file = oobleck::testing::write_smooth_case(dir);
  s.options.out_dir = dir / "out";
  s.options.jobs = 2;
  s.options.progress = false;
  s.options.plot = false;
  s.options.executable = OOBLECK_BINARY;
  s.disp_max = "1e-2,1e-3";
  s.thickened_eta = 1e9;
  s.reference_finest = true;  // three runs, not four
  const nlohmann::json j = run_stepsize_study(s);
  EXPECT_EQ(j.at("exit_code"), 0) << j.dump(2);
  // BDF, LF_DEM's scheme at both disp_max (by decreasing disp_max), oobleck's at 1e-3 (the default --fixed-schemes).
  ASSERT_EQ(j.at("methods").size(), 4u);
  EXPECT_EQ(j["methods"][0]["method"], "bdf");
  EXPECT_TRUE(j["methods"][0]["scheme"].is_null());
  EXPECT_EQ(j["methods"][1]["step_parameter"], 1e-2);
  EXPECT_EQ(j["methods"][1]["scheme"], "lfdem");
  EXPECT_EQ(j["methods"][1]["label"], "lfdem predictor-corrector disp_max 0.01");
  EXPECT_EQ(j["methods"][2]["scheme"], "lfdem");
  EXPECT_EQ(j["methods"][3]["scheme"], "oobleck");
  EXPECT_EQ(j["methods"][3]["label"], "oobleck predictor-corrector disp_max 0.001");
  // The finest step: both schemes run at 1e-3, the first listed (lfdem) is the reference.
  EXPECT_TRUE(j["methods"][2]["reference"].get<bool>());
  EXPECT_EQ(j["reference"], "lfdem predictor-corrector disp_max 0.001");
  for (const auto& m : j["methods"]) {
    EXPECT_EQ(m["status"], "finished") << m.dump();
    EXPECT_TRUE(m["departure_strain"].is_null()) << m.dump();  // a smooth case: every method agrees
    EXPECT_LT(m["max_eta_difference"].get<double>(), 0.01) << m.dump();
    EXPECT_FALSE(m["thickened"].get<bool>());
    EXPECT_GT(m["late_eta"]["rows"].get<int>(), 3);
  }
  EXPECT_EQ(j["methods"][2]["max_eta_difference"].get<double>(), 0.0);
  // Each fixed-step run was run with its scheme (and the two schemes' runs at 1e-3 differ).
  for (int m : {1, 2, 3}) {
    const std::string command =
        oobleck::testing::read_text(dir / "out" / "runs" / j["methods"][m]["run"].get<std::string>() / "command.txt");
    EXPECT_NE(command.find("integrator.scheme=" + j["methods"][m]["scheme"].get<std::string>()), std::string::npos)
        << command;
  }
  EXPECT_NE(j["methods"][3]["max_eta_difference"].get<double>(), 0.0);
  std::ifstream methods_csv(dir / "out" / "methods.csv");
  const std::string methods_text((std::istreambuf_iterator<char>(methods_csv)), std::istreambuf_iterator<char>());
  EXPECT_NE(methods_text.find("scheme"), std::string::npos) << methods_text;
  EXPECT_NE(methods_text.find("lfdem predictor-corrector disp_max 0.01"), std::string::npos) << methods_text;
  EXPECT_NE(methods_text.find("oobleck predictor-corrector disp_max 0.001"), std::string::npos) << methods_text;
  std::ifstream series_csv(dir / "out" / "study.csv");
  const std::string series_text((std::istreambuf_iterator<char>(series_csv)), std::istreambuf_iterator<char>());
  EXPECT_NE(series_text.find("oobleck predictor-corrector disp_max 0.001"), std::string::npos);
  EXPECT_NE(j.at("verdict").get<std::string>().find("does not thicken"), std::string::npos) << j["verdict"];
  for (const char* f : {"study.csv", "methods.csv", "study.json", "summary.txt"})
    EXPECT_GT(fs::file_size(dir / "out" / f), 0u) << f;
  std::ifstream summary(dir / "out" / "summary.txt");
  const std::string text((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("Verdict:"), std::string::npos) << text;
  // Every run thickened by the η_r criterion: the study says so for each (re-analysed runs, not re-run).
  s.thickened_eta = 0;
  const nlohmann::json k = run_stepsize_study(s);
  for (const auto& m : k["methods"]) EXPECT_TRUE(m["thickened"].get<bool>());
  EXPECT_NE(k.at("verdict").get<std::string>().find("thicken too"), std::string::npos) << k["verdict"];
}

TEST(StepsizeStudy, rejects_an_adaptive_fixed_method_and_a_bad_list) {
  StepsizeStudy s;
  s.fixed_method = "bdf";
  EXPECT_THROW(check_stepsize_study(s), InputError);
  s.fixed_method = "predictor-corrector";
  s.reference_rtol = 1e-5;
  EXPECT_NO_THROW(check_stepsize_study(s));
  s.reference_finest = true;
  EXPECT_THROW(check_stepsize_study(s), InputError);
  s.reference_finest = false;
  s.disp_max = "1e-3,x";
  EXPECT_THROW(check_stepsize_study(s), InputError);
}

TEST(StepsizeStudy, fixed_schemes_run_at_every_disp_max_or_at_their_own) {
  const std::vector<FixedScheme> f = parse_fixed_schemes(" lfdem , oobleck:3e-4/1e-3/3e-4", {1e-4, 1e-3, 3e-4});
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].scheme, "lfdem");
  EXPECT_EQ(f[0].disp_max, (std::vector<double>{1e-3, 3e-4, 1e-4}));
  EXPECT_EQ(f[1].scheme, "oobleck");
  EXPECT_EQ(f[1].disp_max, (std::vector<double>{1e-3, 3e-4}));
  // The default: LF_DEM's scheme at every --disp-max, oobleck's at LF_DEM's default step.
  const StepsizeStudy defaults;
  const std::vector<FixedScheme> d = parse_fixed_schemes(defaults.fixed_schemes, {1e-3, 3e-4, 1e-4});
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].disp_max.size(), 3u);
  EXPECT_EQ(d[1].disp_max, (std::vector<double>{1e-3}));
}

TEST(StepsizeStudy, rejects_an_unknown_scheme_naming_the_option_and_the_accepted_values) {
  for (const char* bad : {"lfdem,bogus", "", "lfdem,lfdem", "oobleck:", "oobleck:x"}) {
    StepsizeStudy s;
    s.fixed_schemes = bad;
    try {
      check_stepsize_study(s);
      ADD_FAILURE() << "accepted --fixed-schemes '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--fixed-schemes"), std::string::npos) << e.what();
      if (std::string(bad).find(':') == std::string::npos) {
        EXPECT_NE(std::string(e.what()).find("lfdem or oobleck"), std::string::npos) << e.what();
      }
    }
  }
  // LF_DEM's scheme is a predictor-corrector: not with Euler, unless only oobleck's scheme runs.
  StepsizeStudy euler;
  euler.fixed_method = "euler";
  EXPECT_THROW(check_stepsize_study(euler), InputError);
  euler.fixed_schemes = "oobleck";
  EXPECT_NO_THROW(check_stepsize_study(euler));
  // On the command line: exit 2 before any run.
  const fs::path dir = oobleck::testing::temp_dir("study_stepsize_bad_scheme");
  const fs::path case_file = oobleck::testing::write_smooth_case(dir);
  EXPECT_EQ(oobleck::testing::run_binary({"study", "stepsize", case_file.string(), "--out", (dir / "out").string(),
                                          "--fixed-schemes", "lfdem,default"}),
            2);
  EXPECT_FALSE(fs::exists(dir / "out" / "study.json"));
}

TEST(PhysicsStepsizeFigure, draws_every_method_and_the_lfdem_series) {
  if (!fs::exists("/usr/bin/python3")) GTEST_SKIP() << "/usr/bin/python3 absent";
  const fs::path dir = oobleck::testing::temp_dir("study_stepsize_figure");
  StepsizeStudy s;
  s.options.case_file = oobleck::testing::write_smooth_case(dir);
  s.options.out_dir = dir / "out";
  s.options.progress = false;
  s.options.executable = OOBLECK_BINARY;
  s.disp_max = "1e-2";
  s.fixed_schemes = "lfdem,oobleck";  // both schemes at disp_max 1e-2
  s.rtol = 1e-5;  // the default reference: BDF at rtol / 10
  const fs::path lfdem = oobleck::testing::lfdem_file("reference/N256_rate0.02_dispmax1e-3.dat");
  if (!lfdem.empty()) s.lfdem_files = {lfdem.string()};
  const nlohmann::json j = run_stepsize_study(s);
  ASSERT_EQ(j.at("methods").size(), 4u);
  EXPECT_EQ(j["reference"], "bdf rtol 1e-06 (reference)");
  EXPECT_EQ(j["methods"][1]["label"], "lfdem predictor-corrector disp_max 0.01");
  EXPECT_EQ(j["methods"][2]["label"], "oobleck predictor-corrector disp_max 0.01");
  EXPECT_TRUE(j["methods"][3]["reference"].get<bool>());
  EXPECT_TRUE(j.contains("figure")) << j.value("figure_problem", std::string());
  EXPECT_GT(fs::file_size(dir / "out" / "study.png"), 1000u);
  if (lfdem.empty()) return;
  // Every method, both schemes among them, is compared with the LF_DEM series.
  std::ifstream comparison(dir / "out" / "lfdem_comparison.csv");
  const std::string text((std::istreambuf_iterator<char>(comparison)), std::istreambuf_iterator<char>());
  for (const auto& m : j["methods"]) EXPECT_NE(text.find(m["label"].get<std::string>()), std::string::npos) << text;
}
