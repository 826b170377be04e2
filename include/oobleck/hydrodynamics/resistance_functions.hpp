// Leading singular coefficients of the two-sphere resistance functions of Jeffrey & Onishi
// (1984) and Jeffrey (1992), in their normalizations. Not the matrix blocks (lubrication.hpp).
//
// Each function returns the coefficient g of the leading term: g/ξ for the squeeze (X)
// functions and g·log(1/ξ) for the shear (Y) functions; λ = a2/a1.
// Normalizations (μ the solvent viscosity):
//   A_αβ: 3πμ(a_α + a_β)   B_αβ: πμ(a_α + a_β)²   C_αβ: πμ(a_α + a_β)³
//   G_αβ: 4πμ a_α²          H_αβ: 8πμ a_α³          M_αβ: (20/3)πμ a_α³
// so the 11 entries are normalized by 6πμa1, 4πμa1², 8πμa1³ and the stresslet ones by the
// radius of the sphere whose stresslet it is. The 12, 21, 22 entries follow from the
// λ → 1/λ relations of Jeffrey & Onishi; X^C has no singular term.
#pragma once

namespace oobleck::jeffrey_onishi {

// Squeeze mode, 1/ξ.
double xa11(double lambda);  // 2λ²/(1+λ)³
double xa12(double lambda);  // −2/(1+λ) · xa11
double xa21(double lambda);
double xa22(double lambda);
// Shear modes, log(1/ξ).
double ya11(double lambda);  // (4/15) λ(2+λ+2λ²)/(1+λ)³
double ya12(double lambda);  // −2/(1+λ) · ya11
double ya21(double lambda);
double ya22(double lambda);
double yb11(double lambda);  // −(1/5) λ(4+λ)/(1+λ)²
double yb12(double lambda);  // −4/(1+λ)² · yb11
double yb21(double lambda);
double yb22(double lambda);
double yc11(double lambda);  // (2/5) λ/(1+λ)
double yc12(double lambda);  // (4/5) λ²/(1+λ)⁴
double yc21(double lambda);
double yc22(double lambda);
// Stresslet couplings.
double xg11(double lambda);  // 3λ²/(1+λ)³, 1/ξ
double xg12(double lambda);
double xg21(double lambda);
double xg22(double lambda);
double yg11(double lambda);  // (1/10) λ(4−λ+7λ²)/(1+λ)³, log
double yg12(double lambda);
double yg21(double lambda);
double yg22(double lambda);
double yh11(double lambda);  // (1/10) λ(2−λ)/(1+λ)², log
double yh12(double lambda);  // (1/20) λ²(1+7λ)/(1+λ)², log
double yh21(double lambda);
double yh22(double lambda);
double xm11(double lambda);  // (6/5) λ²/(1+λ)³, 1/ξ
double xm12(double lambda);  // (6/5) λ³/(1+λ)³, 1/ξ
double xm21(double lambda);
double xm22(double lambda);
double ym11(double lambda);  // (6/25) λ(1−λ+4λ²)/(1+λ)³, log
double ym12(double lambda);  // (3/50) λ²(7−10λ+7λ²)/(1+λ)³, log
double ym21(double lambda);
double ym22(double lambda);

}  // namespace oobleck::jeffrey_onishi
