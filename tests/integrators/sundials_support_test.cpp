// The SUNDIALS glue: solver memory names its package's flags, and a failed set-up call is a
// std::logic_error naming the function and the flag (KINSOL's return values included).
#include <gtest/gtest.h>

#include <cvode/cvode.h>
#include <ida/ida.h>
#include <kinsol/kinsol.h>

#include <stdexcept>
#include <string>

#include "oobleck/integrators/sundials_support.hpp"

using namespace oobleck::sundials;

namespace {

std::string logic_error_of(const SolverMemory& mem, int flag, const char* function) {
  try {
    mem.require(flag, function);
  } catch (const std::logic_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SundialsSupport, a_rejected_set_call_is_a_logic_error_naming_function_and_flag) {
  Context ctx;
  const SolverMemory cvode = SolverMemory::cvode_bdf(ctx);
  EXPECT_EQ(std::string(cvode.package()), "CVODE");
  EXPECT_EQ(logic_error_of(cvode, CVodeSetMaxOrd(cvode.get(), 3), "CVodeSetMaxOrd"), "");
  EXPECT_EQ(logic_error_of(cvode, CVodeSetMaxOrd(cvode.get(), 0), "CVodeSetMaxOrd"),
            "CVodeSetMaxOrd failed: CV_ILL_INPUT (-22)");
  const SolverMemory ida = SolverMemory::ida(ctx);
  EXPECT_EQ(logic_error_of(ida, IDASetMaxOrd(ida.get(), 0), "IDASetMaxOrd"), "IDASetMaxOrd failed: IDA_ILL_INPUT (-22)");
  const SolverMemory kinsol = SolverMemory::kinsol(ctx);
  EXPECT_EQ(logic_error_of(kinsol, KINSetNumMaxIters(kinsol.get(), -1), "KINSetNumMaxIters"),
            "KINSetNumMaxIters failed: KIN_ILL_INPUT (-2)");
}

TEST(SundialsSupport, memory_moves_and_frees_once) {
  Context ctx;
  SolverMemory a = SolverMemory::cvode_bdf(ctx);
  void* raw = a.get();
  SolverMemory b = std::move(a);
  EXPECT_FALSE(a);
  EXPECT_EQ(b.get(), raw);
  EXPECT_EQ(b.flag_name(CV_TOO_MUCH_WORK), "CV_TOO_MUCH_WORK");
  b.reset();
  EXPECT_FALSE(b);
  b.reset();  // a second reset frees nothing
}
