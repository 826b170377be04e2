// The case's pair range against its box, checked before the pair list is built, so a box too
// small for the range is an input error naming keys and ranges (it was exit 3 from the pair list).
#include "oobleck/io/case_file_fit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "oobleck/geometry/pair_list.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {
namespace {

// The pair-list distance of two spheres of radius a (PairList::list_distance).
double list_distance(const CaseParameters& p, double a) {
  return interaction_distance(a, a, p.hydrodynamics.max_gap) + p.integrator.skin;
}

struct GeneratedBox {
  double shortest_side = 0;
  double max_radius = 1;
};

// The box generate_packing makes for n particles (geometry/packing.cpp: n_large =
// round(n / (1 + ratio^3)), box volume = particle volume / phi, slab: depth half).
GeneratedBox generated_box(const CaseParameters& p, long n) {
  const double ratio = p.system.size_ratio;
  const long n_large = std::lround(static_cast<double>(n) / (1 + ratio * ratio * ratio));
  const double volume = 4.0 / 3.0 * std::numbers::pi *
                        (static_cast<double>(n - n_large) + static_cast<double>(n_large) * ratio * ratio * ratio) /
                        p.system.phi;
  const double side = p.system.box == "slab" ? std::cbrt(2 * volume) / 2 : std::cbrt(volume);
  return {side, n_large > 0 ? ratio : 1.0};
}

bool fits(const CaseParameters& p, const GeneratedBox& b) {
  return 2 * list_distance(p, b.max_radius) <= b.shortest_side;
}

// What fits a shortest side L with largest radius a, one key at a time: skin <= L/2 - 2a(1 +
// max_gap/2), max_gap <= 2((L/2 - skin) / (2a) - 1) (each must stay positive).
std::vector<std::string> what_fits(const CaseParameters& p, double side, double a) {
  const double skin = side / 2 - 2 * a * (1 + 0.5 * p.hydrodynamics.max_gap);
  const double max_gap = 2 * ((side / 2 - p.integrator.skin) / (2 * a) - 1);
  std::vector<std::string> out;
  if (skin > 0) out.push_back(fmt::format("integrator.skin <= {:.4g}", skin));
  if (max_gap > 0) out.push_back(fmt::format("hydrodynamics.max_gap <= {:.4g}", max_gap));
  return out;
}

std::string range_text(const CaseParameters& p, double side, double a) {
  return fmt::format(
      "the pair range 2 a_max (1 + max_gap/2) + skin = {:.4g} (a_max = {:.4g}, hydrodynamics.max_gap = "
      "{:.4g}, integrator.skin = {:.4g}) exceeds half the shortest box side, {:.4g}",
      list_distance(p, a), a, p.hydrodynamics.max_gap, p.integrator.skin, side / 2);
}

std::string joined(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

}  // namespace

void check_generated_box_fits(const CaseParameters& p) {
  const GeneratedBox box = generated_box(p, p.system.n);
  if (fits(p, box)) return;
  // The smallest n from which every larger n fits (a first large sphere, at n ~ (1 + ratio^3)/2,
  // raises a_max: the fit is not monotonic below it), by a scan down from the largest n.
  long smallest = kMaxGeneratedParticles + 1;
  while (smallest - 1 > p.system.n && fits(p, generated_box(p, smallest - 1))) --smallest;
  std::vector<std::string> accepted;
  if (smallest <= kMaxGeneratedParticles)
    accepted.push_back(fmt::format("system.n >= {} at this phi and size_ratio", smallest));
  const std::vector<std::string> keys = what_fits(p, box.shortest_side, box.max_radius);
  if (!keys.empty()) accepted.push_back(fmt::format("at n = {}, {}", p.system.n, joined(keys, " or ")));
  if (accepted.empty()) accepted.push_back(fmt::format("no system.n up to {} fits", kMaxGeneratedParticles));
  throw InputError(p.case_file, 0,
                   fmt::format("system.n = {}: {} (accepted: {})", p.system.n,
                               range_text(p, box.shortest_side, box.max_radius), joined(accepted, "; or ")));
}

void check_configuration_fits(const CaseParameters& p, const Configuration& c, const std::string& source) {
  const double side = c.box.lengths().minCoeff();
  const double a = c.max_radius();
  if (2 * list_distance(p, a) <= side) return;
  std::string accepted = joined(what_fits(p, side, a), " or ");
  if (accepted.empty())
    accepted = fmt::format("none: the largest sphere needs a shortest box side above 4 a_max = {:.4g}", 4 * a);
  throw InputError(p.case_file, 0, fmt::format("{}: {} (accepted: {})", source, range_text(p, side, a), accepted));
}

}  // namespace oobleck
