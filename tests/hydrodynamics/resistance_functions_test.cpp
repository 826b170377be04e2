// Pins every leading resistance coefficient to its published form (Jeffrey & Onishi 1984,
// Jeffrey 1992) at λ = 1 and λ = 1.4, and the λ → 1/λ symmetry relations.
#include <gtest/gtest.h>

#include <cmath>

#include "oobleck/hydrodynamics/resistance_functions.hpp"

namespace jo = oobleck::jeffrey_onishi;

namespace {
struct Published {
  double lambda, xa11, ya11, yb11, yc11, yc12, xg11, yg11, yh11, yh12, xm11, xm12, ym11, ym12;
};
// λ = 1: the classic equal-sphere values (e.g. X^A_11 = 1/4ξ, Y^A_11 = (1/6) log, Y^C_12 = (1/20) log).
// λ = 1.4: the published polynomials evaluated independently.
const Published kPublished[] = {
    {1.0, 0.25, 1.0 / 6, -0.25, 0.2, 0.05, 0.375, 0.125, 0.025, 0.1, 0.15, 0.15, 0.12, 0.03},
    {1.4, 0.2835648148148148, 0.19768518518518519, -0.2625, 0.2333333333333333, 0.0472608024691358,
     0.4253472222222222, 0.16527777777777775, 0.014583333333333335, 0.18374999999999997, 0.1701388888888889,
     0.23819444444444443, 0.18083333333333332, 0.05716666666666664},
};
}  // namespace

TEST(ResistanceFunctions, leading_coefficients_match_jeffrey_onishi_for_equal_and_bidisperse_pairs) {
  for (const auto& p : kPublished) {
    SCOPED_TRACE(p.lambda);
    EXPECT_DOUBLE_EQ(jo::xa11(p.lambda), p.xa11);
    EXPECT_DOUBLE_EQ(jo::ya11(p.lambda), p.ya11);
    EXPECT_DOUBLE_EQ(jo::yb11(p.lambda), p.yb11);
    EXPECT_DOUBLE_EQ(jo::yc11(p.lambda), p.yc11);
    EXPECT_DOUBLE_EQ(jo::yc12(p.lambda), p.yc12);
    EXPECT_DOUBLE_EQ(jo::xg11(p.lambda), p.xg11);
    EXPECT_DOUBLE_EQ(jo::yg11(p.lambda), p.yg11);
    EXPECT_DOUBLE_EQ(jo::yh11(p.lambda), p.yh11);
    EXPECT_DOUBLE_EQ(jo::yh12(p.lambda), p.yh12);
    EXPECT_DOUBLE_EQ(jo::xm11(p.lambda), p.xm11);
    EXPECT_DOUBLE_EQ(jo::xm12(p.lambda), p.xm12);
    EXPECT_DOUBLE_EQ(jo::ym11(p.lambda), p.ym11);
    EXPECT_DOUBLE_EQ(jo::ym12(p.lambda), p.ym12);
  }
}

TEST(ResistanceFunctions, pair_entries_follow_the_lambda_inversion_relations) {
  for (double l : {1.0, 1.4, 1 / 1.4, 2.0}) {
    SCOPED_TRACE(l);
    const double il = 1 / l;
    // Translation: X_12 = −2/(1+λ) X_11, X_21 = X_12, X_22(λ) = X_11(1/λ).
    EXPECT_DOUBLE_EQ(jo::xa12(l), -2 / (1 + l) * jo::xa11(l));
    EXPECT_DOUBLE_EQ(jo::xa21(l), jo::xa12(l));
    EXPECT_DOUBLE_EQ(jo::xa22(l), jo::xa11(il));
    EXPECT_DOUBLE_EQ(jo::ya12(l), -2 / (1 + l) * jo::ya11(l));
    EXPECT_DOUBLE_EQ(jo::ya22(l), jo::ya11(il));
    // The 22 entries in the 12 normalization are the 11 entries of the swapped pair.
    EXPECT_NEAR(jo::xa12(il), jo::xa12(l), 1e-15);
    EXPECT_NEAR(jo::ya12(il), jo::ya12(l), 1e-15);
    // Coupling: Y^B_22(λ) = −Y^B_11(1/λ), Y^B_21(λ) = −Y^B_12(1/λ).
    EXPECT_DOUBLE_EQ(jo::yb22(l), -jo::yb11(il));
    EXPECT_DOUBLE_EQ(jo::yb21(l), -jo::yb12(il));
    EXPECT_DOUBLE_EQ(jo::yb12(l), -4 / ((1 + l) * (1 + l)) * jo::yb11(l));
    // Rotation: Y^C_12 symmetric under λ → 1/λ (normalized by (a1 + a2)³).
    EXPECT_NEAR(jo::yc12(il), jo::yc12(l), 1e-15);
    EXPECT_DOUBLE_EQ(jo::yc22(l), jo::yc11(il));
    // Stresslets: G odd in d, H and M even.
    EXPECT_DOUBLE_EQ(jo::xg22(l), -jo::xg11(il));
    EXPECT_DOUBLE_EQ(jo::xg21(l), -jo::xg12(il));
    EXPECT_DOUBLE_EQ(jo::yg22(l), -jo::yg11(il));
    EXPECT_DOUBLE_EQ(jo::yh22(l), jo::yh11(il));
    EXPECT_DOUBLE_EQ(jo::yh21(l), jo::yh12(il));
    EXPECT_DOUBLE_EQ(jo::xm22(l), jo::xm11(il));
    EXPECT_DOUBLE_EQ(jo::ym21(l), jo::ym12(il));
  }
}

TEST(ResistanceFunctions, sphere_wall_limit_matches_goldman_cox_brenner) {
  // λ → ∞ is a sphere near a plane: F = 6πμa (8/15) log, T = 8πμa³ (2/5) log, and the
  // coupling 4πμa² (1/5) log (Goldman, Cox & Brenner 1967; O'Neill & Stewartson 1967).
  const double l = 1e7;
  EXPECT_NEAR(jo::xa11(l), 0.0, 1e-6);  // the squeeze X^A_11 ~ 2/λ: the wall term is 1/ξ in ξ = 2h/(a1+a2)
  EXPECT_NEAR(jo::ya11(l), 8.0 / 15, 1e-6);
  EXPECT_NEAR(jo::yc11(l), 2.0 / 5, 1e-6);
  EXPECT_NEAR(jo::yb11(l), -1.0 / 5, 1e-6);
}
