// Benchmark: cost of one force-balance evaluation (assembly, factorization, solve) with
// CHOLMOD and KLU, and of one Newton setup (linearization, assembly, factorization of
// R − γKΛ⁻¹Q with UMFPACK and KLU), on the LF_DEM configurations (n = 256, 512, φ = 0.56)
// and a generated n = 2048 packing at φ = 0.56. Median of repeated runs, milliseconds.
//
// Read it as: "factor" is what every right-hand side pays when each evaluation refactors;
// "refactor" (KLU) reuses the pivot order; the fixed-step code used in this field spends
// 20-25 ms per factorization at n = 512 on this machine class.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "oobleck/geometry/packing.hpp"
#include "oobleck/io/configuration_io.hpp"
#include "oobleck/problem/suspension.hpp"
#include "oobleck/util/timer.hpp"

using namespace oobleck;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Case {
  std::string label;
  Configuration conf;
};

double g_skin = 0.5;

SuspensionSettings settings(SolverBackend r, SolverBackend newton) {
  SuspensionSettings s;
  s.skin = g_skin;
  s.model.contact = {1e5, 5e4, 1.0, 1e-3};
  s.model.repulsion = {1.0, 0.05};
  s.resistance_solver = r;
  s.newton_solver = newton;
  return s;
}

bool g_klu = true;

void measure(const Case& c, int repeats) {
  for (SolverBackend backend : {SolverBackend::cholmod, SolverBackend::klu}) {
    if (backend == SolverBackend::klu && !g_klu) continue;
    // KLU takes ~40 s per factorization at n = 2048: two runs are enough to see it.
    const int runs = backend == SolverBackend::klu && c.conf.size() > 1000 ? 2 : repeats;
    Suspension p(c.conf, settings(backend, SolverBackend::umfpack));
    ForceBalance& fb = p.force_balance();
    std::vector<double> x(3 * c.conf.size());
    for (std::size_t i = 0; i < c.conf.size(); ++i)
      for (int k = 0; k < 3; ++k) x[3 * i + k] = c.conf.positions[i][k];
    std::vector<double> stretch(3 * fb.pairs().size(), 0.0);
    std::vector<double> ta, tf, tr, ts;
    Eigen::VectorXd u;
    for (int rep = 0; rep < runs; ++rep) {
      WallTimer a;
      fb.assemble(x.data(), c.conf.strain, stretch.data());
      ta.push_back(1e3 * a.seconds());
      WallTimer f;
      fb.factorize();
      (rep == 0 ? tf : tr).push_back(1e3 * f.seconds());
      WallTimer s;
      fb.velocities(1.0, u);
      ts.push_back(1e3 * s.seconds());
    }
    const double pairs_per_particle = 2.0 * fb.pairs().size() / c.conf.size();
    std::printf("%-22s %-8s n=%5zu pairs/particle %5.2f nnz %9ld | assembly %8.2f  factor(first) %9.2f  "
                "refactor %9.2f  solve %7.2f\n",
                c.label.c_str(), std::string(to_string(backend)).c_str(), c.conf.size(), pairs_per_particle,
                static_cast<long>(fb.resistance().nonzeros()), median(ta), tf[0], median(tr), median(ts));
  }
  for (SolverBackend newton : {SolverBackend::umfpack, SolverBackend::klu}) {
    if (newton == SolverBackend::klu && (!g_klu || c.conf.size() > 1000)) continue;
    Suspension p(c.conf, settings(SolverBackend::cholmod, newton));
    std::vector<double> y = p.state(), f(y.size()), b(y.size(), 1e-6), z(y.size());
    p.rhs(c.conf.strain, y.data(), f.data());
    std::vector<double> tsetup, tsolve;
    for (int rep = 0; rep < std::max(3, repeats / 2); ++rep) {
      WallTimer s;
      p.newton_setup(c.conf.strain, y.data(), 1e-3);
      tsetup.push_back(1e3 * s.seconds());
      WallTimer v;
      p.newton_solve(b.data(), z.data());
      tsolve.push_back(1e3 * v.seconds());
    }
    const auto& costs = p.newton_costs();
    std::printf("%-22s newton %-8s setup %9.2f ms (of which linearize+assemble %.0f%%)  solve %7.2f ms\n",
                c.label.c_str(), std::string(to_string(newton)).c_str(), median(tsetup),
                100 * costs.assembly / (costs.assembly + costs.factorization), median(tsolve));
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int threads = solver_threads();
  cap_solver_threads(threads);
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 7;
  if (argc > 2) g_skin = std::atof(argv[2]);
  if (argc > 3) g_klu = std::string(argv[3]) != "noklu";
  std::printf("force-balance benchmark: %d solver thread(s), median of %d runs (ms), pair-list skin %.2f\n", threads,
              repeats, g_skin);
  std::vector<Case> cases;
  const std::filesystem::path data = OOBLECK_SHARED_DATA_DIR "/lfdem";
  for (const char* f : {"D3N256VF0.56Bidi1.4_0.5Cubic_7_.dat", "D3N512VF0.56Bidi1.4_0.5Cubic_1_.dat"})
    if (std::filesystem::exists(data / f)) cases.push_back({f, read_configuration(data / f)});
  PackingOptions o;
  o.n = 2048;
  o.phi = 0.56;
  o.min_gap = 1e-3;
  cases.push_back({"generated n=2048 0.56", generate_packing(o)});
  for (const auto& c : cases) measure(c, repeats);
}
