#include "oobleck/integrators/sundials_support.hpp"

#include <cvode/cvode.h>
#include <fmt/format.h>
#include <ida/ida.h>
#include <kinsol/kinsol.h>

#include <cstdlib>
#include <stdexcept>
#include <utility>

namespace oobleck::sundials {

Context::Context() {
  if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create failed");
}
Context::~Context() { SUNContext_Free(&ctx_); }

Vector::Vector(std::size_t n, SUNContext ctx) : v_(N_VNew_Serial(static_cast<sunindextype>(n), ctx)) {
  if (!v_) throw std::runtime_error("N_VNew_Serial failed");
}
Vector::~Vector() { N_VDestroy(v_); }

// What differs between the three packages' memory: how to free it, name a flag, print the stats.
struct SolverMemory::Package {
  const char* name;
  void (*free)(void** mem);
  char* (*flag_name)(long flag);
  int (*print_all_stats)(void* mem, std::FILE* out, SUNOutputFormat format);
};

SolverMemory::SolverMemory(void* mem, const Package& package) : mem_(mem), ops_(&package), package_(package.name) {
  if (!mem_) throw std::runtime_error(fmt::format("{} memory allocation failed", package_));
}

SolverMemory SolverMemory::cvode_bdf(SUNContext ctx) {
  static const Package cvode{"CVODE", CVodeFree, CVodeGetReturnFlagName, CVodePrintAllStats};
  return SolverMemory(CVodeCreate(CV_BDF, ctx), cvode);
}

SolverMemory SolverMemory::ida(SUNContext ctx) {
  static const Package ida{"IDA", IDAFree, IDAGetReturnFlagName, IDAPrintAllStats};
  return SolverMemory(IDACreate(ctx), ida);
}

SolverMemory SolverMemory::kinsol(SUNContext ctx) {
  static const Package kinsol{"KINSOL", KINFree, KINGetReturnFlagName, KINPrintAllStats};
  return SolverMemory(KINCreate(ctx), kinsol);
}

SolverMemory& SolverMemory::operator=(SolverMemory&& o) noexcept {
  if (this != &o) {
    reset();
    mem_ = std::exchange(o.mem_, nullptr);
    ops_ = std::exchange(o.ops_, nullptr);
    package_ = std::exchange(o.package_, "");
  }
  return *this;
}

void SolverMemory::reset() {
  if (mem_) ops_->free(&mem_);
  mem_ = nullptr;
}

std::string SolverMemory::flag_name(int flag) const {
  if (!ops_) return std::to_string(flag);
  // The *GetReturnFlagName functions return a malloc'ed string that the caller frees.
  char* name = ops_->flag_name(flag);
  std::string out = name ? name : std::to_string(flag);
  std::free(name);
  return out;
}

void SolverMemory::require(int flag, const char* function) const {
  if (flag < 0) throw std::logic_error(fmt::format("{} failed: {} ({})", function, flag_name(flag), flag));
}

void SolverMemory::print_all_stats(std::FILE* out) const {
  if (mem_) require(ops_->print_all_stats(mem_, out, SUN_OUTPUTFORMAT_TABLE), "*PrintAllStats");
}

namespace {
SUNLinearSolver_Type direct_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID custom_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int noop_setup(SUNLinearSolver, SUNMatrix) { return 0; }
int noop_initialize(SUNLinearSolver) { return 0; }
// The object is owned by C++: free only the SUNDIALS shell (never the content).
int free_shell(SUNLinearSolver s) {
  if (!s) return 0;
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return 0;
}
SUNMatrix_ID token_id(SUNMatrix) { return SUNMATRIX_CUSTOM; }
void destroy_token(SUNMatrix a) {
  if (!a) return;
  a->content = nullptr;
  SUNMatFreeEmpty(a);
}
int zero_token(SUNMatrix) { return 0; }  // KINSOL and IDA zero the matrix before the Jacobian call
}  // namespace

ForwardingLinearSolver::ForwardingLinearSolver(SUNContext ctx, SolveCallback solve) : solve_(std::move(solve)) {
  ls_ = SUNLinSolNewEmpty(ctx);
  a_ = SUNMatNewEmpty(ctx);
  if (!ls_ || !a_) throw std::runtime_error("SUNDIALS allocation failed");
  ls_->content = this;
  ls_->ops->gettype = direct_type;
  ls_->ops->getid = custom_id;
  ls_->ops->initialize = noop_initialize;
  ls_->ops->setup = noop_setup;
  ls_->ops->solve = solve_op;
  ls_->ops->free = free_shell;
  a_->ops->getid = token_id;
  a_->ops->destroy = destroy_token;
  a_->ops->zero = zero_token;
}

ForwardingLinearSolver::~ForwardingLinearSolver() {
  if (a_) SUNMatDestroy(a_);
  if (ls_) SUNLinSolFree(ls_);
}

int ForwardingLinearSolver::solve_op(SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, realtype) {
  auto* self = static_cast<ForwardingLinearSolver*>(s->content);
  const int r = self->solve_(N_VGetArrayPointer(b), N_VGetArrayPointer(x));
  if (r > 0) return SUNLS_PACKAGE_FAIL_REC;
  if (r < 0) return SUNLS_PACKAGE_FAIL_UNREC;
  return SUNLS_SUCCESS;
}

}  // namespace oobleck::sundials
