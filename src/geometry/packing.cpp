// Random packings by soft-sphere quench: scatter the spheres uniformly in the final box at
// their final radii, then minimise a harmonic overlap energy with FIRE until no two spheres
// overlap. Below jamming (φ_J ≈ 0.64–0.65 for 1:1.4 bidisperse) the energy landscape has a
// large zero-energy region, and a quench from random positions lands in it with probability
// close to one (a few hundred steps at φ ≤ 0.62); the soft potential lets spheres pass the
// crowded start that defeats random sequential addition above φ ≈ 0.35, and no growth
// schedule is needed. Quenches that end in a jammed basin (small n, φ near φ_J) restart
// from new random positions.
#include "oobleck/geometry/packing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "oobleck/geometry/cell_list.hpp"
#include "oobleck/util/errors.hpp"
#include "oobleck/util/timer.hpp"

namespace oobleck {

BoxShape parse_box_shape(std::string_view name) {
  if (name == "cubic") return BoxShape::cubic;
  if (name == "slab") return BoxShape::slab;
  throw std::invalid_argument(fmt::format("box shape \"{}\" is not known (accepted: cubic, slab)", name));
}

std::string_view box_shape_name(BoxShape shape) { return shape == BoxShape::cubic ? "cubic" : "slab"; }

namespace {

// The relaxation sees radii a + min_gap/2 + inflation but accepts the state as soon as every
// gap at a + min_gap/2 is at least gap_tolerance. The slack 2·inflation − gap_tolerance turns
// the asymptotic approach to zero energy into a finite number of steps, at the price of a
// 0.5–0.75 % higher effective φ; the tolerance keeps the result valid after the final wrap.
constexpr double inflation = 2.5e-3;
constexpr double gap_tolerance = 1e-9;
// Verlet skin: the neighbour list holds pairs closer than contact + skin and is rebuilt once
// a particle has moved skin/2 since the last build.
constexpr double skin = 0.35;

// FIRE 2.0 (Guénolé et al., Comput. Mater. Sci. 175, 109584, 2020), unit masses and
// stiffness: the fastest mode of a sphere with ~12 contacts has ω ≈ 5, so dt_max = 0.3 stays
// below the Euler stability limit 2/ω; max_move limits the first steps from random positions,
// where overlaps of nearly coincident spheres produce large forces.
constexpr double dt_start = 0.1, dt_max = 0.3, dt_min = 0.02;
constexpr double f_inc = 1.1, f_dec = 0.5, alpha_start = 0.25, f_alpha = 0.99;
constexpr int n_delay = 20;
constexpr double max_move = 0.1;

// When the largest overlap has not shrunk by 1 % in stall_steps the quench is stuck in a
// jammed (or nearly jammed) basin, which happens mostly in small systems, whose jamming
// fractions scatter widely. Restarting from fresh random positions beats kicking the spheres:
// kicked spheres fall back into the same basin (n = 16 at φ = 0.62: kicks failed 7 seeds of
// 20 in 5 s, restarts none, in 0.02 s on average). Steady progress near jamming is ≥ 1 % per
// few hundred steps; the window still grows by 25 % per restart so that a slow but healthy
// quench is eventually allowed to finish.
constexpr double stall_steps = 2000, stall_growth = 1.25, stall_steps_max = 1e6;

// 53 random bits of mt19937_64 → [0, 1): fixed by the standard, unlike uniform_real_distribution.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double wrap_coordinate(double x, double length) {
  x -= std::floor(x / length) * length;
  return x >= length ? x - length : x;  // round-off can leave exactly L
}

// A pair within contact + skin at one periodic image: r = x_j − x_i + shift.
struct Neighbour {
  int i, j;
  double sx, sy, sz;
  double contact;  // relaxation contact distance a_i + a_j + min_gap + 2·inflation
};

class SoftSpheres {
 public:
  SoftSpheres(std::vector<double> radii, const Box& box, double min_gap)
      : radii_(std::move(radii)), box_(box), min_gap_(min_gap) {
    const double amax = *std::max_element(radii_.begin(), radii_.end());
    cell_min_ = 2 * amax + min_gap_ + 2 * inflation + skin;
  }

  std::size_t size() const { return radii_.size(); }
  const std::vector<Neighbour>& neighbours() const { return list_; }
  long builds() const { return builds_; }

  // Wraps x into the box and rebuilds the neighbour list with a cell list: O(n). Every image of
  // every pair within range is listed (a small box holds a pair at several images); j > i counts
  // each pair once, and self-images exert no force (they move together).
  void build(std::vector<double>& x) {
    const int n = static_cast<int>(size());
    const Vec3 lengths = box_.lengths();
    std::vector<Vec3> wrapped(n);
    for (int p = 0; p < n; ++p) {
      for (int d = 0; d < 3; ++d) x[3 * p + d] = wrap_coordinate(x[3 * p + d], lengths[d]);
      wrapped[p] = Vec3(x[3 * p], x[3 * p + 1], x[3 * p + 2]);
    }
    x_build_ = x;
    ++builds_;
    // The cell count is capped for dilute boxes.
    const CellList cells(box_, wrapped, cell_min_, 4L * n + 27);
    list_.clear();
    for (int i = 0; i < n; ++i)
      cells.for_each_candidate(i, 0.0, [&](int j, const Vec3i& image) {
        if (j <= i) return;
        const Vec3 shift = box_.image_offset(image, 0.0);
        const double dx = x[3 * j] - x[3 * i] + shift.x(), dy = x[3 * j + 1] - x[3 * i + 1] + shift.y(),
                     dz = x[3 * j + 2] - x[3 * i + 2] + shift.z();
        const double contact = radii_[i] + radii_[j] + min_gap_ + 2 * inflation;
        const double range = contact + skin;
        if (dx * dx + dy * dy + dz * dz < range * range)
          list_.push_back({i, j, shift.x(), shift.y(), shift.z(), contact});
      });
  }

  bool needs_rebuild(const std::vector<double>& x) const {
    const double limit = 0.25 * skin * skin;  // (skin/2)²
    for (std::size_t k = 0; k < x.size(); k += 3) {
      const double dx = x[k] - x_build_[k], dy = x[k + 1] - x_build_[k + 1], dz = x[k + 2] - x_build_[k + 2];
      if (dx * dx + dy * dy + dz * dz > limit) return true;
    }
    return false;
  }

  // Harmonic overlap forces f = −∇ ½ Σ overlap²; returns the largest relaxation overlap.
  double forces(const std::vector<double>& x, std::vector<double>& f) const {
    std::fill(f.begin(), f.end(), 0.0);
    double max_overlap = -std::numeric_limits<double>::infinity();
    for (const Neighbour& p : list_) {
      const int i = 3 * p.i, j = 3 * p.j;
      const double dx = x[j] - x[i] + p.sx, dy = x[j + 1] - x[i + 1] + p.sy, dz = x[j + 2] - x[i + 2] + p.sz;
      const double r2 = dx * dx + dy * dy + dz * dz;
      if (r2 >= p.contact * p.contact) continue;
      const double r = std::sqrt(r2);
      const double overlap = p.contact - r;
      max_overlap = std::max(max_overlap, overlap);
      // Coincident centres (never seen in practice) get an arbitrary but fixed direction.
      const double scale = r > 1e-12 ? overlap / r : 0.0;
      const double fx = r > 1e-12 ? scale * dx : overlap, fy = scale * dy, fz = scale * dz;
      f[i] -= fx, f[i + 1] -= fy, f[i + 2] -= fz;
      f[j] += fx, f[j + 1] += fy, f[j + 2] += fz;
    }
    return max_overlap;
  }

  // Largest uniform factor s such that radii s·a keep every listed gap ≥ min_gap: the volume
  // fraction s³·φ at which the current positions would be an acceptable packing.
  double free_radius_scale(const std::vector<double>& x) const {
    double s = std::numeric_limits<double>::infinity();
    for (const Neighbour& p : list_) {
      const int i = 3 * p.i, j = 3 * p.j;
      const double dx = x[j] - x[i] + p.sx, dy = x[j + 1] - x[i + 1] + p.sy, dz = x[j + 2] - x[i + 2] + p.sz;
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      s = std::min(s, (r - min_gap_) / (radii_[p.i] + radii_[p.j]));
    }
    return std::max(0.0, s);
  }

 private:
  std::vector<double> radii_;
  Box box_;
  double min_gap_;
  double cell_min_ = 0;
  std::vector<Neighbour> list_;
  std::vector<double> x_build_;
  long builds_ = 0;
};

// Smallest minimum-image gap over all pairs of a wrapped configuration (brute force only when
// no pair is within the neighbour range, i.e. for dilute systems).
double smallest_gap(const Configuration& c, const SoftSpheres& spheres, const std::vector<double>& x) {
  double h = std::numeric_limits<double>::infinity();
  for (const Neighbour& p : spheres.neighbours()) {
    const int i = 3 * p.i, j = 3 * p.j;
    const double dx = x[j] - x[i] + p.sx, dy = x[j + 1] - x[i + 1] + p.sy, dz = x[j + 2] - x[i + 2] + p.sz;
    h = std::min(h, std::sqrt(dx * dx + dy * dy + dz * dz) - c.radii[p.i] - c.radii[p.j]);
  }
  if (std::isfinite(h)) return h;
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = i + 1; j < c.size(); ++j)
      h = std::min(h, c.box.minimum_image(c.positions[j] - c.positions[i], 0.0).norm() - c.radii[i] - c.radii[j]);
  return h;
}

void check_options(const PackingOptions& o) {
  if (o.n < 2) throw std::invalid_argument(fmt::format("packing: n = {} is out of range (accepted: >= 2)", o.n));
  if (!(o.phi > 0 && o.phi <= 0.64))
    throw std::invalid_argument(fmt::format("packing: phi = {} is out of range (accepted: 0 < phi <= 0.64)", o.phi));
  if (!(o.size_ratio >= 1) || !std::isfinite(o.size_ratio))
    throw std::invalid_argument(
        fmt::format("packing: size_ratio = {} is out of range (accepted: finite, >= 1)", o.size_ratio));
  if (!(o.min_gap >= 0) || !std::isfinite(o.min_gap))
    throw std::invalid_argument(fmt::format("packing: min_gap = {} is out of range (accepted: >= 0)", o.min_gap));
  if (!(o.time_limit_seconds > 0))
    throw std::invalid_argument(
        fmt::format("packing: time_limit_seconds = {} is out of range (accepted: > 0)", o.time_limit_seconds));
}

// Radii (small species first) and the box that holds them at the requested φ.
Configuration species_in_box(const PackingOptions& options, int n_small, int n_large) {
  Configuration c;
  c.radii.assign(n_small, 1.0);
  c.radii.insert(c.radii.end(), n_large, options.size_ratio);
  // Species volumes summed in the same order as Configuration::volume_fraction, so the
  // achieved φ reproduces the request to the last bits.
  double particle_volume = 0;
  for (double a : c.radii) particle_volume += 4.0 / 3.0 * std::numbers::pi * a * a * a;
  const double volume = particle_volume / options.phi;
  if (options.box == BoxShape::cubic) {
    const double l = std::cbrt(volume);
    c.box = Box(l, l, l);
  } else {
    const double l = std::cbrt(2 * volume);
    c.box = Box(l, l / 2, l);
  }
  const double shortest = c.box.lengths().minCoeff();
  if (shortest < 2 * c.max_radius() + options.min_gap)
    throw std::invalid_argument(fmt::format(
        "packing: the shortest box side {:.3g} is below a sphere diameter plus min_gap ({:.3g}): use more particles",
        shortest, 2 * c.max_radius() + options.min_gap));
  return c;
}

void scatter_uniformly(std::vector<double>& x, const Vec3& lengths, std::mt19937_64& rng) {
  for (std::size_t p = 0; 3 * p < x.size(); ++p)
    for (int d = 0; d < 3; ++d) x[3 * p + d] = uniform01(rng) * lengths[d];
}

// FIRE's adaptive state: time step, velocity mixing, and the run of downhill steps.
struct Fire {
  double dt = dt_start, alpha = alpha_start;
  long positive_steps = 0;
};

// One FIRE 2.0 step (step counts from 1): x, v advance under the forces f at x.
void fire_step(Fire& fire, long step, std::vector<double>& x, std::vector<double>& v, const std::vector<double>& f) {
  const std::size_t size = x.size();
  double power = 0, v2 = 0, f2 = 0;
  for (std::size_t k = 0; k < size; ++k) power += f[k] * v[k];
  if (power > 0) {
    if (++fire.positive_steps > n_delay) {
      fire.dt = std::min(fire.dt * f_inc, dt_max);
      fire.alpha *= f_alpha;
    }
  } else {
    // Uphill: step back half a step, stop, and restart cautiously.
    fire.positive_steps = 0;
    if (step > n_delay) {
      fire.dt = std::max(fire.dt * f_dec, dt_min);
      fire.alpha = alpha_start;
    }
    for (std::size_t k = 0; k < size; ++k) x[k] -= 0.5 * fire.dt * v[k], v[k] = 0;
  }
  const double dt = fire.dt, alpha = fire.alpha;
  // Semi-implicit Euler, then FIRE's steering of v towards F.
  for (std::size_t k = 0; k < size; ++k) {
    v[k] += dt * f[k];
    v2 += v[k] * v[k];
    f2 += f[k] * f[k];
  }
  const double steer = f2 > 0 ? alpha * std::sqrt(v2 / f2) : 0.0;
  for (std::size_t p = 0; 3 * p < size; ++p) {
    double* vp = &v[3 * p];
    const double* fp = &f[3 * p];
    for (int d = 0; d < 3; ++d) vp[d] = (1 - alpha) * vp[d] + steer * fp[d];
    const double move = dt * std::sqrt(vp[0] * vp[0] + vp[1] * vp[1] + vp[2] * vp[2]);
    const double limit = move > max_move ? max_move / move : 1.0;
    for (int d = 0; d < 3; ++d) x[3 * p + d] += limit * dt * vp[d];
  }
}

// Quenches x (scattered, listed in `spheres`; v zero) until every overlap is within the
// acceptance, restarting from fresh random positions when stalled; returns the FIRE steps taken.
long quench(const PackingOptions& options, const Vec3& lengths, SoftSpheres& spheres, std::vector<double>& x,
            std::vector<double>& v, std::vector<double>& f, std::mt19937_64& rng, const WallTimer& timer) {
  const double accept_overlap = 2 * inflation - gap_tolerance;
  double max_overlap = spheres.forces(x, f);
  Fire fire;
  long step = 0, restarts = 0;
  double stall_window = stall_steps;
  double best_overlap = max_overlap;  // of this attempt, for stall detection
  long best_step = 0;
  // For the failure message: the lowest overlap of any attempt and the highest φ at which any
  // attempt's final positions had acceptable gaps.
  double lowest_overlap = max_overlap, best_free_phi = 0;
  auto free_phi = [&] {
    const double s = spheres.free_radius_scale(x);
    return options.phi * std::min(1.0, s * s * s);
  };
  while (max_overlap > accept_overlap) {
    ++step;
    if (step % 64 == 0 && timer.seconds() > options.time_limit_seconds) {
      best_free_phi = std::max(best_free_phi, free_phi());
      throw SolverError(fmt::format(
          "packing: no configuration of n = {} at phi = {} with gaps >= {} found within {} s ({} FIRE steps, {} "
          "restarts): the smallest gap reached was {:.3g}, and the best positions had all gaps >= {} only up to "
          "phi = {:.4f}",
          options.n, options.phi, options.min_gap, options.time_limit_seconds, step, restarts,
          options.min_gap + 2 * inflation - lowest_overlap, options.min_gap, best_free_phi));
    }
    fire_step(fire, step, x, v, f);
    if (spheres.needs_rebuild(x)) spheres.build(x);
    max_overlap = spheres.forces(x, f);

    lowest_overlap = std::min(lowest_overlap, max_overlap);
    if (max_overlap < 0.99 * best_overlap) {
      best_overlap = max_overlap;
      best_step = step;
    } else if (static_cast<double>(step - best_step) > stall_window) {
      ++restarts;
      best_free_phi = std::max(best_free_phi, free_phi());
      stall_window = std::min(stall_window * stall_growth, stall_steps_max);
      scatter_uniformly(x, lengths, rng);
      std::fill(v.begin(), v.end(), 0.0);
      fire = Fire{};
      spheres.build(x);
      max_overlap = spheres.forces(x, f);
      best_overlap = max_overlap;
      best_step = step;
    }
  }
  return step;
}

}  // namespace

Configuration generate_packing(const PackingOptions& options, PackingReport* report) {
  check_options(options);
  const WallTimer timer;
  const int n = options.n;
  const double ratio = options.size_ratio;
  const int n_large = static_cast<int>(std::lround(n / (1 + ratio * ratio * ratio)));
  const int n_small = n - n_large;
  Configuration c = species_in_box(options, n_small, n_large);
  const Vec3 lengths = c.box.lengths();

  std::mt19937_64 rng(options.seed);
  std::vector<double> x(3 * n), v(3 * n, 0.0), f(3 * n, 0.0);
  scatter_uniformly(x, lengths, rng);
  SoftSpheres spheres(c.radii, c.box, options.min_gap);
  spheres.build(x);
  const long steps = quench(options, lengths, spheres, x, v, f, rng, timer);

  // Final positions in [0, L); the list built from them gives the exact minimum-image gaps.
  spheres.build(x);
  c.positions.resize(n);
  for (int p = 0; p < n; ++p) c.positions[p] = Vec3(x[3 * p], x[3 * p + 1], x[3 * p + 2]);
  c.strain = 0.0;
  c.validate();
  const double h = smallest_gap(c, spheres, x);
  if (!(h >= options.min_gap))  // cannot happen by construction; never hand out a bad packing
    throw SolverError(fmt::format("packing: internal error, smallest gap {} is below min_gap {}", h, options.min_gap));

  if (report) {
    report->min_gap = h;
    report->small_count = n_small;
    report->large_count = n_large;
    report->phi = c.volume_fraction();
    report->seconds = timer.seconds();
    report->iterations = steps;
  }
  return c;
}

}  // namespace oobleck
