// The integrator table: adding a method is one row here (plus its own files and tests).
#include "oobleck/integrators/registry.hpp"

#include <fmt/format.h>

#include "oobleck/integrators/backward_euler.hpp"
#include "oobleck/integrators/cvode_bdf.hpp"
#include "oobleck/integrators/fixed_step.hpp"
#include "oobleck/integrators/ida_dae.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

namespace {

// Each factory hands its integrator the parts of the problem it uses, and nothing else.
SundialsProblem sundials_parts(OdeProblem& problem) { return {problem, problem, problem}; }

std::unique_ptr<Integrator> make_bdf(const IntegratorParameters& p, OdeProblem& problem, double t0) {
  return std::make_unique<CvodeBdf>(sundials_parts(problem), problem, &problem, p, t0);
}

// The DAE methods have no root functions: exact events are refused (also by the case schema).
void refuse_root_functions(OdeProblem& problem) {
  if (problem.root_count() > 0)
    throw InputError(fmt::format("integrator.events = exact or contacts needs integrator.method = {}",
                                 integrator_names_where([](const IntegratorRow& r) { return r.exact_events; })));
}

std::unique_ptr<Integrator> make_ida(const IntegratorParameters& p, OdeProblem& problem, double t0) {
  refuse_root_functions(problem);
  return std::make_unique<IdaDae>(sundials_parts(problem), problem, p, t0);
}

std::unique_ptr<Integrator> make_backward_euler(const IntegratorParameters& p, OdeProblem& problem, double t0) {
  refuse_root_functions(problem);
  return std::make_unique<BackwardEuler>(sundials_parts(problem), problem, p, t0);
}

template <ExplicitStepper::Scheme scheme>
std::unique_ptr<Integrator> make_explicit(const IntegratorParameters& p, OdeProblem& problem, double t0) {
  if (scheme == ExplicitStepper::Scheme::predictor_corrector && p.scheme == "lfdem")
    return std::make_unique<ExplicitStepper>(problem, problem, p, t0, ExplicitStepper::Scheme::lfdem);
  return std::make_unique<ExplicitStepper>(problem, problem, p, t0, scheme);
}

// integrator.scheme picks a variant of this factory's method: the row, not its name, says so.
constexpr IntegratorRow::Factory kSchemeFactory = make_explicit<ExplicitStepper::Scheme::predictor_corrector>;
bool takes_scheme(const IntegratorRow& r) { return r.make == kSchemeFactory; }

}  // namespace

const std::vector<IntegratorRow>& integrator_table() {
  using enum StepControl;
  static const std::vector<IntegratorRow> table = {
      // name, factory, step control, exact events, DAE form, order, description
      {"bdf", make_bdf, tolerances, true, false, 5,
       "CVODE BDF on the ODE form with the exact sparse Newton solve; steps through contact events or locates them"},
      {"bdf-dae", make_ida, tolerances, false, true, 5,
       "IDA BDF on the index-1 DAE form: velocities are algebraic unknowns, one factorization per Newton setup"},
      {"euler", make_explicit<ExplicitStepper::Scheme::euler>, dt_or_disp_max, false, false, 1,
       "explicit Euler, Coulomb projection after each step"},
      {"predictor-corrector", make_explicit<ExplicitStepper::Scheme::predictor_corrector>, dt_or_disp_max, false, false,
       2, "LF_DEM's explicit predictor-corrector (Heun), Coulomb projection after each step"},
      {"backward-euler", make_backward_euler, dt, false, true, 1,
       "implicit Euler on the DAE form, each step a KINSOL Newton solve (a failed step is redone as halves)"},
  };
  return table;
}

std::string_view IntegratorRow::step_keys() const {
  switch (step_control) {
    case StepControl::tolerances:
      return "rtol, atol";
    case StepControl::dt_or_disp_max:
      return "dt or disp_max";
    case StepControl::dt:
      return "dt";
  }
  return "";
}

const IntegratorRow* find_integrator(std::string_view name) {
  for (const IntegratorRow& row : integrator_table())
    if (row.name == name) return &row;
  return nullptr;
}

const IntegratorRow& integrator_named(std::string_view name, std::string_view what) {
  if (const IntegratorRow* row = find_integrator(name)) return *row;
  throw InputError(fmt::format("{} = '{}' is not an integrator (accepted: {})", what, name,
                               integrator_names_where([](const IntegratorRow&) { return true; })));
}

std::optional<IntegratorKeyConflict> integrator_key_conflict(const IntegratorParameters& p, bool rate_control) {
  const IntegratorRow* row = find_integrator(p.method);
  if (!row) return std::nullopt;
  if (p.events != "step-through" && !row->exact_events)
    return IntegratorKeyConflict{
        "integrator.events",
        fmt::format("integrator.events = \"{}\" needs a method that locates events (accepted: {}); "
                    "integrator.method = \"{}\" steps through them",
                    p.events, integrator_names_where([](const IntegratorRow& r) { return r.exact_events; }), row->name)};
  if (p.scheme != "oobleck" && !takes_scheme(*row))
    return IntegratorKeyConflict{
        "integrator.scheme",
        fmt::format("integrator.scheme = \"{}\" is a predictor-corrector scheme (accepted with integrator.method = "
                    "\"{}\"); integrator.method = \"{}\" takes only \"oobleck\"",
                    p.scheme, integrator_names_where(takes_scheme), row->name)};
  if (row->step_control == StepControl::dt && !p.dt)
    return IntegratorKeyConflict{
        "integrator.method",
        fmt::format("integrator.method = \"{}\" needs integrator.dt (a fixed strain step)", row->name)};
  if (row->dae_form && !rate_control)
    return IntegratorKeyConflict{
        "integrator.method",
        fmt::format("integrator.method = \"{}\" integrates the DAE form, which supports rate control only "
                    "(flow.shear_rate); under stress control use one of {}",
                    row->name, integrator_names_where([](const IntegratorRow& r) { return !r.dae_form; }))};
  return std::nullopt;
}

std::vector<std::string_view> integrator_names() {
  std::vector<std::string_view> out;
  for (const IntegratorRow& row : integrator_table()) out.push_back(row.name);
  return out;
}

std::string integrator_table_text() {
  std::size_t width = 0;
  for (const IntegratorRow& row : integrator_table()) width = std::max(width, row.name.size());
  std::string out;
  for (const IntegratorRow& row : integrator_table())
    out += fmt::format("  {:<{}}  {:<10}  {:<14}  {:<21}  {:<3}  {}\n", row.name, width, row.kind(), row.step_keys(),
                       row.exact_events ? "step-through, contacts or exact" : "step-through", row.dae_form ? "DAE" : "ODE",
                       row.description);
  return out;
}

std::unique_ptr<Integrator> make_integrator(const IntegratorParameters& p, OdeProblem& problem, double t0) {
  return integrator_named(p.method).make(p, problem, t0);
}

}  // namespace oobleck
