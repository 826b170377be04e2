#include "oobleck/run/case_settings.hpp"

namespace oobleck {

SuspensionSettings settings_from_case(const CaseParameters& c) {
  SuspensionSettings s;
  s.model.lubrication = {parse_lubrication_model(c.hydrodynamics.lubrication), c.hydrodynamics.regularization,
                         c.hydrodynamics.max_gap, c.hydrodynamics.cutoff_width, c.contact.dashpot_onset};
  s.model.stokes_drag = c.hydrodynamics.stokes_drag;
  s.model.contact = {c.contact.kn, c.contact.tangential_stiffness(), c.contact.mu, c.contact.relaxation_time,
                     c.contact.sliding == "cone"};
  s.model.law = make_contact_law(c.contact.law, c.contact.law_values);
  s.reference_rate = c.flow.reference_rate();
  // F_R* in hydrodynamic units at the reference rate: 6πη0 a1² γ̇_ref = Γ̇_ref F_R*.
  s.model.repulsion = {1.0 / s.reference_rate, c.repulsion.length};
  s.control = c.flow.control;
  s.skin = c.integrator.skin;
  s.resistance_solver = parse_solver_backend(c.integrator.linear_solver);
  if (c.integrator.newton_solver == "gmres") {
    s.newton_method = NewtonMethod::gmres_symmetric;
  } else {
    s.newton_method = NewtonMethod::direct;
    s.newton_solver = parse_solver_backend(c.integrator.newton_solver);
  }
  s.exact_events = c.integrator.events == "exact";
  s.contact_roots = c.integrator.events == "contacts";
  s.rhs_tolerance = c.integrator.rhs_tolerance;
  s.newton_tolerance = c.integrator.newton_tolerance;
  s.stretch_atol_scale = c.integrator.stretch_atol_scale;
  s.exact_stress_jacobian = c.integrator.stress_jacobian == "exact";
  s.slip_settle_passes = c.integrator.slip_passes;
  return s;
}

}  // namespace oobleck
