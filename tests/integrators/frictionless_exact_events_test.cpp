// Exact events with μ = 0: a frictionless contact slides from the moment it forms (its cone
// is zero at every overlap), so it never carries a tangential spring force. Before the fix the
// Coulomb stick root cone − |ξ_t| started at exactly zero (zero stretch against a zero cone),
// CVODE set it inactive, and the contact stayed stuck with an uncapped spring.
#include <gtest/gtest.h>

#include "integration_fixtures.hpp"

using namespace oobleck;
using namespace oobleck::integration_testing;

TEST(FrictionlessExactEvents, a_contact_without_friction_slides_from_its_start_and_carries_no_tangential_force) {
  // The collision pair of the stall and collision tests, pressed into contact by strain ≈ 1.6.
  const Configuration pair = pair_in_box(1.0, 1.4, Vec3(10, 10, 10), Vec3(7.2, 10.1, 10.8));
  Integration run(pair, case_from(sheared_pair_case(0.0), {"integrator.method=bdf", "integrator.events=exact",
                                                           "integrator.rtol=1e-8", "integrator.atol=1e-11"}));
  int touching_checks = 0;
  for (double strain = 1.5; strain <= 2.5; strain += 0.05) {
    run.integrator->advance(strain);
    const Observation o = run.observe();
    const PairTerms& t = run.problem->force_balance().terms()[0];
    if (!t.touching) continue;
    ++touching_checks;
    SCOPED_TRACE(strain);
    EXPECT_EQ(run.problem->modes()[0], ContactMode::slip);
    EXPECT_LT(t.contact.tangential_force.norm(), 1e-9 * t.contact.normal_force);
    EXPECT_EQ(o.counts.frictional, 0);
  }
  EXPECT_GT(touching_checks, 2);
}
