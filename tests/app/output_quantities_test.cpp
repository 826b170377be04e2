// The table of output quantities: names checked at compile time, the interface contract's
// names present, time-series rows that must match the columns, and run.h5, --json, evaluate
// and sweep.csv all taking their names, units and descriptions from the one table.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "app/app_test_cases.hpp"
#include "oobleck/run/case_settings.hpp"
#include "oobleck/io/output_quantities.hpp"
#include "oobleck/run/simulation.hpp"
#include "oobleck/sweep/sweep.hpp"
#include "oobleck/io/case_file.hpp"
#include "oobleck/io/hdf5.hpp"
#include "test_support.hpp"

using namespace oobleck;
namespace fs = std::filesystem;

namespace {

static_assert(quantity_index("viscosity") != kNoQuantity);
static_assert(quantity_index("viscosty") == kNoQuantity);  // a QuantityName("viscosty") would not compile
static_assert(QuantityName("max_overlap").quantity().units == "mean radius");

nlohmann::json::json_pointer pointer(std::string_view dotted_key) {
  std::string p = "/" + std::string(dotted_key);
  for (char& c : p)
    if (c == '.') c = '/';
  return nlohmann::json::json_pointer(p);
}

// A finished in-memory run of the four-sphere case (a few milliseconds).
const RunRecord& smooth_run() {
  static const RunRecord record = [] {
    const fs::path dir = oobleck::testing::temp_dir("output_quantities_run");
    SimulationOptions o;
    o.progress = false;
    o.run_file = dir / "run.h5";
    Simulation sim(load_case(oobleck::testing::write_smooth_case(dir), {"run.strain=0.03"}), o);
    EXPECT_EQ(sim.run(), 0);
    return read_run_file(o.run_file);
  }();
  return record;
}

}  // namespace

TEST(OutputQuantities, names_are_unique_and_every_row_is_complete) {
  std::set<std::string_view> names;
  for (const OutputQuantity& q : kOutputQuantities) {
    EXPECT_TRUE(names.insert(q.name).second) << q.name << " twice";
    EXPECT_FALSE(q.units.empty()) << q.name;
    EXPECT_FALSE(q.description.empty()) << q.name;
    EXPECT_NE(q.value, nullptr) << q.name;
  }
  EXPECT_THROW(QuantityName(std::string("viscosty")), std::invalid_argument);
}

TEST(OutputQuantities, every_name_of_the_interface_contract_is_in_the_table) {
  // docs/interface.md: the /timeseries datasets every run.h5 has.
  for (const char* name : {"strain", "time", "shear_rate", "viscosity", "viscosity_solvent", "viscosity_einstein",
                           "viscosity_hydro", "viscosity_contact", "viscosity_dashpot", "viscosity_repulsion", "N1", "N2",
                           "pressure", "contacts_per_particle", "frictional_contacts_per_particle",
                           "sliding_contacts_per_particle", "max_overlap", "min_gap", "step_size"})
    EXPECT_NE(find_quantity(name), nullptr) << name;
  // docs/interface.md: the --json keys of run, evaluate and info (and their means).
  std::set<std::string_view> keys;
  for (const OutputQuantity* q : quantities_reported_in(QuantityReport::summary)) keys.insert(q->summary_key());
  for (const char* key : {"viscosity", "viscosity_components.solvent", "viscosity_components.einstein",
                          "viscosity_components.hydro", "viscosity_components.contact", "viscosity_components.dashpot",
                          "viscosity_components.repulsion", "N1", "N2", "pressure", "contacts_per_particle",
                          "frictional_contacts_per_particle", "max_overlap"})
    EXPECT_EQ(keys.count(key), 1u) << key;
}

TEST(TimeSeries, append_rejects_a_row_with_a_missing_or_an_unknown_column) {
  TimeSeries ts;
  ts.add_column(*find_quantity("strain"));
  ts.add_column(*find_quantity("viscosity"));
  ts.append({{"strain", 0.0}, {"viscosity", 2.0}});
  EXPECT_THROW(ts.append({{"strain", 0.1}}), std::invalid_argument);
  EXPECT_THROW(ts.append({{"strain", 0.1}, {"viscosity", 2.0}, {"viscosty", 2.0}}), std::invalid_argument);
  EXPECT_EQ(ts.rows(), 1u) << "a rejected row must not be half appended";
  EXPECT_EQ(ts.column("viscosity").size(), 1u);
  EXPECT_THROW(ts.column("N1"), std::out_of_range);  // in the table, not in this series
  EXPECT_EQ(ts.description("viscosity"), find_quantity("viscosity")->description);
}

TEST(RunRecord, every_quantity_is_a_dataset_with_the_tables_units_description_and_report) {
  const RunRecord& r = smooth_run();
  ASSERT_GT(r.series.rows(), 2u);
  const fs::path file = oobleck::testing::temp_dir("output_quantities_file") / "run.h5";
  write_run_file(file, r);
  const hdf5::File f = hdf5::File::open_read_only(file);
  const hdf5::Group ts = f.open_group("timeseries");
  std::string order;
  for (const OutputQuantity& q : kOutputQuantities) {
    const std::string name(q.name);
    order += (order.empty() ? "" : ",") + name;
    ASSERT_TRUE(ts.exists(name)) << name;
    const hdf5::Dataset d = ts.dataset(name);
    EXPECT_EQ(d.rows(), r.series.rows()) << name;
    EXPECT_EQ(d.read_attribute_string("units"), q.units) << name;
    EXPECT_EQ(d.read_attribute_string("description"), q.description) << name;
    const std::string report = d.read_attribute_string("report");
    EXPECT_EQ(report, q.reported_in(QuantityReport::summary)      ? "summary"
                      : q.reported_in(QuantityReport::observable) ? "observable"
                                                                  : "series")
        << name;
    if (q.reported_in(QuantityReport::summary)) EXPECT_EQ(d.read_attribute_string("summary_key"), q.summary_key());
    else EXPECT_FALSE(d.has_attribute("summary_key")) << name;
  }
  EXPECT_EQ(ts.child_names().size(), std::size(kOutputQuantities));
  EXPECT_EQ(ts.read_attribute_string("columns"), order);
  const RunRecord back = read_run_file(file);
  for (const OutputQuantity& q : kOutputQuantities)
    EXPECT_EQ(back.series.description(std::string(q.name)), q.description) << q.name;
}

TEST(RunSummary, reports_every_summary_quantity_and_its_mean_and_nothing_else_of_the_table) {
  const RunRecord& r = smooth_run();
  const nlohmann::json j = run_summary(r);
  for (const OutputQuantity& q : kOutputQuantities) {
    const auto key = pointer(q.summary_key());
    if (!q.reported_in(QuantityReport::summary)) {
      if (q.name != "strain") {  // strain is reported, as the strain done
        EXPECT_FALSE(j.contains(key)) << q.name;
      }
      continue;
    }
    ASSERT_TRUE(j.contains(key)) << q.name;
    ASSERT_TRUE(j["mean"].contains(key)) << q.name;
    EXPECT_EQ(j[key].get<double>(), r.series.column(q).back()) << q.name;
  }
  EXPECT_DOUBLE_EQ(j["strain"].get<double>(), 0.03);
}

TEST(RunSummary, evaluate_reports_the_summary_quantities_of_the_first_row_of_a_run) {
  const fs::path dir = oobleck::testing::temp_dir("output_quantities_evaluate");
  const CaseParameters p = load_case(oobleck::testing::write_smooth_case(dir));
  const Configuration conf = initial_configuration(p);
  const SuspensionSettings settings = settings_from_case(p);
  Suspension s(conf, settings);
  const std::vector<double> y = s.state();
  const Observation o = s.observe(conf.strain, y.data());
  const nlohmann::json j = observation_summary(o, settings.reference_rate, settings.control, observed_clusters(s));
  // `oobleck evaluate` and the first row of `oobleck run` observe the same state.
  const TimeSeries& first = smooth_run().series;
  for (const OutputQuantity* q : quantities_reported_in(QuantityReport::summary)) {
    const auto key = pointer(q->summary_key());
    ASSERT_TRUE(j.contains(key)) << q->name;
    const double row = first.column(*q).front();
    EXPECT_NEAR(j[key].get<double>(), row, 1e-12 * std::abs(row)) << q->name;
  }
}

TEST(Sweep, steady_columns_are_the_summary_quantities_in_table_order) {
  std::vector<std::string> expected;
  for (const OutputQuantity* q : quantities_reported_in(QuantityReport::summary)) expected.emplace_back(q->name);
  EXPECT_EQ(steady_columns(), expected);
  const RunStatistics s = run_statistics(smooth_run());
  for (const auto& name : expected) EXPECT_EQ(s.means.count(name), 1u) << name;
}

TEST(RunSummary, a_file_without_a_newer_quantity_still_summarizes_the_others) {
  RunRecord r;
  r.initial = oobleck::testing::random_configuration(8, 0.05, 1);
  for (const char* name : {"strain", "viscosity"}) r.series.add_column(*find_quantity(name));
  r.series.append({{"strain", 0.0}, {"viscosity", 3.0}});
  r.series.append({{"strain", 1.0}, {"viscosity", 5.0}});
  const nlohmann::json j = run_summary(r);
  EXPECT_EQ(j["viscosity"].get<double>(), 5.0);
  EXPECT_EQ(j["mean"]["viscosity"].get<double>(), 5.0);  // the last half: strain ≥ 0.5
  EXPECT_FALSE(j.contains("largest_cluster"));
  EXPECT_FALSE(j["mean"].contains("largest_cluster"));
}
