// Benchmark: oobleck's own PCG and GMRES (src/linalg/pcg.cpp, gmres.cpp) against SUNDIALS'
// SUNLinSol_PCG and SUNLinSol_SPGMR on the systems they solve in a run, with the same
// operator, the same preconditioner (a CHOLMOD factor from an earlier configuration: the
// stale factor of a step) and the same tolerance. Median of repeated solves, milliseconds;
// iterations and the true relative residual ‖b − Ax‖/‖b‖ of each answer.
//
// Read it as: which Krylov code oobleck should call. The preconditioner solve dominates
// both (one CHOLMOD solve per iteration), so iteration counts decide; the vector work and
// the warm start are what differ. Usage: krylov_bench [REPEATS] [DISPLACEMENT] (defaults
// 9, 1e-3 a1: the particles move that far between the factor and the solve).
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_pcg.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "oobleck/io/configuration_io.hpp"
#include "oobleck/linalg/gmres.hpp"
#include "oobleck/linalg/pcg.hpp"
#include "oobleck/problem/suspension.hpp"
#include "oobleck/util/timer.hpp"

using namespace oobleck;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The operator and preconditioner both codes get.
struct System {
  const BlockSparseMatrix* a = nullptr;
  SparseSolver* preconditioner = nullptr;
};

int sundials_times(void* data, N_Vector v, N_Vector z) {
  static_cast<System*>(data)->a->multiply(N_VGetArrayPointer(v), N_VGetArrayPointer(z));
  return 0;
}
int sundials_precondition(void* data, N_Vector r, N_Vector z, realtype, int) {
  static_cast<System*>(data)->preconditioner->solve(N_VGetArrayPointer(r), N_VGetArrayPointer(z));
  return 0;
}

double relative_residual(const BlockSparseMatrix& a, const Eigen::VectorXd& b, const Eigen::VectorXd& x) {
  Eigen::VectorXd ax;
  a.multiply(x, ax);
  return (b - ax).norm() / b.norm();
}

struct Result {
  double ms = 0;
  int iterations = 0;
  double residual = 0;
};

void print(const char* what, const char* code, const Result& r) {
  std::printf("  %-34s %-9s %8.2f ms  %3d iterations  residual %.2e\n", what, code, r.ms, r.iterations, r.residual);
}

// Our solver: warm start from the preconditioner's own answer, as force_balance.cpp and
// newton_system.cpp do.
template <class Solve>
Result ours(const System& s, const Eigen::VectorXd& b, int repeats, Solve solve) {
  std::vector<double> t;
  Result r;
  for (int k = 0; k < repeats; ++k) {
    WallTimer w;
    Eigen::VectorXd x(b.size());
    s.preconditioner->solve(b.data(), x.data());
    r.iterations = solve(x);
    t.push_back(1e3 * w.seconds());
    r.residual = relative_residual(*s.a, b, x);
  }
  r.ms = median(t);
  return r;
}

// SUNDIALS' solver on the same warm start (SetZeroGuess off) and tolerance δ = tol ‖b‖.
Result theirs(System& s, const Eigen::VectorXd& b, double tolerance, int repeats, bool gmres, SUNContext ctx) {
  const sunindextype n = b.size();
  N_Vector vb = N_VNew_Serial(n, ctx), vx = N_VNew_Serial(n, ctx);
  std::copy(b.data(), b.data() + n, N_VGetArrayPointer(vb));
  SUNLinearSolver ls =
      gmres ? SUNLinSol_SPGMR(vx, SUN_PREC_RIGHT, 60, ctx) : SUNLinSol_PCG(vx, SUN_PREC_RIGHT, 100, ctx);
  if (gmres) SUNLinSol_SPGMRSetGSType(ls, SUN_MODIFIED_GS);
  SUNLinSolSetATimes(ls, &s, sundials_times);
  SUNLinSolSetPreconditioner(ls, &s, nullptr, sundials_precondition);
  SUNLinSolInitialize(ls);
  SUNLinSolSetZeroGuess(ls, SUNFALSE);
  std::vector<double> t;
  Result r;
  for (int k = 0; k < repeats; ++k) {
    WallTimer w;
    s.preconditioner->solve(b.data(), N_VGetArrayPointer(vx));
    SUNLinSolSetup(ls, nullptr);
    const int flag = SUNLinSolSolve(ls, nullptr, vx, vb, tolerance * b.norm());
    t.push_back(1e3 * w.seconds());
    if (flag != SUNLS_SUCCESS) std::printf("  (SUNDIALS %s returned %d)\n", gmres ? "SPGMR" : "PCG", flag);
    r.iterations = SUNLinSolNumIters(ls);
    r.residual = relative_residual(*s.a, b, Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(vx), n));
  }
  r.ms = median(t);
  SUNLinSolFree(ls);
  N_VDestroy(vb);
  N_VDestroy(vx);
  return r;
}

SuspensionSettings bench_settings() {
  SuspensionSettings s;
  s.model.contact = {1e5, 5e4, 1.0, 1e-3};
  s.model.repulsion = {1.0, 0.05};
  return s;
}

void measure(const std::string& label, const Configuration& conf, int repeats, double displacement, SUNContext ctx) {
  std::printf("%s (n = %zu), factor at the configuration, solve after moves of %.0e a1:\n", label.c_str(), conf.size(),
              displacement);
  Suspension p(conf, bench_settings());
  std::vector<double> y0 = p.state(), y1 = y0, f(y0.size());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-displacement, displacement);
  for (std::size_t k = 0; k < 3 * conf.size(); ++k) y1[k] += u(rng);

  // Resistance R (SPD): PCG on the stale factor, the RHS solves' path.
  p.rhs(conf.strain, y0.data(), f.data());
  auto stale_r = make_sparse_solver(SolverBackend::cholmod, true);
  stale_r->analyze(p.force_balance().resistance());
  stale_r->factor(p.force_balance().resistance());
  p.rhs(conf.strain, y1.data(), f.data());
  const BlockSparseMatrix r1 = p.force_balance().resistance();
  const Eigen::VectorXd b = p.force_balance().strain_forcing() + p.force_balance().conservative_force();
  System rs{&r1, stale_r.get()};
  const double tol = 1e-8;  // the RHS solves' default (integrator.rhs_tolerance)
  print("R u = F, PCG, tol 1e-8", "oobleck", ours(rs, b, repeats, [&](Eigen::VectorXd& x) {
          return preconditioned_cg([&](const Eigen::VectorXd& v, Eigen::VectorXd& z) { r1.multiply(v, z); },
                                   [&](const Eigen::VectorXd& v, Eigen::VectorXd& z) {
                                     z.resize(v.size());
                                     stale_r->solve(v.data(), z.data());
                                   },
                                   b, x, tol, 100)
              .iterations;
        }));
  print("", "SUNDIALS", theirs(rs, b, tol, repeats, false, ctx));

  // Newton matrix N = R − γKΛ⁻¹Q (nonsymmetric): GMRES on a stale factor of sym(N0).
  const double gamma = 1e-4;
  p.newton_setup(conf.strain, y0.data(), gamma);
  BlockSparseMatrix sym0 = p.newton_system().matrix();
  const auto& mirror = sym0.transpose_index();
  const std::vector<double> v0 = sym0.values();
  for (std::size_t k = 0; k < v0.size(); ++k) sym0.values()[k] = 0.5 * (v0[k] + v0[mirror[k]]);
  auto stale_n = make_sparse_solver(SolverBackend::cholmod, true);
  stale_n->analyze(sym0);
  stale_n->factor(sym0);
  p.rhs(conf.strain, y1.data(), f.data());
  p.newton_setup(conf.strain, y1.data(), gamma);
  const BlockSparseMatrix n1 = p.newton_system().matrix();
  System ns{&n1, stale_n.get()};
  const double gtol = 1e-9;  // the Newton solves' default (integrator.newton_tolerance)
  print("N w = f, GMRES(60), tol 1e-9", "oobleck", ours(ns, b, repeats, [&](Eigen::VectorXd& x) {
          return gmres([&](const Eigen::VectorXd& v, Eigen::VectorXd& z) { n1.multiply(v, z); },
                       [&](const Eigen::VectorXd& v, Eigen::VectorXd& z) {
                         z.resize(v.size());
                         stale_n->solve(v.data(), z.data());
                       },
                       b, x, gtol, 60, 60)
              .iterations;
        }));
  print("", "SUNDIALS", theirs(ns, b, gtol, repeats, true, ctx));
}

}  // namespace

int main(int argc, char** argv) {
  cap_solver_threads(solver_threads());
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 9;
  const double displacement = argc > 2 ? std::atof(argv[2]) : 1e-3;
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  std::printf("Krylov benchmark: median of %d solves, %d solver thread(s)\n", repeats, solver_threads());
  const std::filesystem::path data = OOBLECK_SHARED_DATA_DIR "/lfdem";
  const std::filesystem::path thickened = OOBLECK_SOURCE_DIR "/tests/regression/data/n256_thickened.dat";
  if (std::filesystem::exists(thickened))
    measure("n = 256 thickened (strain 0.3 at rate 1)", read_configuration(thickened), repeats, displacement, ctx);
  for (const char* f : {"D3N256VF0.56Bidi1.4_0.5Cubic_7_.dat", "D3N512VF0.56Bidi1.4_0.5Cubic_1_.dat"})
    if (std::filesystem::exists(data / f)) measure(f, read_configuration(data / f), repeats, displacement, ctx);
  SUNContext_Free(&ctx);
}
