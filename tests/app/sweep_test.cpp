// The sweep: steady means identical to analysis/oobleck_analysis.py's, grid files (axes,
// generators, rules, variants, errors with file:line), and a real sweep through worker
// processes that skips finished runs, resumes an interrupted one and records a failure.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/app_test_cases.hpp"
#include "oobleck/sweep/sweep.hpp"
#include "oobleck/util/errors.hpp"
#include "test_support.hpp"

using namespace oobleck;
namespace fs = std::filesystem;

namespace {

std::vector<std::map<std::string, std::string>> read_csv(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::string cell;
    bool quoted = false;
    for (char c : s) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) out.push_back(cell), cell.clear();
      else cell += c;
    }
    out.push_back(cell);
    return out;
  };
  if (std::getline(in, line)) header = split(line);
  while (std::getline(in, line)) {
    const auto cells = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < header.size() && k < cells.size(); ++k) row[header[k]] = cells[k];
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST(SteadyMean, cuts_blocks_as_numpy_array_split_does) {
  std::vector<double> strain, values;
  for (int k = 0; k < 13; ++k) strain.push_back(k), values.push_back(k * k);
  // Reference numbers from numpy: blocks of numpy.array_split, std(ddof=1)/sqrt(blocks).
  SteadyMean all = steady_mean(values, strain, 0.0, 8);
  EXPECT_NEAR(all.mean, 50.0, 1e-12);
  EXPECT_NEAR(all.error, 19.229682575754747, 1e-12);
  EXPECT_EQ(all.samples, 13u);
  SteadyMean half = steady_mean(values, strain, 0.5, 8);
  EXPECT_NEAR(half.mean, 85.0, 1e-12);
  EXPECT_NEAR(half.error, 14.764823060233399, 1e-12);
  SteadyMean three = steady_mean(values, strain, 0.5, 3);
  EXPECT_NEAR(three.error, 23.91271421722277, 1e-12);
  // Non-finite values are dropped; one value has no error; none has no mean.
  values[12] = std::nan("");
  EXPECT_EQ(steady_mean(values, strain, 0.5, 8).samples, 6u);
  const SteadyMean one = steady_mean({3.0}, {0.0});
  EXPECT_EQ(one.mean, 3.0);
  EXPECT_TRUE(std::isnan(one.error));
  EXPECT_TRUE(std::isnan(steady_mean({}, {}).mean));
}

TEST(GridFile, expands_axes_generators_rules_and_variants_into_named_runs) {
  const fs::path dir = oobleck::testing::temp_dir("grid_expand");
  oobleck::testing::write_smooth_case(dir);
  std::ofstream(dir / "grid.toml") << R"(# a test grid
name = "test_grid"
base = "smooth.toml"
[set]
"run.strain" = 0.02
[grid]
"flow.shear_rate" = { from = 0.01, to = 1, per_decade = 1 }
contact.mu = [1, 0]
[labels]
"flow.shear_rate" = "rate"
[[rule]]
where = { "flow.shear_rate" = { min = 0.1 } }
set = { "contact.kn" = 2e4 }
[variant.standard]
[variant.stiff]
where = { "contact.mu" = 1 }
scale = { "contact.kn" = 1.5, "contact.kt" = 1.5 }
)";
  const Grid g = load_grid(dir / "grid.toml");
  EXPECT_EQ(g.name, "test_grid");
  ASSERT_EQ(g.axes.size(), 2u);
  EXPECT_EQ(g.axes[0].key, "flow.shear_rate");
  EXPECT_EQ(g.axes[0].values, (std::vector<std::string>{"0.01", "0.1", "1"}));
  EXPECT_EQ(g.axes[1].label, "mu");
  const auto points = expand_grid(g);
  ASSERT_EQ(points.size(), 6u + 3u);  // 3 rates x 2 mu, and the stiff copy of the mu = 1 ones
  EXPECT_EQ(points[0].name, "rate0.01_mu1_standard");
  EXPECT_EQ(points[1].name, "rate0.01_mu0_standard");
  EXPECT_EQ(points[6].name, "rate0.01_mu1_stiff");
  auto resolved_kn = [&](const RunPoint& p) { return load_case(g.base_case, p.overrides).contact; };
  EXPECT_DOUBLE_EQ(resolved_kn(points[0]).kn, 1e4);                  // rule does not apply at 0.01
  EXPECT_DOUBLE_EQ(resolved_kn(points[2]).kn, 2e4);                  // rate 0.1: rule
  EXPECT_DOUBLE_EQ(resolved_kn(points[6]).kn, 1.5e4);                // stiff, rate 0.01
  EXPECT_DOUBLE_EQ(resolved_kn(points[7]).kn, 3e4);                  // stiff, rate 0.1: rule then x1.5
  EXPECT_DOUBLE_EQ(resolved_kn(points[7]).tangential_stiffness(), 1.5e4);  // kt = 1.5 x (0.5 kn)
  EXPECT_DOUBLE_EQ(load_case(g.base_case, points[0].overrides).run.strain, 0.02);
  EXPECT_EQ(load_case(g.base_case, points[3].overrides).name, points[3].name);
}

TEST(GridFile, problems_name_the_file_and_line) {
  const fs::path dir = oobleck::testing::temp_dir("grid_errors");
  oobleck::testing::write_smooth_case(dir);
  auto message = [&](const std::string& text) -> std::string {
    std::ofstream(dir / "bad.toml") << text;
    try {
      expand_grid(load_grid(dir / "bad.toml"));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message("base = \"smooth.toml\"\nbogus = 1\n[grid]\n\"contact.mu\" = [1]\n").find("bad.toml:2: unknown key 'bogus'"),
            std::string::npos);
  EXPECT_NE(message("base = \"missing.toml\"\n[grid]\n").find("bad.toml:1:"), std::string::npos);
  EXPECT_NE(message("base = \"smooth.toml\"\n[grid]\n\"contact.mu\" = [-1]\n").find("contact.mu"), std::string::npos);
  EXPECT_NE(message("base = \"smooth.toml\"\n[grid]\n\"contact.nonsense\" = [1]\n").find("nonsense"), std::string::npos);
  EXPECT_NE(message("base = \"smooth.toml\"\n[grid]\n\"flow.shear_rate\" = { from = 1, to = 10 }\n").find("per_decade"),
            std::string::npos);
}

TEST(Sweep, runs_with_workers_skips_finished_resumes_interrupted_and_records_failures) {
  const fs::path dir = oobleck::testing::temp_dir("sweep_run");
  oobleck::testing::write_smooth_case(dir);
  // The runs allowed one step fail after it (a stall: exit code 3, status "failed"). (An
  // overlapping configuration did this before it became an input error, exit 2, issue 11.)
  std::ofstream(dir / "grid.toml") << R"(base = "smooth.toml"
[set]
"run.strain" = 0.02
"run.output_interval" = 0.002
[grid]
"flow.shear_rate" = [0.5, 1]
"integrator.max_steps" = [100000000, 1]
[labels]
"integrator.max_steps" = "steps"
)";
  SweepCommand c;
  c.grid_file = dir / "grid.toml";
  c.out_root = dir / "out";
  c.jobs = 2;
  c.progress = false;
  c.executable = OOBLECK_BINARY;
  EXPECT_EQ(command_sweep(c), 3);  // the max_steps = 1 runs fail (exit 3); the others finish
  auto rows = read_csv(dir / "out" / "sweep.csv");
  ASSERT_EQ(rows.size(), 4u);
  int finished = 0, failed = 0;
  for (auto& r : rows) {
    if (r["status"] == "finished") {
      ++finished;
      EXPECT_GT(std::stod(r["viscosity"]), 1.0);
      EXPECT_FALSE(r["viscosity_err"].empty());
      EXPECT_FALSE(r["N1"].empty());
      EXPECT_EQ(r["contacts_per_particle"], "0");
    } else {
      ++failed;
      EXPECT_EQ(r["status"], "failed");
      EXPECT_EQ(r["integrator.max_steps"], "1");
      EXPECT_FALSE(r["diagnosis"].empty());
    }
  }
  EXPECT_EQ(finished, 2);
  EXPECT_EQ(failed, 2);

  // Mark one finished run as interrupted at its start checkpoint: the next sweep resumes it,
  // skips the other finished one and leaves the failed ones alone.
  const fs::path resumed = dir / "out" / "shear_rate0.5_steps1e+08" / "run.h5";
  ASSERT_TRUE(fs::exists(resumed)) << oobleck::testing::read_text(dir / "out" / "sweep.csv");
  RunRecord r = read_run_file(resumed);
  r.status = "interrupted";
  write_run_file(resumed, r);
  const Grid g = load_grid(c.grid_file);
  BatchOptions o;
  o.executable = OOBLECK_BINARY;
  const auto plan = plan_batch(g.base_case, expand_grid(g), c.out_root, o);
  std::map<std::string, RunAction> action;
  for (const auto& p : plan) action[p.point.name] = p.action;
  EXPECT_EQ(action["shear_rate0.5_steps1e+08"], RunAction::resume);
  EXPECT_EQ(action["shear_rate1_steps1e+08"], RunAction::skip_finished);
  EXPECT_EQ(action["shear_rate1_steps1"], RunAction::skip_failed);
  EXPECT_EQ(command_sweep(c), 3);
  EXPECT_EQ(read_run_file(resumed).status, "finished");
  EXPECT_NE(oobleck::testing::read_text(resumed.parent_path() / "log.txt").find("resume"), std::string::npos);

  // A changed case value (same folder names) is noticed, not silently reused.
  std::string text = oobleck::testing::read_text(c.grid_file);
  text.replace(text.find("0.002"), 5, "0.004");
  std::ofstream(c.grid_file) << text;
  const Grid changed = load_grid(c.grid_file);
  const auto replan = plan_batch(changed.base_case, expand_grid(changed), c.out_root, o);
  EXPECT_EQ(replan.front().action, RunAction::skip_changed);
  EXPECT_NE(replan.front().reason.find("run.output_interval"), std::string::npos) << replan.front().reason;
  o.rerun_changed = true;
  EXPECT_EQ(plan_batch(changed.base_case, expand_grid(changed), c.out_root, o).front().action, RunAction::start);
}

TEST(Sweep, dry_run_runs_nothing_and_collect_only_tabulates_what_is_there) {
  const fs::path dir = oobleck::testing::temp_dir("sweep_dry");
  oobleck::testing::write_smooth_case(dir);
  std::ofstream(dir / "grid.toml") << "base = \"smooth.toml\"\n[set]\n\"run.strain\" = 0.01\n[grid]\n\"contact.mu\" = [1, 0.1]\n";
  SweepCommand c;
  c.grid_file = dir / "grid.toml";
  c.out_root = dir / "out";
  c.dry_run = true;
  c.progress = false;
  c.executable = OOBLECK_BINARY;
  EXPECT_EQ(command_sweep(c), 0);
  EXPECT_FALSE(fs::exists(dir / "out" / "mu1" / "run.h5"));
  c.dry_run = false;
  c.collect_only = true;
  EXPECT_EQ(command_sweep(c), 0);
  const auto rows = read_csv(dir / "out" / "sweep.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].at("status"), "missing");
}

TEST(Sweep, table_means_equal_the_python_analysis_of_the_same_runs) {
  if (!fs::exists("/usr/bin/python3")) GTEST_SKIP() << "/usr/bin/python3 absent";
  const fs::path dir = oobleck::testing::temp_dir("sweep_python");
  oobleck::testing::write_smooth_case(dir);
  std::ofstream(dir / "grid.toml") << "base = \"smooth.toml\"\n[set]\n\"run.strain\" = 0.05\n\"run.output_interval\" = 0.001\n"
                                      "[grid]\n\"flow.shear_rate\" = [0.1, 1]\n";
  SweepCommand c;
  c.grid_file = dir / "grid.toml";
  c.out_root = dir / "out";
  c.jobs = 2;
  c.progress = false;
  c.executable = OOBLECK_BINARY;
  ASSERT_EQ(command_sweep(c), 0);
  const fs::path script = dir / "collect.py";
  std::ofstream(script) << "import json, sys\nsys.path.insert(0, sys.argv[1])\nimport oobleck_analysis as oa\n"
                           "rows = oa.collect_rows(oa.find_runs([sys.argv[2]]), warn=False)\n"
                           "print(json.dumps({r['name']: [r['viscosity'], r['viscosity_err'], r['N1'], r['N1_err']] for r in rows}))\n";
  const fs::path out = dir / "python.json";
  const std::string cmd = "MPLCONFIGDIR=" + (dir / "mpl").string() + " /usr/bin/python3 " + script.string() + " " +
                          (oobleck::testing::source_dir() / "analysis").string() + " " + (dir / "out").string() + " > " +
                          out.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const nlohmann::json python = nlohmann::json::parse(oobleck::testing::read_text(out));
  const auto rows = read_csv(dir / "out" / "sweep.csv");
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& r : rows) {
    const auto& p = python.at(r.at("run"));
    EXPECT_NEAR(std::stod(r.at("viscosity")), p[0].get<double>(), 1e-12 * p[0].get<double>());
    EXPECT_NEAR(std::stod(r.at("viscosity_err")), p[1].get<double>(), 1e-9 * p[1].get<double>());
    EXPECT_NEAR(std::stod(r.at("N1")), p[2].get<double>(), 1e-12 * std::abs(p[2].get<double>()) + 1e-300);
    EXPECT_NEAR(std::stod(r.at("N1_err")), p[3].get<double>(), 1e-9 * p[3].get<double>());
  }
}
