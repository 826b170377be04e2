// Continuing a step-through run with exact events: the checkpoint holds step-through's modes, not exact events', so
// the pairs touching at the checkpoint must stay in contact (not be released as separated).
#include <gtest/gtest.h>

#include "app/app_test_cases.hpp"
#include "oobleck/io/case_file.hpp"
#include "oobleck/run/simulation.hpp"
#include "test_support.hpp"

using namespace oobleck;

TEST(Resume, step_through_checkpoint_continued_with_exact_events_keeps_its_contacts) {
  const auto dir = oobleck::testing::temp_dir("resume_exact_events");
  const auto case_file = oobleck::testing::write_contact_case(dir);
  SimulationOptions o;
  o.progress = false;
  o.run_file = dir / "run.h5";
  Simulation first(load_case(case_file, {"integrator.method=bdf", "integrator.rtol=1e-5", "run.strain=0.3",
                                         "run.checkpoint_interval=0.1"}),
                   o);
  ASSERT_EQ(first.run(), 0);
  const double z_before = first.record().series.column("contacts_per_particle").back();
  ASSERT_GT(z_before, 0) << "the pair must be touching at the checkpoint";
  auto continued = Simulation::resume(o.run_file, 0.35, o, {"integrator.events=exact"});
  ASSERT_EQ(continued->run(), 0);
  const auto& z = continued->record().series.column("contacts_per_particle");
  EXPECT_EQ(z.back(), z_before) << "the contact was dropped when the run continued with exact events";
}
