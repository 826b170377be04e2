// A pair pressed together by the shear in the compressional quadrant with a small friction
// coefficient (μ = 0.1): the contact slides with |F_t| = μ F_n exactly; when the pair rotates
// past the compressional axis the tangential slip reverses and the contact sticks (the
// stretch is wound back through zero); it slides again the other way until it opens.
// Every integrator must show the same phases at the same strains.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "integration_fixtures.hpp"

using namespace oobleck;
using namespace oobleck::integration_testing;

namespace {

constexpr double kMu = 0.1;
constexpr double kRowInterval = 0.005;
constexpr double kEndStrain = 2.5;

// Surface gap 0.002, line of centres in the flow-gradient plane at 160° from the flow axis
// (compressional quadrant): the shear closes the gap at once and presses the pair.
Configuration pressed_pair() {
  const double distance = 2.4 + 0.002, angle = 160.0 * std::numbers::pi / 180.0;
  return pair_in_box(1.0, 1.4, Vec3(10, 10, 10), Vec3(10 + distance * std::cos(angle), 10, 10 + distance * std::sin(angle)));
}

const std::string kSlidingCase = sheared_pair_case(kMu);

struct ContactRow {
  double strain = 0;
  bool touching = false, sliding = false;
  double normal_force = 0;
  Vec3 tangential_force = Vec3::Zero(), normal = Vec3::UnitX();
  double ratio() const { return tangential_force.norm() / normal_force; }  // |F_t| / F_n
  // F_t along the in-plane tangent ŷ × n (the pair stays in the flow-gradient plane).
  double signed_tangential() const { return tangential_force.dot(Vec3::UnitY().cross(normal)); }
};

std::vector<ContactRow> run_pair(const std::vector<std::string>& overrides) {
  Integration run(pressed_pair(), case_from(kSlidingCase, overrides));
  std::vector<ContactRow> rows;
  const int n = static_cast<int>(std::lround(kEndStrain / kRowInterval));
  for (int k = 1; k <= n; ++k) {
    run.integrator->advance(k * kRowInterval);
    run.observe();
    const auto& terms = run.problem->force_balance().terms();
    EXPECT_EQ(terms.size(), 1u);
    ContactRow r;
    r.strain = k * kRowInterval;
    r.touching = terms[0].touching;
    r.sliding = terms[0].contact.sliding;
    r.normal_force = terms[0].contact.normal_force;
    r.tangential_force = terms[0].contact.tangential_force;
    r.normal = terms[0].geometry.normal;
    rows.push_back(r);
  }
  return rows;
}

// The phases of the contact, read off the rows.
struct Phases {
  double first_slide = -1;  // first sliding row
  double stuck = -1;        // first row clearly inside the cone after it (slip reversed)
  double reslide = -1;      // first sliding row after that
  double opened = -1;       // first row apart after the contact
  bool wound_back = true;   // |F_t| decreases from `stuck` until F_t changes direction
  bool reversed = false;    // F_t at `reslide` points against F_t in the first sliding phase (in the pair frame)
  bool slid_while_stuck = false;
};

Phases phases_of(const std::vector<ContactRow>& rows) {
  Phases p;
  std::size_t k = 0;
  for (; k < rows.size() && !(rows[k].touching && rows[k].sliding); ++k) {}
  if (k == rows.size()) return p;
  p.first_slide = rows[k].strain;
  const double first_sign = rows[k].signed_tangential() > 0 ? 1 : -1;
  for (; k < rows.size() && !(rows[k].touching && rows[k].ratio() < kMu * (1 - 1e-3)); ++k) {}
  if (k == rows.size()) return p;
  p.stuck = rows[k].strain;
  // Stuck and wound back: |F_t| falls while F_t still points the first way.
  for (++k; k < rows.size() && first_sign * rows[k].signed_tangential() > 0; ++k) {
    p.wound_back &= rows[k].tangential_force.norm() < rows[k - 1].tangential_force.norm();
    p.slid_while_stuck |= rows[k].sliding;
  }
  for (; k < rows.size() && !(rows[k].touching && rows[k].sliding); ++k) {}
  if (k == rows.size()) return p;
  p.reslide = rows[k].strain;
  p.reversed = first_sign * rows[k].signed_tangential() < -0.999 * rows[k].tangential_force.norm();
  for (; k < rows.size() && rows[k].touching; ++k) {}
  if (k < rows.size()) p.opened = rows[k].strain;
  return p;
}

// `stick_excess`: how far over the cone a stuck row may be, relative (0 up to round-off).
void expect_slides_sticks_after_reversal_and_slides_back(const std::vector<std::string>& overrides,
                                                           const std::string& what, double stick_excess) {
  SCOPED_TRACE(what);
  const std::vector<ContactRow> rows = run_pair(overrides);
  int sliding_rows = 0;
  for (const ContactRow& r : rows) {
    if (!r.touching) continue;
    ASSERT_GT(r.normal_force, 0) << "strain " << r.strain;
    if (r.sliding) {
      ++sliding_rows;
      EXPECT_NEAR(r.tangential_force.norm(), kMu * r.normal_force, 1e-12 * kMu * r.normal_force)
          << "sliding at strain " << r.strain;
    } else {
      EXPECT_LE(r.tangential_force.norm(), kMu * r.normal_force * (1 + stick_excess + 1e-12))
          << "stuck at strain " << r.strain;
    }
  }
  EXPECT_GT(sliding_rows, 100);
  const Phases p = phases_of(rows);
  // Reference phases (BDF rtol 1e-10): contact and sliding from 0.035-0.04, slip reverses
  // at ≈ 1.0 (line of centres ≈ 140°), slides back from ≈ 1.34, opens at ≈ 2.34.
  EXPECT_NEAR(p.first_slide, 0.04, 0.011);
  EXPECT_NEAR(p.stuck, 1.005, 0.011);
  EXPECT_NEAR(p.reslide, 1.34, 0.011);
  EXPECT_NEAR(p.opened, 2.34, 0.011);
  EXPECT_TRUE(p.wound_back) << "after the reversal the stretch must be wound back (stuck)";
  EXPECT_FALSE(p.slid_while_stuck);
  EXPECT_TRUE(p.reversed) << "the second sliding phase must push the other way";
}

}  // namespace

TEST(SlidingContact, bdf_step_through_slides_on_the_cone_and_sticks_after_the_slip_reverses) {
  // Step-through holds stick/slip over each step and switches slip → stick at a step end
  // with the stretch where the slip left it, up to the relaxation lag above the cone
  // (measured 3e-5 relative): a stuck row may exceed μ F_n by that much.
  expect_slides_sticks_after_reversal_and_slides_back(
      {"integrator.method=bdf", "integrator.rtol=1e-8", "integrator.atol=1e-11"}, "bdf", 1e-4);
}

TEST(SlidingContact, bdf_exact_events_slides_on_the_cone_and_sticks_after_the_slip_reverses) {
  expect_slides_sticks_after_reversal_and_slides_back(
      {"integrator.method=bdf", "integrator.rtol=1e-8", "integrator.atol=1e-11", "integrator.events=exact"},
      "bdf exact events", 0);
}

TEST(SlidingContact, bdf_dae_slides_on_the_cone_and_sticks_after_the_slip_reverses) {
  expect_slides_sticks_after_reversal_and_slides_back(
      {"integrator.method=bdf-dae", "integrator.rtol=1e-8", "integrator.atol=1e-11"}, "bdf-dae", 1e-4);
}

TEST(SlidingContact, fixed_step_methods_slide_on_the_cone_and_stick_after_the_slip_reverses) {
  // The Coulomb projection after each step keeps every stuck row inside the cone.
  expect_slides_sticks_after_reversal_and_slides_back({"integrator.method=predictor-corrector", "integrator.dt=1e-4"},
                                                      "predictor-corrector", 0);
  expect_slides_sticks_after_reversal_and_slides_back({"integrator.method=euler", "integrator.dt=1e-4"}, "euler", 0);
  expect_slides_sticks_after_reversal_and_slides_back({"integrator.method=backward-euler", "integrator.dt=1e-4"},
                                                      "backward-euler", 0);
}

TEST(SlidingContact, backward_euler_halves_a_step_newton_cannot_solve_and_finishes) {
  // dt = 0.5 is 500 dashpot times, rows every 0.5: KINSOL fails on 1 step (measured), redone
  // as halves. dt = 0.02 used to fail on 3 steps, when a held contact that opened within the
  // step still pulled (its spring now takes the overlap as zero): up to dt = 0.25 no step fails.
  Integration run(pressed_pair(), case_from(kSlidingCase, {"integrator.method=backward-euler", "integrator.dt=0.5"}));
  for (int k = 1; k <= 5; ++k) run.integrator->advance(0.5 * k);
  const IntegratorStats s = run.integrator->stats();
  EXPECT_DOUBLE_EQ(run.time(), kEndStrain);
  EXPECT_GT(s.nonlinear_fails, 0) << "no step needed halving: the test no longer exercises the fallback";
  EXPECT_GT(s.steps, 5) << "halved steps are counted as steps";
}
