// The leading singular coefficients against references that do not come from the code:
// the published equal-sphere values and the published polynomials at λ = 7/5 as exact
// fractions, Reynolds' squeeze film between two spheres for every squeeze (X) term, the
// sphere–wall limit (λ → ∞) of Goldman, Cox & Brenner, and the physics every singular term
// obeys: a rigid-body motion of the pair, or two fixed spheres in a strain, meet no
// singular resistance (no relative motion of the surfaces across the gap).
#include <gtest/gtest.h>

#include <cmath>

#include "oobleck/hydrodynamics/resistance_functions.hpp"

namespace jo = oobleck::jeffrey_onishi;

namespace {
// The coefficient of 1/ξ (X) or log(1/ξ) (Y) at one λ = a2/a1.
struct Published {
  double lambda, xa11, ya11, yb11, yc11, yc12, xg11, yg11, yh11, yh12, xm11, xm12, ym11, ym12;
};
const Published kPublished[] = {
    // λ = 1, the equal-sphere values: Jeffrey & Onishi (1984) X^A_11 = 1/(4ξ), Y^A_11, Y^B_11,
    // Y^C_11, Y^C_12 = (1/6, −1/4, 1/5, 1/20) log(1/ξ) (also Kim & Karrila 1991, ch. 11);
    // Jeffrey (1992) X^G_11 = 3/(8ξ), Y^G_11 = 1/8, Y^H_11 = 1/40, Y^H_12 = 1/10, X^M_11 = X^M_12 =
    // 3/(20ξ), Y^M_11 = 3/25, Y^M_12 = 3/100.
    {1.0, 1.0 / 4, 1.0 / 6, -1.0 / 4, 1.0 / 5, 1.0 / 20, 3.0 / 8, 1.0 / 8, 1.0 / 40, 1.0 / 10, 3.0 / 20, 3.0 / 20,
     3.0 / 25, 3.0 / 100},
    // λ = 7/5, the published g polynomials (JO 1984: X^A g1 = 2λ²/(1+λ)³, Y^A g2 =
    // (4/15)λ(2+λ+2λ²)/(1+λ)³, Y^B g2 = −(1/5)λ(4+λ)/(1+λ)², Y^C g2 = (2/5)λ/(1+λ), Y^C_12 g4 =
    // (4/5)λ²/(1+λ)⁴; Jeffrey 1992: X^G 3λ²/(1+λ)³, Y^G (1/10)λ(4−λ+7λ²)/(1+λ)³, Y^H
    // (1/10)λ(2−λ)/(1+λ)², (1/20)λ²(1+7λ)/(1+λ)², X^M (6/5)λ²/(1+λ)³, (6/5)λ³/(1+λ)³, Y^M
    // (6/25)λ(1−λ+4λ²)/(1+λ)³, (3/50)λ²(7−10λ+7λ²)/(1+λ)³), evaluated by hand in exact fractions.
    {1.4, 245.0 / 864, 427.0 / 2160, -21.0 / 80, 7.0 / 30, 245.0 / 5184, 245.0 / 576, 119.0 / 720, 7.0 / 480,
     147.0 / 800, 49.0 / 288, 343.0 / 1440, 217.0 / 1200, 343.0 / 6000},
};

const double kSizeRatios[] = {0.25, 0.5, 1 / 1.4, 1.0, 1.4, 2.0, 4.0};
}  // namespace

TEST(ResistanceFunctions, leading_coefficients_match_the_published_values_for_equal_and_bidisperse_pairs) {
  for (const auto& p : kPublished) {
    SCOPED_TRACE(p.lambda);
    const double tol = 4e-16;  // the published values are exact fractions; the code rounds a few times
    EXPECT_NEAR(jo::xa11(p.lambda), p.xa11, tol);
    EXPECT_NEAR(jo::ya11(p.lambda), p.ya11, tol);
    EXPECT_NEAR(jo::yb11(p.lambda), p.yb11, tol);
    EXPECT_NEAR(jo::yc11(p.lambda), p.yc11, tol);
    EXPECT_NEAR(jo::yc12(p.lambda), p.yc12, tol);
    EXPECT_NEAR(jo::xg11(p.lambda), p.xg11, tol);
    EXPECT_NEAR(jo::yg11(p.lambda), p.yg11, tol);
    EXPECT_NEAR(jo::yh11(p.lambda), p.yh11, tol);
    EXPECT_NEAR(jo::yh12(p.lambda), p.yh12, tol);
    EXPECT_NEAR(jo::xm11(p.lambda), p.xm11, tol);
    EXPECT_NEAR(jo::xm12(p.lambda), p.xm12, tol);
    EXPECT_NEAR(jo::ym11(p.lambda), p.ym11, tol);
    EXPECT_NEAR(jo::ym12(p.lambda), p.ym12, tol);
  }
}

TEST(ResistanceFunctions, squeeze_terms_are_reynolds_squeeze_film_between_two_spheres) {
  // Reynolds lubrication between the paraboloids of two spheres at gap h: the film force is
  // F = 6πμ a*² V/h with the reduced radius a* = a1a2/(a1+a2), along the line of centres and
  // acting at each sphere's surface, so sphere α's stresslet is a_α F (dd − I/3). With
  // ξ = 2h/(a1+a2) and the normalizations of resistance_functions.hpp this gives each g:
  for (double l : kSizeRatios) {
    SCOPED_TRACE(l);
    const double a1 = 1.0, a2 = l, reduced = a1 * a2 / (a1 + a2), per_xi = 2 / (a1 + a2);  // h = ξ/per_xi
    const double film = 6 * reduced * reduced * per_xi;  // F/(πμV) · ξ
    EXPECT_NEAR(jo::xa11(l), film / (6 * a1), 1e-15);                            // F_1 by 6πμa1 V
    EXPECT_NEAR(jo::xa12(l), -film / (3 * (a1 + a2)), 1e-15);                    // by U_2, 3πμ(a1+a2)
    EXPECT_NEAR(jo::xa22(l), film / (6 * a2), 1e-15);                            // F_2 by 6πμa2 V
    EXPECT_NEAR(jo::xg11(l), a1 * film / (4 * a1 * a1), 1e-15);                  // S_1 by 4πμa1² V
    EXPECT_NEAR(jo::xg22(l), -a2 * film / (4 * a2 * a2), 1e-15);                 // S_2, d reversed
    // Fixed spheres in a strain E close at V = (a1+a2) d·E·d: S_1 = (20/3)πμa1³ (3/2) ΣX^M.
    EXPECT_NEAR(jo::xm11(l) + jo::xm12(l), a1 * film * (a1 + a2) / (10 * a1 * a1 * a1), 1e-15);
    EXPECT_NEAR(jo::xm22(l) + jo::xm21(l), a2 * film * (a1 + a2) / (10 * a2 * a2 * a2), 1e-15);
  }
}

TEST(ResistanceFunctions, rigid_motion_of_the_pair_meets_no_singular_force_torque_or_stresslet) {
  // The singular terms come from relative motion of the surfaces across the gap, so they
  // cancel for a rigid-body motion of the pair (a1 = 1 at the origin, a2 = λ at (1+λ)d, gap
  // → 0). In units πμ: F_1 = 6a1 Y^A_11 U_1 + 3(a1+a2) Y^A_12 U_2 + …, T_1 = 4a1² Y^B_11 (U_1×d)
  // + (a1+a2)² Y^B_12 (U_2×d) + 8a1³ Y^C_11 Ω + (a1+a2)³ Y^C_12 Ω, S_1 from G (4a1²) and H (8a1³).
  for (double l : kSizeRatios) {
    SCOPED_TRACE(l);
    const double a1 = 1.0, a2 = l, s = a1 + a2;
    // Translation U_1 = U_2: squeeze, shear and coupling rows.
    EXPECT_NEAR(6 * a1 * jo::xa11(l) + 3 * s * jo::xa12(l), 0.0, 1e-15);
    EXPECT_NEAR(6 * a1 * jo::ya11(l) + 3 * s * jo::ya12(l), 0.0, 1e-15);
    EXPECT_NEAR(4 * a1 * a1 * jo::yb11(l) + s * s * jo::yb12(l), 0.0, 1e-15);
    EXPECT_NEAR(jo::xg11(l) + jo::xg12(l), 0.0, 1e-15);
    EXPECT_NEAR(jo::yg11(l) + jo::yg12(l), 0.0, 1e-15);
    // Rotation Ω ⊥ d about the contact point: U_1 = −a1 Ω×d, U_2 = a2 Ω×d, ω_1 = ω_2 = Ω.
    // Torque on 1 (U×d = ∓a Ω):
    EXPECT_NEAR(4 * a1 * a1 * jo::yb11(l) * a1 - s * s * jo::yb12(l) * a2 + 8 * a1 * a1 * a1 * jo::yc11(l) +
                    s * s * s * jo::yc12(l),
                0.0, 1e-14);
    // Force on 1 along Ω×d (B̃ = Bᵀ turns Ω into −Ω×d):
    EXPECT_NEAR(-6 * a1 * a1 * jo::ya11(l) + 3 * s * a2 * jo::ya12(l) - 4 * a1 * a1 * jo::yb11(l) -
                    s * s * jo::yb21(l),
                0.0, 1e-14);
    // Stresslet of 1, the sym(d⊗(Ω×d)) part:
    EXPECT_NEAR(4 * a1 * a1 * (-a1 * jo::yg11(l) + a2 * jo::yg12(l)) + 8 * a1 * a1 * a1 * (jo::yh11(l) + jo::yh12(l)),
                0.0, 1e-14);
    // Fixed spheres in a strain with d·E·d = 0 (surfaces at rest): the M stresslet cancels the G
    // one of the relative velocity E·(x_1 − x_2) = −(a1+a2) E·d.
    EXPECT_NEAR(20.0 / 3 * a1 * a1 * a1 * (jo::ym11(l) + jo::ym12(l)) - 4 * a1 * a1 * s * jo::yg11(l), 0.0, 1e-14);
  }
}

TEST(ResistanceFunctions, pair_entries_follow_the_lambda_inversion_relations) {
  // Jeffrey & Onishi's relabelling of the spheres (λ → 1/λ, d → −d): X_22(λ) = X_11(1/λ),
  // Y^B_22(λ) = −Y^B_11(1/λ), and the 12 entries normalized by the pair are symmetric.
  for (double l : kSizeRatios) {
    SCOPED_TRACE(l);
    const double il = 1 / l;
    EXPECT_DOUBLE_EQ(jo::xa21(l), jo::xa12(l));
    EXPECT_DOUBLE_EQ(jo::xa22(l), jo::xa11(il));
    EXPECT_DOUBLE_EQ(jo::ya21(l), jo::ya12(l));
    EXPECT_DOUBLE_EQ(jo::ya22(l), jo::ya11(il));
    EXPECT_NEAR(jo::xa12(il), jo::xa12(l), 1e-15);
    EXPECT_NEAR(jo::ya12(il), jo::ya12(l), 1e-15);
    EXPECT_DOUBLE_EQ(jo::yb22(l), -jo::yb11(il));
    EXPECT_DOUBLE_EQ(jo::yb21(l), -jo::yb12(il));
    EXPECT_NEAR(jo::yc12(il), jo::yc12(l), 1e-15);
    EXPECT_DOUBLE_EQ(jo::yc21(l), jo::yc12(il));
    EXPECT_DOUBLE_EQ(jo::yc22(l), jo::yc11(il));
    // Stresslets: G odd in d, H and M even.
    EXPECT_DOUBLE_EQ(jo::xg22(l), -jo::xg11(il));
    EXPECT_DOUBLE_EQ(jo::xg21(l), -jo::xg12(il));
    EXPECT_DOUBLE_EQ(jo::yg22(l), -jo::yg11(il));
    EXPECT_DOUBLE_EQ(jo::yg21(l), -jo::yg12(il));
    EXPECT_DOUBLE_EQ(jo::yh22(l), jo::yh11(il));
    EXPECT_DOUBLE_EQ(jo::yh21(l), jo::yh12(il));
    EXPECT_DOUBLE_EQ(jo::xm22(l), jo::xm11(il));
    EXPECT_DOUBLE_EQ(jo::xm21(l), jo::xm12(il));
    EXPECT_DOUBLE_EQ(jo::ym22(l), jo::ym11(il));
    EXPECT_DOUBLE_EQ(jo::ym21(l), jo::ym12(il));
  }
}

TEST(ResistanceFunctions, sphere_wall_limit_matches_goldman_cox_brenner) {
  // λ → ∞ is a sphere near a plane (O'Neill & Stewartson 1967; Goldman, Cox & Brenner 1967):
  // F = 6πμa U (a/h) squeezing, F = 6πμa U (8/15) log(a/h) sliding, T = 8πμa³Ω (2/5) log(a/h)
  // rolling, and the coupling T = 4πμa² U (1/5) log(a/h). Here 1/ξ = (a1+a2)/2h, so the squeeze
  // g tends to 2/(1+λ); the log coefficients do not depend on the length in the logarithm.
  // λ → 0 is the same from the small sphere's side: its 22 entries.
  const double l = 1e7, tol = 1e-6;
  EXPECT_NEAR(jo::xa11(l) * (1 + l) / 2, 1.0, tol);
  EXPECT_NEAR(jo::ya11(l), 8.0 / 15, tol);
  EXPECT_NEAR(jo::yc11(l), 2.0 / 5, tol);
  EXPECT_NEAR(jo::yb11(l), -1.0 / 5, tol);
  const double s = 1e-7;
  EXPECT_NEAR(jo::xa22(s) * (1 + s) / (2 * s), 1.0, tol);
  EXPECT_NEAR(jo::ya22(s), 8.0 / 15, tol);
  EXPECT_NEAR(jo::yc22(s), 2.0 / 5, tol);
  EXPECT_NEAR(jo::yb22(s), 1.0 / 5, tol);  // d points from the wall to the sphere
}
