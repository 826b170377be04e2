// The integrator table reaches the user and the plots without a second list: `oobleck --help`
// and `oobleck methods --json` print its rows, every study.json carries them, and
// analysis/study_plots.py names no method (it draws one it has never heard of).
#include "oobleck/study/integrator_rows.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "oobleck/integrators/registry.hpp"
#include "test_support.hpp"

using namespace oobleck;
namespace fs = std::filesystem;

namespace {

// Runs `command` with stdout to a file in `dir`: (exit code, stdout).
std::pair<int, std::string> run(const std::string& command, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt";
  const int status = std::system((command + " > " + out.string() + " 2> " + (dir / "stderr.txt").string()).c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, oobleck::testing::read_text(out)};
}

}  // namespace

TEST(MethodsCommand, help_lists_every_row_of_the_table) {
  const fs::path dir = oobleck::testing::temp_dir("methods_help");
  const auto [code, help] = run(std::string(OOBLECK_BINARY) + " --help", dir);
  ASSERT_EQ(code, 0);
  for (const IntegratorRow& row : integrator_table()) {
    EXPECT_NE(help.find(std::string(row.name)), std::string::npos) << row.name;
    EXPECT_NE(help.find(std::string(row.description)), std::string::npos) << row.name;
  }
}

TEST(MethodsCommand, json_holds_each_row_with_its_kind_and_capabilities) {
  const fs::path dir = oobleck::testing::temp_dir("methods_json");
  const auto [code, out] = run(std::string(OOBLECK_BINARY) + " methods --json", dir);
  ASSERT_EQ(code, 0);
  const nlohmann::json rows = nlohmann::json::parse(out);
  ASSERT_EQ(rows.size(), integrator_table().size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const IntegratorRow& row = integrator_table()[k];
    EXPECT_EQ(rows[k].at("name"), std::string(row.name));
    EXPECT_EQ(rows[k].at("adaptive"), row.adaptive());
    EXPECT_EQ(rows[k].at("kind"), row.adaptive() ? "adaptive" : "fixed-step");
    EXPECT_EQ(rows[k].at("exact_events"), row.exact_events);
    EXPECT_EQ(rows[k].at("dae_form"), row.dae_form);
    EXPECT_EQ(rows[k].at("order"), row.order);
  }
  EXPECT_EQ(rows, integrator_rows_json());
}

TEST(MethodsCommand, study_plots_names_no_integrator) {
  const std::string script = oobleck::testing::read_text(oobleck::testing::source_dir() / "analysis" / "study_plots.py");
  ASSERT_FALSE(script.empty());
  for (const IntegratorRow& row : integrator_table()) {
    const std::string name(row.name);
    EXPECT_EQ(script.find('"' + name + '"'), std::string::npos) << name << " is named in study_plots.py";
    EXPECT_EQ(script.find('\'' + name + '\''), std::string::npos) << name << " is named in study_plots.py";
  }
}

// A convergence study folder whose only method is a row the script cannot know: it must take
// the method's kind from study.json's "integrators" and draw it.
TEST(PhysicsStudyPlots, draws_a_method_it_only_knows_from_study_json) {
  if (!fs::exists("/usr/bin/python3")) GTEST_SKIP() << "/usr/bin/python3 absent";
  const fs::path dir = oobleck::testing::temp_dir("methods_plot");
  std::ofstream csv(dir / "study.csv");
  csv << "method,kind,tolerance_or_dt,status,eta_error,position_error_rms,wall_seconds,rhs_evals\n"
         "reference,reference,1e-9,finished,,,10,1000\n"
         "made-up-rk4,dt,1e-3,finished,1e-3,1e-4,1,100\n"
         "made-up-rk4,dt,5e-4,finished,6.25e-5,6.25e-6,2,200\n"
         "made-up-rk4,dt,2.5e-4,finished,3.9e-6,3.9e-7,4,400\n";
  csv.close();
  nlohmann::json result = {{"study", "convergence"},
                           {"case", "made_up.toml"},
                           {"n", 2},
                           {"strain_window", 0.1},
                           {"orders", {{"made-up-rk4", 4.0}}},
                           {"reference", {{"rtol", 1e-9}}},
                           {"cost_at_error", nlohmann::json::object()},
                           {"reference_confirmed", true}};
  result["integrators"] = {{{"name", "made-up-rk4"}, {"kind", "fixed-step"}, {"adaptive", false}, {"order", 4}}};
  std::ofstream(dir / "study.json") << result.dump(2);
  const std::string env = "MPLCONFIGDIR=" + (dir / "mpl").string() + " ";
  const auto [code, out] =
      run(env + "/usr/bin/python3 " + (oobleck::testing::source_dir() / "analysis" / "study_plots.py").string() +
              " convergence " + dir.string(),
          dir);
  EXPECT_EQ(code, 0) << oobleck::testing::read_text(dir / "stderr.txt");
  ASSERT_TRUE(fs::exists(dir / "study.png")) << oobleck::testing::read_text(dir / "stderr.txt");
  EXPECT_GT(fs::file_size(dir / "study.png"), 1000u);
}
