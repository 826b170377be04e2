// The suspension as an ODE/DAE problem: state layout, right-hand side (force balance solve
// per evaluation), sparse Newton solves in velocity space, contact events and pair-list
// rebuilds, and the observables of a state. Not an integrator.
//
// Independent variable t: time in the model's unit 1/γ̇_ref (hydrodynamic units at the
// reference rate). Rate control: γ̇/γ̇_ref = 1, so t is the strain. Stress control: γ̇/γ̇_ref
// follows from σ_xz = σ_target at every evaluation and may vanish or change sign; the strain
// (the Lees-Edwards shift) is then a state component, dγ/dt = γ̇/γ̇_ref.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "oobleck/geometry/configuration.hpp"
#include "oobleck/problem/flow_control.hpp"
#include "oobleck/problem/force_balance.hpp"
#include "oobleck/problem/newton_system.hpp"
#include "oobleck/problem/ode_problem.hpp"
#include "oobleck/state/contact_history.hpp"
#include "oobleck/state/state_layout.hpp"

namespace oobleck {

struct SuspensionSettings {
  ModelParameters model;  // hydrodynamic units at the reference rate
  FlowControl control = FlowControl::rate;
  double skin = 0.5;
  SolverBackend resistance_solver = SolverBackend::cholmod;
  SolverBackend newton_solver = SolverBackend::umfpack;
  NewtonMethod newton_method = NewtonMethod::gmres_symmetric;
  bool exact_events = false;
  // Step-through with a root on the gap of every pair: a step ends where a contact starts or
  // ends, and the integrator restarts there (integrator.events = "contacts").
  bool contact_roots = false;
  double reference_rate = 1;       // Γ̇ (rate control) or σ̃ (stress control), case units
  double rhs_tolerance = 1e-8;     // PCG on a stale factor for the RHS solves (0: always refactor)
  double newton_tolerance = 1e-9;  // GMRES on a stale factor for the Newton solves (0: always refactor)
  double stretch_atol_scale = 1;   // absolute tolerance of stretches over that of displacements
  // Stress control: the Newton matrix includes ∂γ̇/∂y and ∂f/∂γ (a rank-two Woodbury update,
  // suspension_stress_newton.cpp); false (the default: bench/stress_jacobian.sh) freezes γ̇ at the setup's value.
  bool exact_stress_jacobian = false;
  // Exact events: passes of the sliding contacts' re-check after a switch (each re-solves the
  // force balance); a re-check still switching at the last pass is counted (unsettled_slips()).
  // 8: settled every re-check on the one state measured (tests/integrators/slip_settle_test.cpp).
  int slip_settle_passes = 8;
};

// Everything measured at one state.
struct Observation {
  double strain = 0, time = 0;
  double shear_rate = 1;  // γ̇/γ̇_ref
  StressComponents stress;
  Rheology rheology;
  ContactCounts counts;
  std::size_t particles = 0;
  double phi = 0;
};

class Suspension final : public OdeProblem {
 public:
  // `history` restores the contact law's history by pair id (restart; its size must be
  // the law's, else InputError); `time` the elapsed time in units 1/γ̇_ref (stress control:
  // where t starts; rate control: t starts at the configuration's strain).
  Suspension(const Configuration& initial, const SuspensionSettings& settings, const ContactHistory& history = {},
             double time = 0);
  // The independent variable at the initial state.
  double initial_variable() const { return initial_variable_; }
  // The strain at (t, y): t itself under rate control, the state's strain under stress control.
  double strain_of(double t, const double* y) const { return layout_.has_strain() ? y[layout_.strain()] : t; }

  // OdeRhs
  std::size_t size() const override { return layout_.size(); }
  std::string component_name(std::size_t k) const override;
  std::vector<double> state() const override { return state_; }
  void rhs(double t, const double* y, double* ydot) override;
  void absolute_tolerances(double atol, double* out) const override;
  // OdeNewtonSystem, NewtonRelinearization
  bool newton_setup(double t, const double* y, double gamma, bool jacobian_ok = false) override;
  void newton_solve(const double* b, double* z) override;
  bool newton_stale() const override { return newton_.signature() != last_signature_; }
  void newton_refresh() override;
  // DaeSystem
  std::size_t algebraic_size() const override { return 6 * particle_count(); }
  void algebraic_state(double t, const double* y, double* u) override;
  void dae_residual(double t, const double* y, const double* yp, const double* u, double* res_y,
                    double* res_u) override;
  void dae_setup(double t, const double* y, const double* u, double gamma) override;
  void dae_solve(const double* b_y, const double* b_u, double* dy, double* du) override;
  double algebraic_scale() const override;
  // RootEvents
  int root_count() const override;
  void roots(double t, const double* y, double* g) override;
  int handle_roots(double t, double* y, const int* which) override;
  bool switches_keep_layout() const override { return !settings_.exact_events; }  // contact roots: held modes only
  void contact_roots(double t, const double* y, double* g);  // step-through's (settings.contact_roots)
  // StepHooks
  bool needs_restart(double t, const double* y) const override;
  void restart(double t, const double* y) override;
  void project(double t, double* y) override;
  void hold_modes(double t, const double* y) override;
  void release_modes() override;
  double max_relative_speed() const override { return max_speed_; }
  ContactRelaxation stiffest_contact() const override;
  // LF_DEM's own predictor-corrector (suspension_lfdem.cpp).
  void lfdem_after_predictor(double t0, const double* y0, double t1, double* y1) override;
  void lfdem_after_corrector(double t0, const double* y0, double t1, const double* y1, double t, double* y) override;
  double lfdem_step_speed() const override;

  // Observables of the state y at t (one force-balance solve).
  Observation observe(double t, const double* y);
  // Absolute positions (unwrapped since the last rebuild) of state y.
  std::vector<Vec3> positions(const double* y) const;
  // The configuration at (t, y), wrapped into the box.
  Configuration configuration(double t, const double* y) const;
  // The contact history of every slot that has one, by persistent pair id (checkpoints).
  ContactHistory contact_history(const double* y) const;
  double elapsed_time(double t, const double* y) const;  // units 6πη0 a1²/F_R*
  double internal_time(double t, const double*) const { return t; }  // units 1/γ̇_ref: t itself

  const StateLayout& layout() const { return layout_; }
  const SuspensionSettings& settings() const { return settings_; }
  std::size_t particle_count() const { return radii_.size(); }
  const ForceBalance& force_balance() const { return balance_; }
  ForceBalance& force_balance() { return balance_; }
  const Eigen::VectorXd& last_velocities() const { return velocity_; }
  double last_shear_rate() const { return shear_rate_; }
  const CostBreakdown& newton_costs() const { return newton_.costs(); }
  const NewtonSystem& newton_system() const { return newton_; }  // benchmarks
  long rebuilds() const { return rebuilds_; }
  // Exact events: re-checks of the sliding contacts that were still switching at their last
  // pass (settings.slip_settle_passes), so a contact may be held against the sign of its root.
  long unsettled_slips() const { return unsettled_slips_; }
  const std::vector<ContactMode>& modes() const { return modes_; }
  // Held contact modes by pair id (exact events: every touching pair; step-through: the
  // stick/slip held over the step just taken), and their restoration after a resume.
  std::vector<std::pair<PairId, ContactMode>> modes_by_id() const;
  void set_modes(const std::vector<std::pair<PairId, ContactMode>>& modes);

 private:
  void build(double strain, const std::vector<Vec3>& positions, const ContactHistory& history);
  void evaluate(double t, const double* y);   // assemble, factor, solve: velocity_ and shear_rate_
  void linearize(double t, const double* y);  // per-slot derivatives at the last evaluation
  // Re-differentiates only the slots whose discrete state changed since the last
  // linearization; returns how many.
  std::size_t linearize_changed();
  std::uint8_t slot_state(std::size_t s) const;
  std::size_t contact_signature(bool with_sliding = true) const;
  void modes_from_geometry(double strain, const double* x, const double* histories);
  bool in_contact_for_hold(const PairGeometry& g, std::size_t s) const;  // step-through's contact test
  // Exact events: sliding contacts whose slip root is already past zero at (t, y) stick (the
  // velocities jump at every switch, so a crossing there is never located); to a fixed point.
  void settle_slip_modes(double t, const double* y);
  std::vector<double> absolute_positions(const double* y) const;  // reference + displacement, 3n
  PairGeometry slot_geometry(std::size_t s, const double* x, double strain) const;
  // The history rows of ydot for law `law`; returns the largest speed its step rule counts.
  template <class Law>
  double history_rates(const Law& law, const double* histories, const Eigen::VectorXd& u, double shear_rate,
                       double* ydot) const;
  // The law's history of every slot at state y: the state's, less the onset offsets.
  const double* law_histories(const double* y);
  // Slot s's law history at state y into `out` (H values).
  void slot_law_history(std::size_t s, const double* y, double* out) const;
  bool uses_modes() const { return settings_.exact_events || held_; }
  void require_lfdem_law() const;  // InputError unless the law is LF_DEM's (coulomb)
  SlotInputs slot_inputs(std::size_t s) const;
  // dy/dγ for velocities u (relative to U∞) at the last assembled geometry.
  void rates(const double* y, const Eigen::VectorXd& u, double shear_rate, double* ydot);
  void assemble_only(double t, const double* y);  // geometry, R and forces; no factorization
  void invalidate() { evaluated_t_ = std::numeric_limits<double>::quiet_NaN(); }
  // Stress control's exact Newton matrix M = M_0 − γ U Vᵀ (suspension_stress_newton.cpp):
  // U = [∂f/∂γ̇, ∂f/∂γ at fixed γ̇], V = [∂γ̇/∂y, e_γ]; γ̇'s gradient only along vectors.
  void couple_shear_rate(double t, const double* y);  // U at (t, y), after a new linearization there
  void refactor_shear_rate_coupling();                // Z = M_0⁻¹ U and the capacitance, for M_0 now
  void apply_shear_rate_coupling(double* z);          // z = M_0⁻¹ b in, M⁻¹ b out
  double shear_rate_derivative(const double* v);      // ∂γ̇/∂y · v at the coupling point
  struct LastEvaluation {  // what a probe evaluation must give back
    Eigen::VectorXd velocity, unit_rate_velocity;
    double shear_rate;
    std::size_t signature;
    double max_speed;
  };
  LastEvaluation keep_last_evaluation() const;
  void restore_last_evaluation(const LastEvaluation& kept);

  SuspensionSettings settings_;
  std::vector<double> radii_;
  Box box_;
  StateLayout layout_;
  std::vector<double> reference_positions_;  // 3n, wrapped at the last rebuild
  double reference_strain_ = 0;
  double initial_variable_ = 0;
  std::vector<double> state_;
  std::vector<ContactMode> modes_;
  // Step-through: each held contact's history at its onset (H per slot, zero otherwise). Its
  // springs act on the state's history minus this, so a new contact starts unstretched while
  // the state stays continuous (no restart); folded into the state at every restart.
  std::vector<double> onset_history_;
  bool has_onset_offsets_ = false;
  std::vector<double> law_histories_;  // scratch: the state's histories less the offsets
  ForceBalance balance_;
  NewtonSystem newton_;
  std::vector<PairLinearization> linearization_;
  bool linearization_valid_ = false;
  std::vector<std::uint8_t> linearized_state_;  // per slot: touching | sliding << 1 | interacting << 2
  std::size_t linearization_signature_ = 0;
  // Cache of the last evaluation.
  std::vector<double> evaluated_y_;
  double evaluated_t_ = -1e300;
  Eigen::VectorXd velocity_;
  double shear_rate_ = 1;
  double max_speed_ = 0;
  // LF_DEM's scheme: U⁻ and its shear rate (predictor), the largest contact slip of the last update.
  Eigen::VectorXd lfdem_predictor_velocity_;
  double lfdem_predictor_shear_rate_ = 1, lfdem_slip_speed_ = 0;
  std::size_t last_signature_ = 0;
  long rebuilds_ = 0;
  long unsettled_slips_ = 0;
  std::vector<double> positions_scratch_;
  // The last DAE residual point (refreshes of the DAE Newton matrix re-linearize there).
  bool held_ = false;
  bool settle_slip_ = false;  // exact events: re-check the sliding contacts at the next hold_modes
  bool dae_mode_ = false;
  double dae_t_ = 0;
  std::vector<double> dae_y_, dae_u_;
  // Stress control: U_H, the velocities per unit γ̇ of the last evaluation, and the Woodbury terms.
  Eigen::VectorXd unit_rate_velocity_;
  struct ShearRateCoupling {
    bool active = false;
    double t = 0, shear_rate = 0;
    std::vector<double> y;         // the point U and V are taken at
    std::vector<ContactMode> modes;  // the held modes γ̇ at y was evaluated with
    bool held = false;
    Eigen::MatrixXd u, z;          // n×2: U and M_0⁻¹ U
    Eigen::Matrix2d capacitance;   // (I − γ Vᵀ Z)⁻¹
  } coupling_;
};

}  // namespace oobleck
