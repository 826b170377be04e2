// The table of integrator counters: sums and segment differences cover every counter, every
// counter survives run.h5 under its table name, and the --json "stats" object holds the
// interface contract's names.
#include <gtest/gtest.h>

#include <set>

#include <nlohmann/json.hpp>

#include "oobleck/integrators/integrator_stats.hpp"
#include "oobleck/run/simulation.hpp"
#include "test_support.hpp"

using namespace oobleck;
namespace fs = std::filesystem;

namespace {

// Counter k set to (k + 1) × scale: every counter distinct, and the seconds not integers.
IntegratorStats distinct_counters(double scale) {
  IntegratorStats s;
  double k = 1;
  for (const IntegratorCounter& c : kIntegratorCounters) {
    if (c.count) s.*c.count = static_cast<long>(k * scale);
    else s.*c.seconds = k * scale + 0.25;
    ++k;
  }
  return s;
}

}  // namespace

TEST(IntegratorCounters, sum_and_segment_difference_cover_every_counter) {
  const IntegratorStats a = distinct_counters(1), b = distinct_counters(10);
  IntegratorStats sum = a;
  sum += b;
  const IntegratorStats back = counters_since(sum, a);
  for (const IntegratorCounter& c : kIntegratorCounters) {
    EXPECT_EQ(c.value(sum), c.value(a) + c.value(b)) << c.name;
    EXPECT_EQ(c.value(back), c.value(b)) << c.name;
  }
}

TEST(IntegratorCounters, names_are_unique_and_the_interface_names_are_solver_counters) {
  std::set<std::string_view> names;
  for (const IntegratorCounter& c : kIntegratorCounters) EXPECT_TRUE(names.insert(c.name).second) << c.name;
  // docs/interface.md: the --json "stats" object.
  for (const char* name : {"steps", "rhs_evals", "newton_iters", "error_test_fails", "nonlinear_fails",
                           "linear_setups", "events", "reinits", "rebuilds", "unsettled_slips", "wall_seconds"}) {
    const IntegratorCounter* c = find_counter(name);
    ASSERT_NE(c, nullptr) << name;
    EXPECT_EQ(c->group, CounterGroup::solver) << name;
  }
  EXPECT_EQ(find_counter("events")->count, &IntegratorStats::root_events);
}

TEST(IntegratorCounters, every_counter_survives_the_run_file_and_the_json_summary) {
  const fs::path file = oobleck::testing::temp_dir("integrator_counters") / "run.h5";
  RunRecord r;
  r.initial = oobleck::testing::random_configuration(8, 0.05, 1);
  std::map<std::string, double> row;
  for (const OutputQuantity& q : kOutputQuantities) r.series.add_column(q), row[std::string(q.name)] = 0.0;
  r.series.append(row);
  r.stats = distinct_counters(3);
  r.checkpoint = Checkpoint{};
  r.checkpoint->configuration = r.initial;
  r.checkpoint->stats = distinct_counters(7);
  write_run_file(file, r);
  const RunRecord back = read_run_file(file);
  for (const IntegratorCounter& c : kIntegratorCounters) {
    EXPECT_EQ(c.value(back.stats), c.value(r.stats)) << c.name;
    EXPECT_EQ(c.value(back.checkpoint->stats), c.value(r.checkpoint->stats)) << c.name;
  }
  const nlohmann::json stats = run_summary(back)["stats"];
  for (const IntegratorCounter& c : kIntegratorCounters) {
    const nlohmann::json& group = c.group == CounterGroup::cost ? stats["cost"] : stats;
    ASSERT_TRUE(group.contains(std::string(c.name))) << c.name;
    EXPECT_EQ(group[std::string(c.name)].get<double>(), c.value(r.stats)) << c.name;
  }
}
