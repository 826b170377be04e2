#include "oobleck/integrators/integrator.hpp"

#include "oobleck/integrators/backward_euler.hpp"
#include "oobleck/integrators/cvode_bdf.hpp"
#include "oobleck/integrators/fixed_step.hpp"
#include "oobleck/integrators/ida_dae.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

std::unique_ptr<Integrator> make_integrator(const IntegratorParameters& p, OdeProblem& problem, double t0) {
  if (p.method == "bdf") return std::make_unique<CvodeBdf>(problem, p, t0);
  if (p.method == "bdf-dae") return std::make_unique<IdaDae>(problem, p, t0);
  if (p.method == "backward-euler") return std::make_unique<BackwardEuler>(problem, p, t0);
  if (p.method == "euler") return std::make_unique<ExplicitStepper>(problem, p, t0, ExplicitStepper::Scheme::euler);
  if (p.method == "predictor-corrector")
    return std::make_unique<ExplicitStepper>(problem, p, t0, ExplicitStepper::Scheme::predictor_corrector);
  throw InputError("integrator.method = '" + p.method +
                   "' is not available (accepted: bdf, bdf-dae, euler, predictor-corrector, backward-euler)");
}

}  // namespace oobleck
