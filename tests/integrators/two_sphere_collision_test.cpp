// Two spheres (a = 1 and 1.4) brought into frictional contact by the shear, through
// contact (stick, then slide) and apart again: every integrator converges to the same
// trajectory, the same contact interval and the same peak contact force. And the same
// collision without lubrication or friction against an independent integration of the
// closed-form pair law (a different method, written in this file).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "integration_fixtures.hpp"

using namespace oobleck;
using namespace oobleck::integration_testing;

namespace {

// The pair starts apart (reduced gap 0.42) in the compressional quadrant of u = γ̇ z x̂.
// The shear presses it into contact at strain ≈ 1.62 (regularization 0.05 lets the gap
// close), the contact sticks, starts sliding at ≈ 2.63 and opens at ≈ 2.98 in the
// extensional quadrant; the pair then drifts apart. Repulsion 1/Γ̇ = 0.001 is negligible.
Configuration colliding_pair() { return pair_in_box(1.0, 1.4, Vec3(10, 10, 10), Vec3(7.2, 10.1, 10.8)); }

const std::string kCollisionCase = sheared_pair_case(1.0);

constexpr double kEndStrain = 6.0;
constexpr double kRowInterval = 0.005;  // fine rows: the peak and the contact interval are sampled at 0.005

struct CollisionHistory {
  std::vector<Configuration> rows;  // every 0.1 strain (trajectory comparison)
  double peak_force = 0;            // largest spring normal force, parabola through the largest row
  double contact_start = -1, contact_end = -1;  // first and last touching rows
  bool slid = false;
};

CollisionHistory run_collision(const std::vector<std::string>& overrides) {
  Integration run(colliding_pair(), case_from(kCollisionCase, overrides));
  CollisionHistory h;
  std::vector<double> force;
  const int rows = static_cast<int>(std::lround(kEndStrain / kRowInterval));
  const int per_configuration = static_cast<int>(std::lround(0.1 / kRowInterval));
  for (int k = 1; k <= rows; ++k) {
    const double t = k * kRowInterval;
    run.integrator->advance(t);
    run.observe();
    const auto& terms = run.problem->force_balance().terms();
    double fn = 0;
    for (const auto& term : terms) {
      if (!term.touching) continue;
      fn = std::max(fn, term.contact.normal_force);
      if (h.contact_start < 0) h.contact_start = t;
      h.contact_end = t;
      h.slid |= term.contact.sliding;
    }
    force.push_back(fn);
    if (k % per_configuration == 0) h.rows.push_back(run.configuration());
  }
  const auto top = std::max_element(force.begin() + 1, force.end() - 1);
  const double fm = top[-1], f0 = top[0], fp = top[1];
  h.peak_force = f0 + 0.125 * (fp - fm) * (fp - fm) / (2 * f0 - fm - fp);  // vertex of the parabola
  return h;
}

double trajectory_difference(const CollisionHistory& a, const CollisionHistory& b) {
  double d = 0;
  for (std::size_t k = 0; k < a.rows.size(); ++k) d = std::max(d, max_position_difference(a.rows[k], b.rows[k]));
  return d;
}

// Tight-tolerance BDF with exact events: the reference trajectory (≈ 0.1 s).
const CollisionHistory& reference() {
  static const CollisionHistory r = run_collision(
      {"integrator.method=bdf", "integrator.rtol=1e-10", "integrator.atol=1e-13", "integrator.events=exact"});
  return r;
}

void expect_agreement(const CollisionHistory& h, const std::string& what, double force_tolerance,
                      double position_tolerance) {
  const CollisionHistory& r = reference();
  EXPECT_NEAR(h.peak_force, r.peak_force, force_tolerance * r.peak_force)
      << what << ": peak normal force " << fmt::format("{:.7f} vs {:.7f}", h.peak_force, r.peak_force);
  EXPECT_LE(trajectory_difference(h, r), position_tolerance) << what;
  EXPECT_NEAR(h.contact_start, r.contact_start, 1.5 * kRowInterval) << what;
  EXPECT_NEAR(h.contact_end, r.contact_end, 1.5 * kRowInterval) << what;
  EXPECT_TRUE(h.slid) << what << ": the contact should slide before it opens";
}

}  // namespace

TEST(TwoSphereCollision, reference_run_goes_through_contact_sticks_slides_and_separates) {
  // The story the integrator comparisons below rely on (the numbers are checked against an
  // independent integration in the drag-only test at the end of this file).
  const CollisionHistory& r = reference();
  EXPECT_GT(r.contact_start, 0.5);
  EXPECT_GT(r.contact_end, r.contact_start + 0.5);
  EXPECT_LT(r.contact_end, kEndStrain - 1);
  EXPECT_TRUE(r.slid);
  EXPECT_GT(r.peak_force, 0.0);
}

// Step-through switches contact and stick/slip at step ends, so each switch lags by up to
// one step: the trajectory error is limited by the steps at the events, not by rtol alone
// (measured 1.3e-5 at rtol 1e-8 against 5e-7 with exact events). It must still shrink as
// rtol tightens.
TEST(TwoSphereCollision, bdf_step_through_converges_to_the_reference) {
  const CollisionHistory coarse = run_collision({"integrator.method=bdf", "integrator.rtol=1e-6", "integrator.atol=1e-9"});
  const CollisionHistory fine = run_collision({"integrator.method=bdf", "integrator.rtol=1e-8", "integrator.atol=1e-11"});
  expect_agreement(fine, "bdf rtol 1e-8", 1e-5, 3e-5);
  EXPECT_LT(trajectory_difference(fine, reference()), 0.5 * trajectory_difference(coarse, reference()));
}

// Step-through with contact roots: a step ends where the contact starts and where it ends, so
// neither lags; stick/slip still switches at step ends.
TEST(TwoSphereCollision, bdf_contact_roots_converge_to_the_reference) {
  const std::vector<std::string> roots = {"integrator.method=bdf", "integrator.events=contacts"};
  auto with = [&](std::vector<std::string> o, const char* rtol, const char* atol) {
    o.insert(o.end(), {std::string("integrator.rtol=") + rtol, std::string("integrator.atol=") + atol});
    return run_collision(o);
  };
  const CollisionHistory coarse = with(roots, "1e-6", "1e-9"), fine = with(roots, "1e-8", "1e-11");
  const CollisionHistory plain = with({"integrator.method=bdf"}, "1e-6", "1e-9");
  expect_agreement(fine, "bdf contact roots rtol 1e-8", 1e-5, 3e-5);
  const double d_coarse = trajectory_difference(coarse, reference()), d_fine = trajectory_difference(fine, reference());
  const double d_plain = trajectory_difference(plain, reference());
  fmt::print("contact roots: {:.3g} at rtol 1e-6, {:.3g} at 1e-8; plain step-through {:.3g} at 1e-6\n", d_coarse, d_fine, d_plain);
  EXPECT_LT(d_fine, 0.5 * d_coarse);
  EXPECT_LT(d_coarse, d_plain);
}

// Root finding on contact start/end and stick/slip, stop, switch, reinit.
TEST(TwoSphereCollision, bdf_exact_events_agrees_with_the_reference) {
  expect_agreement(run_collision({"integrator.method=bdf", "integrator.rtol=1e-8", "integrator.atol=1e-11",
                                  "integrator.events=exact"}),
                   "bdf exact events rtol 1e-8", 1e-5, 1e-5);
}

TEST(TwoSphereCollision, bdf_dae_converges_to_the_reference) {
  const CollisionHistory coarse = run_collision({"integrator.method=bdf-dae", "integrator.rtol=1e-6", "integrator.atol=1e-9"});
  const CollisionHistory fine = run_collision({"integrator.method=bdf-dae", "integrator.rtol=1e-8", "integrator.atol=1e-11"});
  expect_agreement(fine, "bdf-dae rtol 1e-8", 1e-5, 3e-5);
  EXPECT_LT(trajectory_difference(fine, reference()), 0.5 * trajectory_difference(coarse, reference()));
}

TEST(TwoSphereCollision, predictor_corrector_converges_to_the_reference) {
  const CollisionHistory coarse = run_collision({"integrator.method=predictor-corrector", "integrator.dt=1e-4"});
  const CollisionHistory fine = run_collision({"integrator.method=predictor-corrector", "integrator.dt=1e-5"});
  expect_agreement(fine, "predictor-corrector dt 1e-5", 1e-5, 1e-5);
  EXPECT_LT(trajectory_difference(fine, reference()), 0.2 * trajectory_difference(coarse, reference()));
}

TEST(TwoSphereCollision, euler_converges_to_the_reference) {
  const CollisionHistory coarse = run_collision({"integrator.method=euler", "integrator.dt=1e-4"});
  const CollisionHistory fine = run_collision({"integrator.method=euler", "integrator.dt=1e-5"});
  expect_agreement(fine, "euler dt 1e-5", 1e-4, 1e-4);
  EXPECT_LT(trajectory_difference(fine, reference()), 0.2 * trajectory_difference(coarse, reference()));
}

TEST(TwoSphereCollision, backward_euler_agrees_with_the_reference) {
  expect_agreement(run_collision({"integrator.method=backward-euler", "integrator.dt=1e-4", "integrator.atol=1e-12"}),
                   "backward-euler dt 1e-4", 1e-3, 1e-3);
}

TEST(PhysicsTwoSphereCollision, backward_euler_converges_to_the_reference) {
  const CollisionHistory coarse =
      run_collision({"integrator.method=backward-euler", "integrator.dt=1e-4", "integrator.atol=1e-12"});
  const CollisionHistory fine =
      run_collision({"integrator.method=backward-euler", "integrator.dt=1e-5", "integrator.atol=1e-12"});
  expect_agreement(fine, "backward-euler dt 1e-5", 1e-4, 1e-4);
  EXPECT_LT(trajectory_difference(fine, reference()), 0.2 * trajectory_difference(coarse, reference()));
}

// ---------------------------------------------------------------------------------------
// A different method for the same kind of collision: with Stokes drag only (no lubrication)
// and no friction the pair law has a closed form, so the separation r = x_j − x_i obeys a
// 3-variable ODE written here from the model (docs/model.md) and integrated by RK4, with the
// contact switch located by bisection. With 6πη0 = 1 a sphere moves at U = U∞ + F/a, so
// ṙ = γ̇ r_z x̂ − (1/a_i + 1/a_j) F_i, and in contact F_i = −k_n ā(−h) n + ζ_n (n·ṙ) n − F_R n with
// ζ_n = 8 k_n t_n a_i²a_j²/(a_i+a_j)³ (LF_DEM's; the dashpot makes the normal part implicit:
// solved by hand below) and the
// repulsion F_R = F_R* a*(e^{−h/λ_D}, 1 in overlap). Its range taper (at ξ > 0.45, where
// F_R < 1e-8) is left out. Friction is left to the integrator comparisons above.
namespace {

struct FrictionlessDragOnlyPair {
  double ai = 1.0, aj = 1.4, kn = 1e4, tn = 1e-3, repulsion = 1e-3, debye = 0.05;  // the collision case

  double gap(const Vec3& r) const { return r.norm() - ai - aj; }
  double normal_force(const Vec3& r) const { return gap(r) < 0 ? -kn * 0.5 * (ai + aj) * gap(r) : 0.0; }

  Vec3 rate(const Vec3& r, bool touching) const {
    const double h = gap(r), m = 1 / ai + 1 / aj, abar = 0.5 * (ai + aj), a_star = ai * aj / (ai + aj);
    const Vec3 n = r.normalized(), affine(r.z(), 0, 0);  // U∞(x_j) − U∞(x_i) at γ̇ = 1
    const double fr = repulsion * a_star * (h > 0 ? std::exp(-h / debye) : 1.0);
    if (!touching) return affine + m * fr * n;
    const double fn = -kn * abar * h, zeta = 8 * kn * tn * ai * ai * aj * aj / std::pow(ai + aj, 3);
    const double approach = (affine.dot(n) + m * (fn + fr)) / (1 + m * zeta);  // n·ṙ
    return approach * n + (affine - n * affine.dot(n));
  }
  Vec3 rk4(const Vec3& r, double dt, bool touching) const {
    const Vec3 k1 = rate(r, touching), k2 = rate(r + 0.5 * dt * k1, touching), k3 = rate(r + 0.5 * dt * k2, touching),
               k4 = rate(r + dt * k3, touching);
    return r + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
};

struct IndependentHistory {
  std::vector<Vec3> separations;     // r every 0.1 strain
  std::vector<double> normal_force;  // every kRowInterval
  double contact_start = -1, contact_end = -1;
};

IndependentHistory integrate_frictionless(const FrictionlessDragOnlyPair& pair, Vec3 r, double dt) {
  IndependentHistory out;
  bool touching = false;
  double t = 0;
  const int rows = static_cast<int>(std::lround(kEndStrain / kRowInterval));
  for (int k = 1; k <= rows; ++k) {
    const double row = k * kRowInterval;
    while (t < row - 1e-13) {
      const double step = std::min(dt, row - t);
      Vec3 next = pair.rk4(r, step, touching);
      double taken = step;
      if ((pair.gap(next) < 0) != touching) {
        double lo = 0, hi = step;  // bisect for h = 0: the motion is smooth on either side
        for (int it = 0; it < 60; ++it) {
          const double mid = 0.5 * (lo + hi);
          ((pair.gap(pair.rk4(r, mid, touching)) < 0) == touching ? lo : hi) = mid;
        }
        next = pair.rk4(r, hi, touching), taken = hi;
        (touching ? out.contact_end : out.contact_start) = t + hi;
        touching = !touching;
      }
      r = next, t += taken;
    }
    t = row;
    out.normal_force.push_back(pair.normal_force(r));
    if (k % static_cast<int>(std::lround(0.1 / kRowInterval)) == 0) out.separations.push_back(r);
  }
  return out;
}

}  // namespace

// The code's BDF (rtol 1e-10, step-through events) on that pair. The reference converges to
// 1e-10 (dt 1e-4 against 2e-5, measured), so the comparison measures the code: positions to
// 4e-8 and forces to 4e-6 (measured), except within 0.01 after the onset, where a step-through
// switch lags by up to a step and the dashpot transient (decay 1e-3 strain) is still open.
// (With events = "exact" and μ = 0 the contact never leaves `stick`: the Coulomb root starts at
// exactly zero at the onset. Reported; not this test's subject.)
TEST(TwoSphereCollision, frictionless_drag_only_pair_follows_an_independent_integration_of_the_pair_law) {
  const Configuration start = colliding_pair();
  const Vec3 r0 = start.box.minimum_image(start.positions[1] - start.positions[0], start.strain);
  const IndependentHistory ref = integrate_frictionless(FrictionlessDragOnlyPair{}, r0, 1e-4);
  ASSERT_GT(ref.contact_start, 0.5);
  ASSERT_GT(ref.contact_end, ref.contact_start + 1);  // the pair turns around in contact and separates
  Integration run(start, case_from(kCollisionCase, {"hydrodynamics.lubrication=none", "contact.mu=0", "integrator.method=bdf",
                                                    "integrator.rtol=1e-10", "integrator.atol=1e-13"}));
  double first_touching = -1, last_touching = -1, peak = 0, reference_peak = 0;
  const int rows = static_cast<int>(std::lround(kEndStrain / kRowInterval));
  for (int k = 1; k <= rows; ++k) {
    const double t = k * kRowInterval;
    run.integrator->advance(t);
    run.observe();
    double fn = 0;
    for (const auto& term : run.problem->force_balance().terms())
      if (term.touching) fn = std::max(fn, term.contact.normal_force);
    if (fn > 0 && first_touching < 0) first_touching = t;
    if (fn > 0) last_touching = t;
    peak = std::max(peak, fn);
    reference_peak = std::max(reference_peak, ref.normal_force[k - 1]);
    if (t > ref.contact_start + 0.01) {
      EXPECT_NEAR(fn, ref.normal_force[k - 1], 1e-5) << "strain " << t;
    }
    if (k % static_cast<int>(std::lround(0.1 / kRowInterval)) == 0) {
      const Configuration c = run.configuration();
      const Vec3 r = c.box.minimum_image(c.positions[1] - c.positions[0], c.strain);
      EXPECT_LT((r - ref.separations[k / 20 - 1]).norm(), 1e-6) << "strain " << t;
    }
  }
  // Touching rows: the first row at or after the located onset, the last before the located end.
  EXPECT_NEAR(first_touching, std::ceil(ref.contact_start / kRowInterval) * kRowInterval, 1e-9);
  EXPECT_NEAR(last_touching, std::floor(ref.contact_end / kRowInterval) * kRowInterval, 1e-9);
  EXPECT_NEAR(peak, reference_peak, 1e-5);
}
