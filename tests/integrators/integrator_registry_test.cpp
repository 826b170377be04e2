// The integrator table is the one place a method is declared: every row builds and steps a
// two-sphere problem under its name, the case schema accepts exactly the rows and enforces
// what each row supports, and an unknown name lists the rows.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "integration_fixtures.hpp"
#include "oobleck/integrators/registry.hpp"
#include "oobleck/util/errors.hpp"
#include "oobleck/run/case_settings.hpp"

using namespace oobleck;
using namespace oobleck::integration_testing;

namespace {

// Two spheres approaching in shear (two_sphere_collision_test's pair): touching from strain 1.62 to 2.98.
constexpr double kStrain = 2.0;
Configuration approaching_pair() { return pair_in_box(1.0, 1.4, Vec3(10, 10, 10), Vec3(7.2, 10.1, 10.8)); }

// The overrides that select `row`, with a strain step for the fixed-step rows.
std::vector<std::string> selecting(const IntegratorRow& row, const std::string& events = "step-through") {
  std::vector<std::string> keys = {"integrator.method=" + std::string(row.name), "integrator.events=" + events};
  if (!row.adaptive()) keys.push_back("integrator.dt=1e-3");
  return keys;
}

std::string input_error(const std::string& toml, const std::vector<std::string>& overrides) {
  try {
    case_from(toml, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(IntegratorRegistry, rows_have_unique_names_and_say_what_they_are) {
  std::set<std::string_view> names;
  for (const IntegratorRow& row : integrator_table()) {
    EXPECT_TRUE(names.insert(row.name).second) << "two rows named " << row.name;
    EXPECT_NE(row.make, nullptr) << row.name;
    EXPECT_FALSE(row.description.empty()) << row.name;
    EXPECT_GE(row.order, 1) << row.name;
    EXPECT_EQ(find_integrator(row.name), &row);
  }
  EXPECT_EQ(find_integrator("rk4"), nullptr);
}

TEST(IntegratorRegistry, every_row_builds_and_integrates_a_sheared_pair_through_contact) {
  for (const IntegratorRow& row : integrator_table()) {
    std::vector<std::string> modes = {"step-through"};
    if (row.exact_events) modes.insert(modes.end(), {"contacts", "exact"});
    for (const std::string& events : modes) {
      SCOPED_TRACE(std::string(row.name) + ", events " + events);
      Integration run(approaching_pair(), case_from(sheared_pair_case(1.0), selecting(row, events)));
      EXPECT_EQ(run.integrator->name(), row.name);
      run.integrator->advance(kStrain);
      EXPECT_EQ(run.time(), kStrain);
      for (double v : run.state()) ASSERT_TRUE(std::isfinite(v));
      const IntegratorStats s = run.integrator->stats();
      EXPECT_GT(s.steps, 0);
      EXPECT_GT(s.rhs_evals, 0);
      if (!row.adaptive()) {
        EXPECT_GE(s.steps, 2000);  // dt = 1e-3 (halved steps count each half)
      }
      run.observe();
      bool touching = false;
      for (const auto& term : run.problem->force_balance().terms()) touching |= term.touching;
      EXPECT_TRUE(touching) << "the pair should touch at strain " << kStrain;
    }
  }
}

TEST(IntegratorRegistry, a_name_that_is_not_a_row_is_an_input_error_listing_every_row) {
  IntegratorParameters p;
  p.method = "rk4";
  Suspension problem(approaching_pair(), settings_from_case(case_from(sheared_pair_case(1.0))));
  try {
    make_integrator(p, problem, 0.0);
    FAIL() << "rk4 was accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'rk4' is not an integrator"), std::string::npos) << message;
    for (const IntegratorRow& row : integrator_table())
      EXPECT_NE(message.find(std::string(row.name)), std::string::npos) << message;
  }
  // The case schema's accepted values are the rows, in the table's order.
  const std::string schema = input_error(sheared_pair_case(1.0), {"integrator.method=rk4"});
  std::string listed;
  for (const IntegratorRow& row : integrator_table()) listed += (listed.empty() ? "" : ", ") + std::string(row.name);
  EXPECT_NE(schema.find("(accepted: " + listed + ")"), std::string::npos) << schema;
}

TEST(IntegratorRegistry, the_case_schema_enforces_what_each_row_supports) {
  const std::string toml = sheared_pair_case(1.0);
  for (const IntegratorRow& row : integrator_table()) {
    SCOPED_TRACE(std::string(row.name));
    for (const std::string events : {"exact", "contacts"}) {
      const std::string located = input_error(toml, selecting(row, events));
      if (row.exact_events)
        EXPECT_EQ(located, "");
      else
        EXPECT_NE(located.find("integrator.events = \"" + events + "\" needs a method that locates events"),
                  std::string::npos)
            << located;
    }
    const std::string without_dt = input_error(toml, {"integrator.method=" + std::string(row.name)});
    if (row.step_control == StepControl::dt)
      EXPECT_NE(without_dt.find("needs integrator.dt"), std::string::npos) << without_dt;
    else
      EXPECT_EQ(without_dt, "");
    std::string stress_toml = toml;
    stress_toml.replace(stress_toml.find("shear_rate = 1000"), 17, "stress = 1000");
    const std::string stress = input_error(stress_toml, selecting(row));
    if (row.dae_form)
      EXPECT_NE(stress.find("supports rate control only"), std::string::npos) << stress;
    else
      EXPECT_EQ(stress, "");
  }
}

TEST(IntegratorRegistry, the_table_text_has_one_line_per_row) {
  const std::string text = integrator_table_text();
  std::size_t lines = 0;
  for (char c : text) lines += c == '\n';
  EXPECT_EQ(lines, integrator_table().size());
  for (const IntegratorRow& row : integrator_table()) {
    EXPECT_NE(text.find(std::string(row.name)), std::string::npos);
    EXPECT_NE(text.find(std::string(row.description)), std::string::npos);
  }
}
