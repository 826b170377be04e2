// What an integrator can need from a problem, split along SUNDIALS' lines: the right-hand
// side, the Newton solve of the ODE or of the DAE form, root events and step hooks. Each
// integrator takes only the parts it uses (its header says which); the suspension
// (problem/suspension.hpp) implements them all as an OdeProblem. Integrators know nothing
// about particles; the problem knows nothing about integrators.
#pragma once

#include <algorithm>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace oobleck {

// Failure inside a callback that a smaller step may cure (singular matrix, NaN). A
// std::runtime_error, so where one escapes a step (an observer's evaluation) it is reported, not std::terminate.
struct RecoverableFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The stiffest contact: the shortest relaxation time (strain units) of a contact spring against
// the pair's resistance, and which contact and mode it is (explicit stability, diagnostics).
struct ContactRelaxation {
  double time = std::numeric_limits<double>::infinity();  // none: no contact
  std::string contact;                                     // e.g. "pair 3-7 (touching, stuck): tangential spring"
};

// The state y and y' = f(t, y): what every integrator uses (CVRhsFn).
class OdeRhs {
 public:
  virtual ~OdeRhs() = default;
  virtual std::size_t size() const = 0;
  virtual std::vector<double> state() const = 0;  // the state at the last restart point
  // y' = f(t, y). Throws RecoverableFailure or std::exception.
  virtual void rhs(double t, const double* y, double* ydot) = 0;
  // Absolute tolerance per component for a base atol (relative scaling by the problem).
  virtual void absolute_tolerances(double atol, double* out) const = 0;
  // What component k of the state is, for diagnostics ("which component limits the step").
  virtual std::string component_name(std::size_t k) const { return "y[" + std::to_string(k) + "]"; }
};

// The Newton matrix of an implicit ODE step (CVLsLinSysFn, then the linear solver's solve).
class OdeNewtonSystem {
 public:
  virtual ~OdeNewtonSystem() = default;
  // M = I − γ ∂f/∂y at (t, y): factor, then solve M z = b exactly.
  // `jacobian_ok`: the integrator judges the last Jacobian still good (only γ changed);
  // the problem may then reuse its linearization. Returns true if it re-linearized.
  virtual bool newton_setup(double t, const double* y, double gamma, bool jacobian_ok = false) = 0;
  virtual void newton_solve(const double* b, double* z) = 0;
};

// A Newton matrix (of the ODE or the DAE form) whose contact set went out of date under the
// iteration: the linear solver asks before each solve.
class NewtonRelinearization {
 public:
  virtual ~NewtonRelinearization() = default;
  // True when the residual was last evaluated with a different contact set than the setup saw.
  virtual bool newton_stale() const = 0;
  // Re-linearize at the last evaluation with the γ of the last setup (a stale Newton matrix
  // across a contact change converges to wrong answers: numerics.md).
  virtual void newton_refresh() = 0;
};

// The fully implicit (DAE) form with algebraic unknowns u (IDAResFn, KINSysFn):
// F = [y' − g(y, u); A(y) u − b(y)], and its Newton system.
class DaeSystem {
 public:
  virtual ~DaeSystem() = default;
  virtual std::size_t algebraic_size() const = 0;
  virtual void algebraic_state(double t, const double* y, double* u) = 0;  // u consistent with y
  virtual void dae_residual(double t, const double* y, const double* yp, const double* u, double* res_y,
                            double* res_u) = 0;
  // Newton system of the DAE at (t, y, u) with γ = 1/α: factor, then solve for (δy, δu).
  virtual void dae_setup(double t, const double* y, const double* u, double gamma) = 0;
  virtual void dae_solve(const double* b_y, const double* b_u, double* dy, double* du) = 0;
  // Scale of the algebraic residual rows (force units) for the KINSOL/IDA norms.
  virtual double algebraic_scale() const { return 1.0; }
};

// Exact events: root functions g(t, y) (CVRootFn), and what to do when some cross zero.
class RootEvents {
 public:
  virtual ~RootEvents() = default;
  virtual int root_count() const = 0;
  virtual void roots(double t, const double* y, double* g) = 0;
  // `which[k]` is ±1 for roots found (CVodeGetRootInfo); may modify y. Returns the number
  // of switches made (0: spurious, continue without a restart).
  virtual int handle_roots(double t, double* y, const int* which) = 0;
  // True if the switches leave the state's layout as it is: the integrator then restarts in
  // place (the held modes from this state, no rebuild) instead of re-initializing the problem.
  virtual bool switches_keep_layout() const { return false; }
};

// What happens between steps: restarts, held discrete states, projection, the step rule's query.
class StepHooks {
 public:
  virtual ~StepHooks() = default;
  // Structural restart (pair-list rebuild): the integrator stops at a step end, asks,
  // and re-initializes from the new state (whose size may differ).
  virtual bool needs_restart(double t, const double* y) const { return (void)t, (void)y, false; }
  virtual void restart(double t, const double* y) = 0;  // then OdeRhs::state() is the new state

  // Hold every discrete state (contact on/off, lubrication range) at its value at (t, y)
  // until the next call or release_modes(): an implicit step then solves a smooth system
  // and the switch happens between steps, under error control.
  virtual void hold_modes(double t, const double* y) { (void)t, (void)y; }
  virtual void release_modes() {}

  // Post-step projection for fixed-step methods (Coulomb cone, dropped stretches).
  virtual void project(double t, double* y) { (void)t, (void)y; }

  // LF_DEM's adaptive step rule: largest |U − U∞| (and sliding speed) at the last RHS.
  virtual double max_relative_speed() const { return 0.0; }

  // LF_DEM's own predictor-corrector (integrator.scheme = "lfdem", docs/numerics.md): the
  // contact update LF_DEM makes after each move. After the predictor moved (t0, y0) to
  // (t1, y1): every pair's stretch there. After the corrector moved it on to (t, y): every
  // pair's stretch at y, from y0's and the predictor's velocities. The evaluations between
  // read contact and lubrication range off the geometry (no held modes).
  virtual void lfdem_after_predictor(double t0, const double* y0, double t1, double* y1) {
    (void)t0, (void)y0, (void)t1, (void)y1;
    throw std::logic_error("this problem has no LF_DEM contact update");
  }
  virtual void lfdem_after_corrector(double t0, const double* y0, double t1, const double* y1, double t, double* y) {
    (void)t0, (void)y0, (void)t1, (void)y1, (void)t, (void)y;
    throw std::logic_error("this problem has no LF_DEM contact update");
  }
  // LF_DEM's step rule speed (per unit strain): the largest |U − U∞| at the last evaluation,
  // the largest contact slip speed of the last corrector update, and at least the shear rate.
  virtual double lfdem_step_speed() const { return std::max(max_relative_speed(), 1.0); }
  // The contact with the shortest relaxation time at the last RHS evaluation (explicit steps
  // are stable below twice it): infinite time when there is none.
  virtual ContactRelaxation stiffest_contact() const { return {}; }
};

// A problem with every part: what make_integrator takes and hands out piece by piece.
class OdeProblem : public OdeRhs,
                   public OdeNewtonSystem,
                   public NewtonRelinearization,
                   public DaeSystem,
                   public RootEvents,
                   public StepHooks {};

}  // namespace oobleck
