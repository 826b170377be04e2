// Benchmark: every integrator on the n = 256, φ = 0.56 LF_DEM configuration (μ = 1,
// kn = 1e5, kt = 5e4, λ_D = 0.05) at Γ̇ = 0.02 and Γ̇ = 1, over strain 0.05 from a
// pre-sheared state (Γ̇ = 1: thickened, ~4 contacts per particle).
//
// Each method restarts from the same checkpoint of a pre-shear run (cached in the output
// folder), so all see the same state including contact stretches. Printed per method:
// steps, RHS evaluations, Newton iterations, error-test failures, setups, events (columns
// named as in kIntegratorCounters, integrators/integrator_stats.hpp), wall seconds
// per unit strain, and the error of the η_r series (max relative deviation over the rows,
// every 0.001 strain) against BDF at the reference tolerance (--reference-rtol).
//
// usage: integrators_bench [OUT_DIR] [--rates 0.02,1] [--preshear 0.5] [--window 0.05]
//        [--reference-rtol 1e-8] [--preshear-rtol 1e-3] [--rtols 1e-3,1e-4,1e-5,1e-6]
//        [--exact-rtols 1e-3,1e-4,1e-5,1e-6] [--methods bdf-dae,predictor-corrector,euler,backward-euler]
//        [--dae-rtols 1e-4] [--disp-maxes 1e-3]  (LF_DEM step rule for predictor-corrector and euler)
//   The reference η_r series is cached in OUT_DIR/rateR/reference-rtolX.txt, so several
//   processes (one per core) can share it and split the variants between them.
//        [--max-wall S]  (stop any one run after S wall seconds and report its cost so far)
//        [--quick]   (quick: fewer methods, for a smoke test)
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

#include <fmt/format.h>

#include "oobleck/io/case_file.hpp"
#include "oobleck/io/steady_summary.hpp"
#include "oobleck/linalg/sparse_solver.hpp"
#include "oobleck/run/simulation.hpp"
#include "oobleck/study/study.hpp"
#include "oobleck/util/errors.hpp"
#include "oobleck/util/interrupt.hpp"

using namespace oobleck;
namespace fs = std::filesystem;

namespace {

struct Variant {
  std::string label;
  std::vector<std::string> sets;
};

// A comma list of positive numbers (the study commands' parser); an empty one means none.
std::vector<double> number_list(const std::string& s, const char* option) {
  return s.empty() ? std::vector<double>{} : parse_number_list(s, option);
}

std::string base_case(double rate, double preshear, double preshear_rtol) {
  return fmt::format(R"(name = "bench256"
[system]
configuration = "{}/lfdem/D3N256VF0.56Bidi1.4_0.5Cubic_7_.dat"
[flow]
shear_rate = {}
[contact]
kn = 1e5
kt = 5e4
mu = 1.0
[repulsion]
length = 0.05
[integrator]
method = "bdf"
rtol = {}
atol = {}
[run]
strain = {}
output_interval = 0.001
snapshot_interval = 0.05
checkpoint_interval = 0.05
)",
                     OOBLECK_SHARED_DATA_DIR, rate, preshear_rtol, preshear_rtol * 1e-3, preshear);
}

struct Outcome {
  IntegratorStats stats;
  std::vector<double> eta;
  double strain = 0, wall = 0;
  int code = 0;
};

// The counters printed per method (rows of kIntegratorCounters), each as wide as its name.
constexpr const IntegratorCounter* kPrintedCounters[] = {find_counter("steps"),         find_counter("rhs_evals"),
                                                     find_counter("newton_iters"),  find_counter("error_test_fails"),
                                                     find_counter("linear_setups"), find_counter("events")};
static_assert([] {
  for (const IntegratorCounter* c : kPrintedCounters)
    if (!c || !c->count) return false;
  return true;
}(), "every printed counter is an integer counter of kIntegratorCounters");
int counter_width(const IntegratorCounter& c) { return std::max(7, static_cast<int>(c.name.size())); }

// The wall cap: SIGALRM asks the run to stop as SIGINT would (checkpoint, exit code 130).
void on_alarm(int) { request_interrupt(); }

Outcome resume(const fs::path& prepared, const fs::path& scratch, double total, const std::vector<std::string>& sets,
               unsigned max_wall) {
  fs::copy_file(prepared, scratch, fs::copy_options::overwrite_existing);
  SimulationOptions o;
  o.progress = false;
  auto sim = Simulation::resume(scratch, total, o, sets);
  const IntegratorStats before = sim->record().checkpoint->stats;
  const double from = sim->record().checkpoint->strain;
  Outcome out;
  clear_interrupt();
  if (max_wall > 0) alarm(max_wall);
  out.code = sim->run();
  alarm(0);
  clear_interrupt();
  const RunRecord& r = sim->record();
  out.stats = counters_since(r.stats, before);  // counters of this segment only
  out.wall = out.stats.wall_seconds;
  const auto& s = r.series.column("strain");
  const auto& v = r.series.column("viscosity");
  for (std::size_t k = 0; k < s.size(); ++k)
    if (s[k] >= from - 1e-12) out.eta.push_back(v[k]);  // the window: rows from the checkpoint on
  // The strain this segment covered (a stopped run: up to its last row or checkpoint).
  out.strain = std::max(r.checkpoint ? r.checkpoint->strain : 0.0, s.back()) - from;
  return out;
}

// The command line (see the usage at the top).
struct BenchOptions {
  fs::path out = "bench-out/integrators";
  std::vector<double> rates = {0.02, 1.0};
  double preshear = 0.5, window = 0.05, reference_rtol = 1e-8, preshear_rtol = 1e-3;
  bool quick = false;
  unsigned max_wall = 0;
  std::vector<double> rtols = {1e-3, 1e-4, 1e-5, 1e-6}, exact_rtols = rtols;
  std::string methods = "bdf-dae,predictor-corrector,euler,backward-euler";
  std::vector<double> disp_maxes = {1e-3}, dae_rtols = {1e-4};
};

// Throws InputError on a malformed number list; a bare argument is the output folder.
BenchOptions parse_bench_arguments(int argc, char** argv) {
  BenchOptions b;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--quick") b.quick = true;
    else if (a == "--preshear" && k + 1 < argc) b.preshear = std::atof(argv[++k]);
    else if (a == "--max-wall" && k + 1 < argc) b.max_wall = static_cast<unsigned>(std::atof(argv[++k]));
    else if (a == "--window" && k + 1 < argc) b.window = std::atof(argv[++k]);
    else if (a == "--reference-rtol" && k + 1 < argc) b.reference_rtol = std::atof(argv[++k]);
    else if (a == "--preshear-rtol" && k + 1 < argc) b.preshear_rtol = std::atof(argv[++k]);
    else if (a == "--rates" && k + 1 < argc) b.rates = number_list(argv[++k], "--rates");
    else if (a == "--rtols" && k + 1 < argc) b.rtols = number_list(argv[++k], "--rtols");
    else if (a == "--exact-rtols" && k + 1 < argc) b.exact_rtols = number_list(argv[++k], "--exact-rtols");
    else if (a == "--methods" && k + 1 < argc) b.methods = argv[++k];
    else if (a == "--dae-rtols" && k + 1 < argc) b.dae_rtols = number_list(argv[++k], "--dae-rtols");
    else if (a == "--disp-maxes" && k + 1 < argc) b.disp_maxes = number_list(argv[++k], "--disp-maxes");
    else b.out = a;
  }
  return b;
}

// BDF at the reference tolerance: the η_r series every variant is compared with.
Variant reference_variant(double reference_rtol) {
  return {fmt::format("reference bdf rtol {:.0e}", reference_rtol),
          {fmt::format("integrator.rtol={}", reference_rtol), fmt::format("integrator.atol={}", reference_rtol * 1e-3)}};
}

// The benchmarked runs, in the order they are printed.
std::vector<Variant> bench_variants(const BenchOptions& b) {
  std::vector<Variant> variants;
  for (double rtol : b.rtols)
    variants.push_back({fmt::format("bdf rtol {:.0e} step-through", rtol),
                        {fmt::format("integrator.rtol={}", rtol), fmt::format("integrator.atol={}", rtol * 1e-3)}});
  for (double rtol : b.exact_rtols)
    if (!b.quick || rtol == 1e-4)
      variants.push_back({fmt::format("bdf rtol {:.0e} exact events", rtol),
                          {fmt::format("integrator.rtol={}", rtol), fmt::format("integrator.atol={}", rtol * 1e-3),
                           "integrator.events=exact"}});
  auto wanted = [&](const std::string& m) { return ("," + b.methods + ",").find("," + m + ",") != std::string::npos; };
  if (wanted("bdf-dae"))
    for (double rtol : b.dae_rtols)
      variants.push_back({fmt::format("bdf-dae rtol {:.0e}", rtol),
                          {"integrator.method=bdf-dae", fmt::format("integrator.rtol={}", rtol),
                           fmt::format("integrator.atol={}", rtol * 1e-3)}});
  for (const char* m : {"predictor-corrector", "euler"})
    if (wanted(m))
      for (double d : b.disp_maxes)
        variants.push_back({fmt::format("{} disp_max {:.0e}", m, d),
                            {fmt::format("integrator.method={}", m), fmt::format("integrator.disp_max={}", d)}});
  if (wanted("backward-euler"))
    variants.push_back({"backward-euler dt 1e-4", {"integrator.method=backward-euler", "integrator.dt=1e-4"}});
  return variants;
}

// The pre-sheared state every variant starts from, run once and cached as DIR/preshear.h5;
// false when the pre-shear run failed.
bool prepare_preshear(const fs::path& dir, const fs::path& prepared, double rate, const BenchOptions& b) {
  if (fs::exists(prepared)) return true;
  const fs::path case_file = dir / "case.toml";
  std::FILE* f = std::fopen(case_file.c_str(), "w");
  std::fputs(base_case(rate, b.preshear, b.preshear_rtol).c_str(), f);
  std::fclose(f);
  SimulationOptions o;
  o.run_file = prepared;
  o.progress = true;
  Simulation pre(load_case(case_file), o);
  if (pre.run() != 0) {
    std::printf("pre-shear at rate %g failed: %s\n", rate, pre.record().diagnosis.c_str());
    return false;
  }
  return true;
}

void print_table_header(double rate) {
  std::printf("\nshear rate %g\n%-36s", rate, "method");
  for (const IntegratorCounter* c : kPrintedCounters) std::printf(" %*s", counter_width(*c), std::string(c->name).c_str());
  std::printf(" %10s %10s %6s\n", "s/strain", "eta err", "Z");
}

// One table row: counters, cost per strain, η_r error against the reference, contacts per particle.
void print_outcome_row(const Variant& v, const Outcome& o, const std::vector<double>& reference, const fs::path& scratch,
                       double preshear) {
  double err = 0;
  const std::size_t m = std::min(reference.size(), o.eta.size());
  for (std::size_t k = 0; k < m; ++k) err = std::max(err, std::abs(o.eta[k] / reference[k] - 1));
  const RunRecord r = read_run_file(scratch);
  std::vector<double> zs, strains;  // the rows of the window past the pre-shear
  const auto& strain = r.series.column("strain");
  const auto& contacts = r.series.column(QuantityName("contacts_per_particle"));
  for (std::size_t k = 0; k < strain.size(); ++k)
    if (strain[k] >= preshear - 1e-12) zs.push_back(contacts[k]), strains.push_back(strain[k]);
  const double z = steady_mean(zs, strains, 0.0).mean;
  const std::string note = o.code == 130 ? fmt::format("  (stopped at the wall cap after strain {:.4f})", o.strain)
                           : o.code    ? std::string("  (failed)")
                                       : std::string();
  std::printf("%-36s", v.label.c_str());
  for (const IntegratorCounter* c : kPrintedCounters) std::printf(" %*ld", counter_width(*c), o.stats.*c->count);
  std::printf(" %10.1f %10.2e %6.2f%s\n", o.wall / std::max(o.strain, 1e-12), err, z, note.c_str());
  std::fflush(stdout);
}

// Every variant at one shear rate, the reference first unless its series is cached.
void bench_rate(double rate, const BenchOptions& b, const std::vector<Variant>& variants) {
  const fs::path dir = b.out / fmt::format("rate{}", rate);
  fs::create_directories(dir);
  const fs::path prepared = dir / "preshear.h5";
  if (!prepare_preshear(dir, prepared, rate, b)) return;
  const double total = b.preshear + b.window;
  const Variant reference_run = reference_variant(b.reference_rtol);
  print_table_header(rate);
  // The reference series: computed once per rate and tolerance, then read from its cache.
  std::vector<double> reference;
  const fs::path cache = dir / fmt::format("reference-rtol{:.0e}-window{}.txt", b.reference_rtol, b.window);
  if (std::ifstream in(cache); in) {
    for (double v; in >> v;) reference.push_back(v);
    std::printf("%-36s (cached in %s)\n", reference_run.label.c_str(), cache.c_str());
  }
  const fs::path scratch = dir / fmt::format("scratch-{}.h5", ::getpid());  // one per process
  std::vector<Variant> todo = variants;
  if (reference.empty()) todo.insert(todo.begin(), reference_run);
  for (const auto& v : todo) {
    Outcome o;
    try {
      o = resume(prepared, scratch, total, v.sets, reference.empty() ? 0 : b.max_wall);
    } catch (const std::exception& e) {
      std::printf("%-36s failed: %s\n", v.label.c_str(), e.what());
      continue;
    }
    if (reference.empty()) {
      reference = o.eta;
      std::ofstream c(cache);
      c.precision(17);
      for (double e : reference) c << e << "\n";
    }
    print_outcome_row(v, o, reference, scratch, b.preshear);
  }
}

}  // namespace

int main(int argc, char** argv) {
  cap_solver_threads(solver_threads());
  BenchOptions b;
  try {
    b = parse_bench_arguments(argc, argv);
  } catch (const InputError& e) {
    std::fprintf(stderr, "integrators_bench: %s\n", e.what());
    return 2;
  }
  std::signal(SIGALRM, on_alarm);
  if (!fs::exists(fs::path(OOBLECK_SHARED_DATA_DIR) / "lfdem")) {
    std::puts("../shared/data/lfdem is absent: nothing to benchmark");
    return 0;
  }
  fs::create_directories(b.out);
  const std::vector<Variant> variants = bench_variants(b);
  std::printf("integrators benchmark: n = 256, phi = 0.56, strain window %.3g after %.3g of pre-shear\n", b.window,
              b.preshear);
  for (double rate : b.rates) bench_rate(rate, b, variants);
}
