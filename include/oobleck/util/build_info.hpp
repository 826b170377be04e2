// What built this executable: the source commit (with -dirty), build type, compiler, and the
// versions of SUNDIALS, SuiteSparse, HDF5 and Eigen from their headers' macros at compile time.
// Not a run's provenance (io/provenance.hpp), which records this with the command and host.
#pragma once

#include <string>

namespace oobleck {

struct BuildInfo {
  std::string commit;      // `git describe --always --dirty`, or "unknown (not built from git)"
  std::string build_type;  // CMAKE_BUILD_TYPE, e.g. Release
  std::string compiler;    // id and version, e.g. "GNU 12.2.0"
  std::string sundials, suitesparse, hdf5, eigen;  // "6.4.1", ...
};

const BuildInfo& build_info();

}  // namespace oobleck
