#include "oobleck/linalg/sparse_solver.hpp"

#include <dlfcn.h>
#include <malloc.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

extern "C" {
#include <cholmod.h>
#include <klu.h>
#include <umfpack.h>
}

#include <fmt/format.h>

namespace oobleck {

SolverBackend parse_solver_backend(std::string_view name) {
  if (name == "cholmod") return SolverBackend::cholmod;
  if (name == "klu") return SolverBackend::klu;
  if (name == "umfpack") return SolverBackend::umfpack;
  throw std::invalid_argument(fmt::format("unknown linear solver '{}' (accepted: cholmod, klu, umfpack)", name));
}

std::string_view to_string(SolverBackend b) {
  switch (b) {
    case SolverBackend::cholmod: return "cholmod";
    case SolverBackend::klu: return "klu";
    case SolverBackend::umfpack: return "umfpack";
  }
  return "?";
}

namespace {

SuiteSparse_long* as_long(const std::vector<Index64>& v) {
  static_assert(sizeof(SuiteSparse_long) == sizeof(Index64));
  return reinterpret_cast<SuiteSparse_long*>(const_cast<Index64*>(v.data()));
}

// Supernodal Cholesky of the upper triangle (CHOLMOD reads only that part with stype = 1).
class CholmodSolver final : public SparseSolver {
 public:
  CholmodSolver() {
    cholmod_l_start(&common_);
    common_.print = 0;
    if (const char* o = std::getenv("OOBLECK_CHOLMOD_ORDERING")) {  // experiments: amd | metis | nesdis | all
      const std::string s(o);
      if (s == "all") {
        common_.nmethods = 9;
      } else {
        common_.nmethods = 1;
        common_.method[0].ordering = s == "metis" ? CHOLMOD_METIS : s == "nesdis" ? CHOLMOD_NESDIS : CHOLMOD_AMD;
      }
    }
  }
  ~CholmodSolver() override {
    free_workspace();
    if (factor_) cholmod_l_free_factor(&factor_, &common_);
    cholmod_l_finish(&common_);
  }
  CholmodSolver(const CholmodSolver&) = delete;
  CholmodSolver& operator=(const CholmodSolver&) = delete;

  void analyze(const BlockSparseMatrix& a) override {
    if (factor_) cholmod_l_free_factor(&factor_, &common_);
    auto view = wrap(a);
    factor_ = cholmod_l_analyze(&view, &common_);
    if (!factor_ || common_.status < CHOLMOD_OK) throw std::runtime_error("CHOLMOD analysis failed");
    n_ = a.rows();
    analyzed_ = true;
  }
  void factor(const BlockSparseMatrix& a) override {
    auto view = wrap(a);
    cholmod_l_factorize(&view, factor_, &common_);
    if (common_.status == CHOLMOD_NOT_POSDEF)
      throw std::runtime_error(fmt::format("CHOLMOD: matrix not positive definite (column {})", factor_->minor));
    if (common_.status < CHOLMOD_OK) throw std::runtime_error("CHOLMOD factorization failed");
  }
  void solve(const double* b, double* x) override {
    cholmod_dense rhs{};
    rhs.nrow = static_cast<size_t>(n_);
    rhs.ncol = 1;
    rhs.nzmax = rhs.nrow;
    rhs.d = rhs.nrow;
    rhs.x = const_cast<double*>(b);
    rhs.xtype = CHOLMOD_REAL;
    rhs.dtype = CHOLMOD_DOUBLE;
    if (!cholmod_l_solve2(CHOLMOD_A, factor_, &rhs, nullptr, &solution_, nullptr, &work_y_, &work_e_, &common_))
      throw std::runtime_error("CHOLMOD solve failed");
    std::memcpy(x, solution_->x, sizeof(double) * n_);
  }
  std::string_view name() const override { return "cholmod"; }

 private:
  cholmod_sparse wrap(const BlockSparseMatrix& a) {
    cholmod_sparse s{};
    s.nrow = s.ncol = static_cast<size_t>(a.rows());
    s.nzmax = static_cast<size_t>(a.nonzeros());
    s.p = as_long(a.column_pointers());
    s.i = as_long(a.row_indices());
    s.x = const_cast<double*>(a.values().data());
    s.stype = 1;
    s.itype = CHOLMOD_LONG;
    s.xtype = CHOLMOD_REAL;
    s.dtype = CHOLMOD_DOUBLE;
    s.sorted = 1;
    s.packed = 1;
    return s;
  }
  void free_workspace() {
    if (solution_) cholmod_l_free_dense(&solution_, &common_);
    if (work_y_) cholmod_l_free_dense(&work_y_, &common_);
    if (work_e_) cholmod_l_free_dense(&work_e_, &common_);
  }
  cholmod_common common_{};
  cholmod_factor* factor_ = nullptr;
  cholmod_dense *solution_ = nullptr, *work_y_ = nullptr, *work_e_ = nullptr;
  Index64 n_ = 0;
};

class KluSolver final : public SparseSolver {
 public:
  KluSolver() { klu_l_defaults(&common_); }
  ~KluSolver() override { release(); }
  KluSolver(const KluSolver&) = delete;
  KluSolver& operator=(const KluSolver&) = delete;

  void analyze(const BlockSparseMatrix& a) override {
    release();
    n_ = a.rows();
    symbolic_ = klu_l_analyze(n_, as_long(a.column_pointers()), as_long(a.row_indices()), &common_);
    if (!symbolic_) throw std::runtime_error(fmt::format("KLU analysis failed (status {})", common_.status));
    analyzed_ = true;
  }
  void factor(const BlockSparseMatrix& a) override {
    auto* ap = as_long(a.column_pointers());
    auto* ai = as_long(a.row_indices());
    auto* ax = const_cast<double*>(a.values().data());
    // Refactor reuses the pivot sequence; fall back to a fresh factorization if it fails.
    if (numeric_ && klu_l_refactor(ap, ai, ax, symbolic_, numeric_, &common_)) return;
    if (numeric_) klu_l_free_numeric(&numeric_, &common_);
    numeric_ = klu_l_factor(ap, ai, ax, symbolic_, &common_);
    if (!numeric_ || common_.status != KLU_OK)
      throw std::runtime_error(fmt::format("KLU factorization failed (status {})", common_.status));
  }
  void solve(const double* b, double* x) override {
    if (x != b) std::memcpy(x, b, sizeof(double) * n_);
    if (!klu_l_solve(symbolic_, numeric_, n_, 1, x, &common_)) throw std::runtime_error("KLU solve failed");
  }
  std::string_view name() const override { return "klu"; }

 private:
  void release() {
    if (numeric_) klu_l_free_numeric(&numeric_, &common_);
    if (symbolic_) klu_l_free_symbolic(&symbolic_, &common_);
  }
  klu_l_common common_{};
  klu_l_symbolic* symbolic_ = nullptr;
  klu_l_numeric* numeric_ = nullptr;
  Index64 n_ = 0;
};

class UmfpackSolver final : public SparseSolver {
 public:
  UmfpackSolver() { umfpack_dl_defaults(control_); }
  ~UmfpackSolver() override { release(); }
  UmfpackSolver(const UmfpackSolver&) = delete;
  UmfpackSolver& operator=(const UmfpackSolver&) = delete;

  void analyze(const BlockSparseMatrix& a) override {
    release();
    n_ = a.rows();
    const int status = umfpack_dl_symbolic(n_, n_, as_long(a.column_pointers()), as_long(a.row_indices()),
                                           a.values().data(), &symbolic_, control_, info_);
    if (status != UMFPACK_OK) throw std::runtime_error(fmt::format("UMFPACK symbolic failed ({})", status));
    matrix_ = &a;
    analyzed_ = true;
  }
  void factor(const BlockSparseMatrix& a) override {
    if (numeric_) umfpack_dl_free_numeric(&numeric_);
    const int status = umfpack_dl_numeric(as_long(a.column_pointers()), as_long(a.row_indices()),
                                          a.values().data(), symbolic_, &numeric_, control_, info_);
    if (status != UMFPACK_OK) throw std::runtime_error(fmt::format("UMFPACK numeric failed ({})", status));
    matrix_ = &a;
  }
  void solve(const double* b, double* x) override {
    const double* rhs = b;
    if (x == b) {
      scratch_.assign(b, b + n_);
      rhs = scratch_.data();
    }
    const int status = umfpack_dl_solve(UMFPACK_A, as_long(matrix_->column_pointers()), as_long(matrix_->row_indices()),
                                        matrix_->values().data(), x, rhs, numeric_, control_, info_);
    if (status != UMFPACK_OK) throw std::runtime_error(fmt::format("UMFPACK solve failed ({})", status));
  }
  std::string_view name() const override { return "umfpack"; }

 private:
  void release() {
    if (numeric_) umfpack_dl_free_numeric(&numeric_);
    if (symbolic_) umfpack_dl_free_symbolic(&symbolic_);
  }
  double control_[UMFPACK_CONTROL]{};
  double info_[UMFPACK_INFO]{};
  void *symbolic_ = nullptr, *numeric_ = nullptr;
  const BlockSparseMatrix* matrix_ = nullptr;
  std::vector<double> scratch_;
  Index64 n_ = 0;
};

}  // namespace

std::unique_ptr<SparseSolver> make_sparse_solver(SolverBackend backend, bool symmetric) {
  switch (backend) {
    case SolverBackend::cholmod:
      if (!symmetric) throw std::invalid_argument("CHOLMOD needs a symmetric positive definite matrix");
      return std::make_unique<CholmodSolver>();
    case SolverBackend::klu: return std::make_unique<KluSolver>();
    case SolverBackend::umfpack: return std::make_unique<UmfpackSolver>();
  }
  throw std::invalid_argument("unknown solver backend");
}

int available_cores() {
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<int>(n) : 1;
}

int solver_threads() {
  if (const char* env = std::getenv("OOBLECK_THREADS")) {
    const int t = std::atoi(env);
    if (t > 0) return std::min(t, available_cores());
  }
  return 1;
}

void keep_freed_memory() {
  // UMFPACK and CHOLMOD allocate and memset large workspaces per factorization; keeping
  // freed blocks in the heap (no mmap/munmap per call) removes the page-fault churn.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

void cap_solver_threads(int threads) {
  keep_freed_memory();
  threads = std::max(1, threads);
  omp_set_num_threads(threads);
  // OpenBLAS is loaded through libblas.so.3 when Debian's alternative points at it.
  using SetThreads = void (*)(int);
  if (auto f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(threads);
}

}  // namespace oobleck
