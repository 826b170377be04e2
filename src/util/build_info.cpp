// The build's description: the generated header (cmake/build_commit.cmake, rewritten only
// when the commit changes) is included here alone, so a commit recompiles this file only.
#include "oobleck/util/build_info.hpp"

#include <H5public.h>
#include <SuiteSparse_config.h>
#include <sundials/sundials_config.h>

#include <Eigen/Core>
#include <fmt/format.h>

#include "oobleck_build_commit.hpp"

namespace oobleck {

const BuildInfo& build_info() {
  static const BuildInfo info{
      OOBLECK_SOURCE_COMMIT,
      OOBLECK_BUILD_TYPE,
      OOBLECK_COMPILER,
      SUNDIALS_VERSION,
      fmt::format("{}.{}.{}", SUITESPARSE_MAIN_VERSION, SUITESPARSE_SUB_VERSION, SUITESPARSE_SUBSUB_VERSION),
      H5_VERSION,
      fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION),
  };
  return info;
}

}  // namespace oobleck
