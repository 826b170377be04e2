// Regularized pair lubrication (leading singular terms) and the contact dashpot that
// replaces its squeeze mode in contact: resistance blocks, E∞ forcing and stresslets.
// Not the one-body Stokes drag (stokes_drag.hpp) nor contact springs (contacts/).
//
// Units: hydrodynamic, 6πη0 = 1 (force 6πη0 a1² γ̇_ref, time 1/γ̇_ref, length a1).
// Velocities are per particle [U (3), Ω (3)]; hydrodynamic force = −R·(U − U∞) + forcing.
#pragma once

#include <cmath>
#include <numbers>
#include <string_view>

#include <Eigen/Core>

#include "oobleck/hydrodynamics/resistance_functions.hpp"
#include "oobleck/pairs/pair_geometry.hpp"

namespace oobleck {

enum class LubricationModel { none, normal, tangential };
LubricationModel parse_lubrication_model(std::string_view name);  // throws on unknown names
std::string_view to_string(LubricationModel m);

struct LubricationParameters {
  LubricationModel model = LubricationModel::tangential;
  double regularization = 1e-3;  // δ, reduced-gap units
  double max_gap = 0.5;          // lubrication acts for ξ < max_gap
  double cutoff_width = 0.05;    // C² taper to zero over [max_gap − width, max_gap]; 0: sharp (LF_DEM)
  // Overlap (reduced gap) over which, in contact, the squeeze resistance passes smoothly
  // from its lubrication value at h = 0 to the dashpot; 0: switch at h = 0 (LF_DEM).
  double dashpot_onset = 0.0;
};

// Smooth range cut-off: 1 below max_gap − width, 0 beyond max_gap, quintic smootherstep
// between (C²), so a pair leaving the range does not make the velocities jump.
template <class T>
T range_taper(const T& reduced_gap, double max_gap, double width) {
  if (width <= 0) return T(value_of(reduced_gap) < max_gap ? 1.0 : 0.0);
  const double x = value_of(reduced_gap);
  if (x <= max_gap - width) return T(1.0);
  if (x >= max_gap) return T(0.0);
  const T s = (max_gap - reduced_gap) / width;
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

constexpr double solvent_viscosity = 1.0 / (6.0 * std::numbers::pi);  // η0 in hydrodynamic units

template <class T>
using Mat6T = Eigen::Matrix<T, 6, 6>;
template <class T>
using Vec6T = Eigen::Matrix<T, 6, 1>;
template <class T>
using Vec12T = Eigen::Matrix<T, 12, 1>;

// Dimensional coefficients of one pair's resistance (hydrodynamic units). Squeeze and
// shear terms of the lubrication law; in contact the squeeze is the dashpot ζ_n instead.
template <class T>
struct PairResistanceT {
  Vec3T<T> normal = Vec3T<T>::Zero();
  double contact_distance = 2;  // a_i + a_j: JO's separation for the E∞ forcing
  T squeeze = T(0);             // X^A (lubrication) — zero in contact
  T dashpot = T(0);             // ζ_n = k_n ā t_n in contact, else zero
  T shear = T(0);               // Y^A
  T coupling_i = T(0), coupling_j = T(0);                      // Y^B_11, Y^B_22 (torque from translation)
  T rotation_i = T(0), rotation_j = T(0), rotation_ij = T(0);  // Y^C_11, Y^C_22, Y^C_12
  T stresslet_squeeze_i = T(0), stresslet_squeeze_j = T(0);    // X^G (sphere i, j)
  T stresslet_shear_i = T(0), stresslet_shear_j = T(0);        // Y^G
  T stresslet_rotation_ii = T(0), stresslet_rotation_ij = T(0);  // Y^H_11, Y^H_12
  T stresslet_rotation_jj = T(0), stresslet_rotation_ji = T(0);  // Y^H_22, Y^H_21
  bool active = false;

  // Blocks of the 12 × 12 pair matrix: rows (F_i, T_i | F_j, T_j), columns (U_i, Ω_i | U_j, Ω_j).
  // The ji block is ij transposed: the matrix is symmetric by construction.
  void blocks(Mat6T<T>& ii, Mat6T<T>& ij, Mat6T<T>& jj) const;
  // −R_pair · v for a pair velocity v = (U_i, Ω_i, U_j, Ω_j).
  Vec12T<T> force(const Vec12T<T>& v) const;
  // Hydrodynamic force on the pair from the imposed strain (R_FE : E∞); r the separation
  // (the dashpot uses the actual separation, the lubrication terms JO's a_i + a_j).
  Vec12T<T> strain_forcing(const Mat3T<T>& rate_of_strain, const Vec3T<T>& r) const;
  // Sum of the two particles' stresslets for velocities v relative to U∞ (R_SU part plus
  // R_SE : E∞), excluding the dashpot (its stress is r ⊗ F: see dashpot_force).
  Mat3T<T> stresslet(const Vec12T<T>& v, const Mat3T<T>& rate_of_strain) const;
  // Normal dashpot force on i for velocities v relative to U∞ (zero outside contact).
  Vec3T<T> dashpot_force(const Vec12T<T>& v, const Mat3T<T>& rate_of_strain, const Vec3T<T>& r) const;
};

// Lubrication coefficients for a pair out of contact, or the dashpot plus tangential
// lubrication at zero gap for a pair in contact. Inactive beyond max_gap.
// `contact` says whether the pair is treated as touching (normally g.in_contact(); exact
// event handling may hold a pair's state across the switch). Out of contact the gap is
// clamped at zero so an overlapping pair never sees a gap below −δ.
// `in_range` forces the lubrication on beyond max_gap (a range state held over a step).
template <class T>
PairResistanceT<T> pair_resistance(const PairGeometryT<T>& g, const LubricationParameters& p,
                                   double dashpot_coefficient, bool contact, bool in_range = false);

using PairResistance = PairResistanceT<double>;

// Cross-product matrix ε·n: (ε·n) v = v × n.
template <class T>
Mat3T<T> cross_matrix(const Vec3T<T>& n) {
  Mat3T<T> e;
  e << T(0), n.z(), -n.y(), -n.z(), T(0), n.x(), n.y(), -n.x(), T(0);
  return e;
}

// ---------------------------------------------------------------------------------------
template <class T>
PairResistanceT<T> pair_resistance(const PairGeometryT<T>& g, const LubricationParameters& p,
                                   double dashpot_coefficient, bool contact, bool in_range) {
  namespace jo = jeffrey_onishi;
  using std::log;
  PairResistanceT<T> c;
  if (p.model == LubricationModel::none && !contact) return c;
  if (!contact && !in_range && !(value_of(g.reduced_gap) < p.max_gap)) return c;
  c.active = true;
  c.normal = g.normal;
  c.contact_distance = g.ai + g.aj;
  const double l = g.size_ratio(), il = 1.0 / l;
  const double ai = g.ai, aj = g.aj;
  // The regularized singularities; in contact the gap is zero.
  const T xi = (contact || value_of(g.reduced_gap) < 0) ? T(0) : g.reduced_gap;
  const T taper = contact ? T(1.0) : range_taper(xi, p.max_gap, p.cutoff_width);
  const T inv_gap = taper / (xi + p.regularization);
  T log_gap = -log(xi + p.regularization);
  if (value_of(log_gap) < 0) log_gap = T(0);
  log_gap *= taper;
  // 6πμ = 1 in these units: πμ = 1/6, 4πμ = 2/3, 8πμ = 4/3.
  if (contact) {
    // Within the onset band the squeeze keeps part of its value at contact, so the
    // velocities do not jump when a contact forms (C² in the overlap).
    T lubricated = T(0);
    if (p.dashpot_onset > 0 && value_of(g.reduced_gap) > -p.dashpot_onset) {
      const T s = 1.0 + g.reduced_gap / p.dashpot_onset;
      lubricated = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
    }
    c.dashpot = (1.0 - lubricated) * dashpot_coefficient;
    c.squeeze = lubricated * (ai * jo::xa11(l) / p.regularization);
    c.stresslet_squeeze_i = lubricated * (2.0 / 3 * ai * ai * jo::xg11(l) / p.regularization);
    c.stresslet_squeeze_j = lubricated * (2.0 / 3 * aj * aj * jo::xg11(il) / p.regularization);
  } else {
    c.squeeze = ai * jo::xa11(l) * inv_gap;
    c.stresslet_squeeze_i = 2.0 / 3 * ai * ai * jo::xg11(l) * inv_gap;
    c.stresslet_squeeze_j = 2.0 / 3 * aj * aj * jo::xg11(il) * inv_gap;
  }
  if (p.model == LubricationModel::tangential) {
    c.shear = ai * jo::ya11(l) * log_gap;
    c.coupling_i = 2.0 / 3 * ai * ai * jo::yb11(l) * log_gap;
    c.coupling_j = 2.0 / 3 * aj * aj * jo::yb11(il) * log_gap;
    c.rotation_i = 4.0 / 3 * ai * ai * ai * jo::yc11(l) * log_gap;
    c.rotation_j = 4.0 / 3 * aj * aj * aj * jo::yc11(il) * log_gap;
    c.rotation_ij = 1.0 / 6 * std::pow(ai + aj, 3) * jo::yc12(l) * log_gap;
    c.stresslet_shear_i = 2.0 / 3 * ai * ai * jo::yg11(l) * log_gap;
    c.stresslet_shear_j = 2.0 / 3 * aj * aj * jo::yg11(il) * log_gap;
    c.stresslet_rotation_ii = 4.0 / 3 * ai * ai * ai * jo::yh11(l) * log_gap;
    c.stresslet_rotation_ij = 4.0 / 3 * ai * ai * ai * jo::yh12(l) * log_gap;
    c.stresslet_rotation_jj = 4.0 / 3 * aj * aj * aj * jo::yh11(il) * log_gap;
    c.stresslet_rotation_ji = 4.0 / 3 * aj * aj * aj * jo::yh12(il) * log_gap;
  }
  return c;
}

template <class T>
void PairResistanceT<T>::blocks(Mat6T<T>& ii, Mat6T<T>& ij, Mat6T<T>& jj) const {
  const Mat3T<T> nn = normal * normal.transpose();
  const Mat3T<T> tangent = Mat3T<T>::Identity() - nn;
  const Mat3T<T> e = cross_matrix<T>(normal);
  const Mat3T<T> a = (squeeze + dashpot) * nn + shear * tangent;
  // Torque on i from U_i is Y^B_11 ε·n; on j from U_j it is −Y^B_22 ε·n (n points i → j);
  // only relative translation enters, so the cross blocks carry the opposite signs.
  const Mat3T<T> b_ii = coupling_i * e, b_jj = -coupling_j * e;
  const Mat3T<T> b_ij = -b_ii, b_ji = -b_jj;  // torque on i from U_j, on j from U_i
  ii << a, b_ii.transpose(), b_ii, rotation_i * tangent;
  jj << a, b_jj.transpose(), b_jj, rotation_j * tangent;
  ij << -a, b_ji.transpose(), b_ij, rotation_ij * tangent;
}

template <class T>
Vec12T<T> PairResistanceT<T>::force(const Vec12T<T>& v) const {
  Mat6T<T> ii, ij, jj;
  blocks(ii, ij, jj);
  Vec12T<T> f;
  f.template head<6>() = -(ii * v.template head<6>() + ij * v.template tail<6>());
  f.template tail<6>() = -(ij.transpose() * v.template head<6>() + jj * v.template tail<6>());
  return f;
}

template <class T>
Vec12T<T> PairResistanceT<T>::strain_forcing(const Mat3T<T>& rate_of_strain, const Vec3T<T>& r) const {
  // The singular terms depend only on the particles' actual motion: the strain enters as
  // the affine velocity E∞·r of j relative to i (rigid translation and rotation drop out).
  Vec12T<T> affine = Vec12T<T>::Zero();
  affine.template segment<3>(6) = rate_of_strain * (contact_distance * normal);
  Vec12T<T> f = force(affine);
  if (value_of(dashpot) != 0) {
    // The dashpot acts on the actual separation; swap JO's a_i + a_j for r.
    const T correction = dashpot * normal.dot(rate_of_strain * (r - contact_distance * normal));
    f.template head<3>() += correction * normal;
    f.template segment<3>(6) -= correction * normal;
  }
  return f;
}

template <class T>
Mat3T<T> PairResistanceT<T>::stresslet(const Vec12T<T>& v, const Mat3T<T>& rate_of_strain) const {
  const Vec3T<T> du = v.template head<3>() - v.template segment<3>(6) - rate_of_strain * (contact_distance * normal);
  const Vec3T<T> wi = v.template segment<3>(3), wj = v.template tail<3>();
  const Mat3T<T> nn = normal * normal.transpose();
  const Mat3T<T> traceless = nn - Mat3T<T>::Identity() / 3.0;
  const Vec3T<T> du_t = du - normal * normal.dot(du);
  auto sym = [&](const Vec3T<T>& w) -> Mat3T<T> { return normal * w.transpose() + w * normal.transpose(); };
  // S_i = −G_ii·(U_i − U_j) − H_ii·Ω_i − H_ij·Ω_j (relative motion incl. the affine part),
  // and S_j likewise with the j coefficients; G's n-odd structure flips sign for j.
  const T sq = stresslet_squeeze_i + stresslet_squeeze_j;
  const T sh = stresslet_shear_i + stresslet_shear_j;
  Mat3T<T> s = -(sq * normal.dot(du)) * traceless - sh * sym(du_t);
  s -= (stresslet_rotation_ii + stresslet_rotation_ji) * sym(wi.cross(normal));
  s -= (stresslet_rotation_ij + stresslet_rotation_jj) * sym(wj.cross(normal));
  return s;
}

template <class T>
Vec3T<T> PairResistanceT<T>::dashpot_force(const Vec12T<T>& v, const Mat3T<T>& rate_of_strain,
                                           const Vec3T<T>& r) const {
  const Vec3T<T> relative = v.template segment<3>(6) - v.template head<3>() + rate_of_strain * r;
  return dashpot * normal.dot(relative) * normal;
}

}  // namespace oobleck
