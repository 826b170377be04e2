// Direct sparse solvers behind one interface: CHOLMOD (SPD, supernodal), KLU and UMFPACK
// (general). Symbolic analysis once per pattern; numeric refactorization per call.
// Not the matrix (block_sparse.hpp) nor the iterative solvers (pcg.hpp).
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "oobleck/linalg/block_sparse.hpp"

namespace oobleck {

enum class SolverBackend { cholmod, klu, umfpack };
SolverBackend parse_solver_backend(std::string_view name);  // throws on unknown names
std::string_view to_string(SolverBackend b);

class SparseSolver {
 public:
  virtual ~SparseSolver() = default;
  // Symbolic analysis (ordering) of the pattern; call again only when the pattern changes.
  virtual void analyze(const BlockSparseMatrix& a) = 0;
  // Numeric factorization of the current values. Throws std::runtime_error on failure
  // (singular, or not positive definite for CHOLMOD).
  virtual void factor(const BlockSparseMatrix& a) = 0;
  // x = A⁻¹ b for the last factorization; x and b may be the same array.
  virtual void solve(const double* b, double* x) = 0;
  virtual std::string_view name() const = 0;
  bool analyzed() const { return analyzed_; }

 protected:
  bool analyzed_ = false;
};

// `symmetric` says the matrix is symmetric positive definite (CHOLMOD needs that).
std::unique_ptr<SparseSolver> make_sparse_solver(SolverBackend backend, bool symmetric);

// Caps OpenMP and OpenBLAS threads (CHOLMOD thrashes with more threads than cores).
void cap_solver_threads(int threads);
int available_cores();
// Threads for the solver libraries: OOBLECK_THREADS if set, else 1 (multithreaded BLAS
// spins in sched_yield on small supernodes and measured slower here; see bench/).
int solver_threads();

}  // namespace oobleck
