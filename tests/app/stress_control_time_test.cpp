// Stress control in time: low stresses on a plain packing run to their end with every row on
// the target stress, a packing unloaded from a fast shear recoils (γ̇ < 0) through γ̇ = 0 and
// flows forward again, the jammed status ends a run with exit 0 (run, info, restart), and
// run.time ends a run or is refused with its range.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "app/app_test_cases.hpp"
#include "oobleck/io/case_file.hpp"
#include "oobleck/run/simulation.hpp"
#include "oobleck/util/errors.hpp"
#include "test_support.hpp"

using namespace oobleck;
namespace fs = std::filesystem;

namespace {

using oobleck::testing::in_memory;

// The small packing (n = 48, φ = 0.5), generated.
std::string plain_packing(double stress, const std::string& run) {
  return fmt::format("name = \"stress-time\"\n[system]\nn = 48\nphi = 0.5\nseed = 3\n[flow]\nstress = {}\n"
                     "[contact]\nkn = 1e3\nmu = 1\n[run]\n{}\n",
                     stress, run);
}

void expect_every_row_on_target(const TimeSeries& ts, double target) {
  const std::vector<double>& stress = ts.column("stress");
  for (std::size_t k = 0; k < stress.size(); ++k) EXPECT_NEAR(stress[k], target, 1e-6 * target) << "row " << k;
}

}  // namespace

// Before time was the independent variable these threw "non-positive shear rate" (SIGABRT):
// the repulsion of the fresh packing outweighs the small target at first.
TEST(StressControlInTime, low_stresses_on_a_plain_packing_run_to_their_end_with_every_row_on_target) {
  for (double target : {0.01, 0.05}) {
    SCOPED_TRACE(target);
    Simulation s(parse_case(plain_packing(target, "time = 2\nstrain = 100\noutput_interval = 0.1"), "plain.toml"),
                 in_memory());
    ASSERT_EQ(s.run(), 0) << s.record().diagnosis;
    const RunRecord& r = s.record();
    EXPECT_EQ(r.status, "finished");
    ASSERT_EQ(r.series.rows(), 21u);
    // The time column is t / σ̃ (units 6πη0a1²/F_R*): the run ended at run.time.
    EXPECT_NEAR(r.series.column("time").back() * target, 2.0, 1e-9);
    expect_every_row_on_target(r.series, target);
  }
}

// A rate-controlled shear at Γ̇ = 1 leaves compressed contacts whose stress far exceeds
// σ̃ = 0.02: under that stress the packing first recoils (γ̇ < 0, the strain goes back), then,
// the contacts relaxed, flows forward again; every row keeps the target stress.
TEST(StressControlInTime, a_packing_unloaded_from_a_fast_shear_recoils_through_zero_rate_and_flows_forward) {
  const fs::path dir = oobleck::testing::temp_dir("stress_time_recoil");
  std::string rate_case = plain_packing(1, "strain = 0.2\noutput_interval = 0.05");
  rate_case.replace(rate_case.find("stress = 1"), 10, "shear_rate = 1");
  SimulationOptions o = in_memory();
  o.write_file = true;
  o.run_file = dir / "sheared.h5";
  Simulation sheared(parse_case(rate_case, "sheared.toml"), o);
  ASSERT_EQ(sheared.run(), 0) << sheared.record().diagnosis;

  const double target = 0.02;
  Simulation unloaded(parse_case(plain_packing(target, "time = 3\nstrain = 100\noutput_interval = 0.05"),
                                 "unloaded.toml", {"system.configuration=" + o.run_file.string()}),
                      in_memory());
  ASSERT_EQ(unloaded.run(), 0) << unloaded.record().diagnosis;
  const TimeSeries& ts = unloaded.record().series;
  expect_every_row_on_target(ts, target);
  const std::vector<double>& rate = ts.column("shear_rate");
  const std::vector<double>& strain = ts.column("strain");
  ASSERT_LT(rate.front(), 0) << "the compressed contacts should push the flow back";
  std::size_t forward = 0;
  while (forward < rate.size() && rate[forward] <= 0) ++forward;
  ASSERT_LT(forward, rate.size()) << "the rate never came back through zero";
  EXPECT_GT(rate.back(), 0);
  EXPECT_LT(strain[forward - 1], strain.front()) << "the recoil should undo strain";
  EXPECT_GT(strain.back(), strain[forward - 1]) << "the forward flow should add strain again";
}

// jam_rate = 1 makes any flow "jammed" (|γ̇|/γ̇_ref = 1/η_r < 1 here): the status, its
// diagnosis, exit 0, `info` and a restart without --time/--strain all show it as a result.
TEST(StressControlInTime, a_jammed_run_ends_with_status_jammed_and_exit_0) {
  Simulation s(parse_case(plain_packing(0.05, "time = 50\noutput_interval = 0.1\njam_window = 1\njam_rate = 1"),
                          "jam.toml"),
               in_memory());
  ASSERT_EQ(s.run(), 0);
  const RunRecord& r = s.record();
  EXPECT_EQ(r.status, "jammed");
  EXPECT_NE(r.diagnosis.find("jammed: the strain moved"), std::string::npos) << r.diagnosis;
  // Judged first at the first row a full window after the start.
  EXPECT_NEAR(r.series.column("time").back() * 0.05, 1.0, 1e-9);

  const fs::path dir = oobleck::testing::temp_dir("stress_time_jammed");
  const fs::path case_file = dir / "jam.toml";
  {
    std::ofstream(case_file) << plain_packing(0.05, "time = 50\noutput_interval = 0.1\njam_window = 1\njam_rate = 1");
  }
  const fs::path out = dir / "out";
  EXPECT_EQ(oobleck::testing::run_binary({"run", case_file.string(), "--out", out.string(), "--quiet"}), 0);
  EXPECT_EQ(read_run_file(out / "run.h5").status, "jammed");
  EXPECT_EQ(oobleck::testing::run_binary({"info", (out / "run.h5").string()}), 0);
  EXPECT_EQ(oobleck::testing::run_binary({"restart", (out / "run.h5").string(), "--quiet"}), 0);
  EXPECT_EQ(read_run_file(out / "run.h5").series.rows(), r.series.rows()) << "a jammed run is not resumed by default";
}

// The default criterion does not call a flowing state jammed (the runs above finished), and a
// run under stress control ends at run.strain when that comes before run.time.
// Its file reads back: the final checkpoint is past run.strain (the sweep of the reduced S-curve
// found such a finished run refused by `info` as corrupt).
TEST(StressControlInTime, run_strain_ends_a_stress_controlled_run_at_the_first_row_past_it) {
  const fs::path dir = oobleck::testing::temp_dir("stress_time_strain_end");
  SimulationOptions o = in_memory();
  o.write_file = true;
  o.run_file = dir / "run.h5";
  Simulation s(parse_case(plain_packing(0.05, "strain = 0.02\noutput_interval = 0.01"), "strain.toml"), o);
  ASSERT_EQ(s.run(), 0) << s.record().diagnosis;
  const RunRecord back = read_run_file(o.run_file);
  EXPECT_EQ(back.status, "finished");
  ASSERT_TRUE(back.checkpoint.has_value());
  EXPECT_GT(back.checkpoint->strain, back.end_strain);
  const TimeSeries& ts = s.record().series;
  EXPECT_EQ(s.record().status, "finished");
  const std::vector<double>& strain = ts.column("strain");
  ASSERT_GE(strain.size(), 3u);
  EXPECT_GE(strain.back() - strain.front(), 0.02);
  EXPECT_LT(strain[strain.size() - 2] - strain.front(), 0.02);
}

// run.time under rate control is in units 1/Γ̇, i.e. strain: the first of the two ends the run.
TEST(StressControlInTime, run_time_ends_a_rate_controlled_run_when_it_comes_first_and_is_refused_out_of_range) {
  std::string text = plain_packing(1, "strain = 1\ntime = 0.004\noutput_interval = 0.002");
  text.replace(text.find("stress = 1"), 10, "shear_rate = 1");
  Simulation s(parse_case(text, "rate.toml"), in_memory());
  ASSERT_EQ(s.run(), 0) << s.record().diagnosis;
  EXPECT_EQ(s.record().series.rows(), 3u);
  EXPECT_NEAR(s.record().series.column("strain").back(), 0.004, 1e-12);
  try {
    parse_case(text, "rate.toml", {"run.time=-1"});
    ADD_FAILURE() << "run.time = -1 was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("run.time"), std::string::npos) << what;
    EXPECT_NE(what.find("> 0"), std::string::npos) << what;
  }
}

// restart --time continues a stress-controlled run that ended at its run.time, to the new one.
TEST(StressControlInTime, restart_with_a_longer_time_continues_to_it) {
  const fs::path dir = oobleck::testing::temp_dir("stress_time_restart");
  SimulationOptions o = in_memory();
  o.write_file = true;
  o.run_file = dir / "run.h5";
  Simulation first(parse_case(plain_packing(0.05, "time = 0.5\noutput_interval = 0.1"), "t.toml"), o);
  ASSERT_EQ(first.run(), 0) << first.record().diagnosis;
  EXPECT_THROW(Simulation::resume(o.run_file, std::nullopt, o, {}, 0.4), InputError) << "less than the time done";
  auto more = Simulation::resume(o.run_file, std::nullopt, o, {}, 1.0);
  ASSERT_EQ(more->run(), 0) << more->record().diagnosis;
  const TimeSeries& ts = more->record().series;
  ASSERT_EQ(ts.rows(), 11u);
  EXPECT_NEAR(ts.column("time").back() * 0.05, 1.0, 1e-9);
  expect_every_row_on_target(ts, 0.05);
}

// Each checkpoint re-initializes BDF: under stress control the default interval is of time and
// 10 (rate control's 0.1 as time came ~20x as often per strain); a given interval is kept.
TEST(StressControlInTime, the_default_checkpoint_interval_is_ten_units_of_time_under_stress_control) {
  EXPECT_EQ(parse_case(plain_packing(0.05, "time = 1"), "s.toml").run.checkpoint_interval, kStressCheckpointInterval);
  EXPECT_EQ(parse_case(plain_packing(0.05, "time = 1\ncheckpoint_interval = 0.3"), "s.toml").run.checkpoint_interval,
            0.3);
  EXPECT_EQ(parse_case(plain_packing(0.05, "time = 1"), "s.toml", {"run.checkpoint_interval=2"}).run.checkpoint_interval,
            2.0);
  std::string rate = plain_packing(1, "strain = 1");
  rate.replace(rate.find("stress = 1"), 10, "shear_rate = 1");
  EXPECT_EQ(parse_case(rate, "r.toml").run.checkpoint_interval, 0.1);
}
