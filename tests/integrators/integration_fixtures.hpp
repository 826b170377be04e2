// Shared set-ups for the integrator tests: a case from inline TOML, a suspension and an
// integrator built from it on a hand-made configuration, and pair-state read-outs.
// Not test cases.
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "oobleck/integrators/integrator.hpp"
#include "oobleck/io/case_file.hpp"
#include "oobleck/problem/suspension.hpp"
#include "oobleck/run/case_settings.hpp"

namespace oobleck::integration_testing {

// Case keys from TOML text plus --set style overrides. [system] is filled with a dummy
// generated system when absent: the tests hand their own configuration to the problem.
inline CaseParameters case_from(const std::string& toml, const std::vector<std::string>& overrides = {}) {
  const bool has_system = toml.find("[system]") != std::string::npos;
  const std::string text = has_system ? toml : "[system]\nn = 2\nphi = 0.01\n" + toml;
  return parse_case(text, "integrator_test.toml", overrides);
}

// Two spheres in a large box sheared hard (repulsion 1/Γ̇ = 0.001 negligible), δ = 0.05 so
// the gap can close, soft springs k_n = 1e4, k_t = 5e3 and friction μ: the pair-contact cases.
inline std::string sheared_pair_case(double mu) {
  return "[flow]\nshear_rate = 1000\n[hydrodynamics]\nregularization = 0.05\n[contact]\nkn = 1e4\nkt = 5e3\nmu = " +
         std::to_string(mu) + "\nrelaxation_time = 1e-3\n[integrator]\nskin = 1.0\n";
}

// Two spheres of radii a1, a2 at p1, p2 in a 20³ box: the pair-contact configurations.
inline Configuration pair_in_box(double a1, double a2, const Vec3& p1, const Vec3& p2) {
  Configuration c;
  c.box = Box(20, 20, 20);
  c.radii = {a1, a2};
  c.positions = {p1, p2};
  return c;
}

// A suspension and an integrator for the case, started on `initial` (at its strain; stress
// control: at time 0, the strain a state component).
struct Integration {
  std::unique_ptr<Suspension> problem;
  std::unique_ptr<Integrator> integrator;

  Integration(const Configuration& initial, const CaseParameters& c)
      : problem(std::make_unique<Suspension>(initial, settings_from_case(c))),
        integrator(make_integrator(c.integrator, *problem, problem->initial_variable())) {}

  double time() const { return integrator->time(); }
  const std::vector<double>& state() const { return integrator->state(); }
  // Observables (and the pair terms in problem->force_balance()) at the current state.
  Observation observe() { return problem->observe(integrator->time(), integrator->state().data()); }
  // Wrapped configuration at the current state.
  Configuration configuration() const { return problem->configuration(integrator->time(), integrator->state().data()); }
};

// Largest distance between corresponding particles of two configurations at the same
// strain (minimum image, so wrapping and rebuild history do not matter).
inline double max_position_difference(const Configuration& a, const Configuration& b) {
  double d = 0;
  for (std::size_t p = 0; p < a.size(); ++p)
    d = std::max(d, a.box.minimum_image(a.positions[p] - b.positions[p], a.strain).norm());
  return d;
}

}  // namespace oobleck::integration_testing
