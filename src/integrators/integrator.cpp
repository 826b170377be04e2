#include "oobleck/integrators/integrator.hpp"

namespace oobleck {

// make_integrator is defined with the table, in registry.cpp; IntegratorStats with its
// counter table, in integrator_stats.cpp.

}  // namespace oobleck
