// RAII and glue for SUNDIALS 6.4: context, serial vectors, CVODE/IDA/KINSOL memory with its
// return-value checks, and a custom direct linear solver with a token matrix that forwards
// setup/solve to C++ callbacks. Not an integrator.
#pragma once

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <cstdio>
#include <functional>
#include <memory>
#include <string>

namespace oobleck::sundials {

class Context {
 public:
  Context();
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  operator SUNContext() const { return ctx_; }

 private:
  SUNContext ctx_ = nullptr;
};

class Vector {
 public:
  Vector(std::size_t n, SUNContext ctx);
  ~Vector();
  Vector(const Vector&) = delete;
  Vector& operator=(const Vector&) = delete;
  N_Vector get() const { return v_; }
  double* data() const { return N_VGetArrayPointer(v_); }
  std::size_t size() const { return static_cast<std::size_t>(N_VGetLength(v_)); }

 private:
  N_Vector v_ = nullptr;
};

// The memory of one CVODE (BDF), IDA or KINSOL instance, freed by the package's *Free when
// the owner goes or reset() is called; it knows its package's flag names.
class SolverMemory {
 public:
  static SolverMemory cvode_bdf(SUNContext ctx);
  static SolverMemory ida(SUNContext ctx);
  static SolverMemory kinsol(SUNContext ctx);

  SolverMemory() = default;
  ~SolverMemory() { reset(); }
  SolverMemory(SolverMemory&& o) noexcept { *this = std::move(o); }
  SolverMemory& operator=(SolverMemory&& o) noexcept;
  SolverMemory(const SolverMemory&) = delete;
  SolverMemory& operator=(const SolverMemory&) = delete;

  void* get() const { return mem_; }
  explicit operator bool() const { return mem_ != nullptr; }
  void reset();

  const char* package() const { return package_; }  // "CVODE", "IDA", "KINSOL"
  std::string flag_name(int flag) const;            // "CV_TOO_MUCH_WORK", ...
  // A set-up or query call (Init, Set*, Get*, tolerances) that fails is a programming error:
  // std::logic_error naming the function and the flag.
  void require(int flag, const char* function) const;
  // The package's *PrintAllStats table (every counter of this instance).
  void print_all_stats(std::FILE* out) const;

 private:
  struct Package;
  SolverMemory(void* mem, const Package& package);
  void* mem_ = nullptr;
  const Package* ops_ = nullptr;
  const char* package_ = "";
};

// solve(b, x) returns 0 on success, > 0 for a recoverable failure, < 0 otherwise.
using SolveCallback = std::function<int(const double* b, double* x)>;

// A SUNLINEARSOLVER_DIRECT solver whose setup is done elsewhere (the integrator's
// linsys / Jacobian callback) and whose solve calls `solve`.
class ForwardingLinearSolver {
 public:
  ForwardingLinearSolver(SUNContext ctx, SolveCallback solve);
  ~ForwardingLinearSolver();
  ForwardingLinearSolver(const ForwardingLinearSolver&) = delete;
  ForwardingLinearSolver& operator=(const ForwardingLinearSolver&) = delete;
  SUNLinearSolver solver() const { return ls_; }
  SUNMatrix matrix() const { return a_; }
  std::string last_error;

 private:
  static int solve_op(SUNLinearSolver s, SUNMatrix a, N_Vector x, N_Vector b, realtype tol);
  SUNLinearSolver ls_ = nullptr;
  SUNMatrix a_ = nullptr;
  SolveCallback solve_;
};

}  // namespace oobleck::sundials
