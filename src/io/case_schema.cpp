// One table of key descriptions (KeySpec) drives validation, flatten() and to_toml(), so
// the three cannot disagree on names, order, types or ranges. A new case key is one row here.
#include "case_schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <list>
#include <type_traits>

#include "oobleck/contacts/contact_laws.hpp"
#include "oobleck/integrators/registry.hpp"
#include "oobleck/io/case_file_fit.hpp"

namespace oobleck::case_schema {

namespace fs = std::filesystem;

bool Bounds::contains(double v) const {
  if (std::isnan(v)) return false;
  if (lo && (lo_open ? !(v > *lo) : !(v >= *lo))) return false;
  if (hi && (hi_open ? !(v < *hi) : !(v <= *hi))) return false;
  return true;
}

std::string Bounds::describe(bool integer) const {
  if (integer && lo && hi && !lo_open && !hi_open) return fmt::format("{} to {}", *lo, *hi);
  std::string lower = lo ? fmt::format("{} {}", lo_open ? ">" : ">=", *lo) : "";
  std::string upper = hi ? fmt::format("{} {}", hi_open ? "<" : "<=", *hi) : "";
  if (lo && hi) return lower + " and " + upper;
  return lo ? lower : hi ? upper : "any";
}

std::string KeySpec::dotted() const {
  return section.empty() ? std::string(name) : fmt::format("{}.{}", section, name);
}

namespace {

// The largest shear_rate / stress (F_R* units): the dynamics is in hydrodynamic units at this
// scale, but the reported stress eta_r x rate overflows near 1e308 (1e308 gave inf, "finished");
// above 1e12 the repulsion (1/rate) is below 1e-12 of the drag: the case is the repulsion-free one.
constexpr double kMaxFlowScale = 1e12;
// The smallest: below it the repulsion outweighs the drag by more than 1e12 and the velocities
// it drives are at round-off (shear_rate 5e-324 gave non-finite velocities, exit 3).
constexpr double kMinFlowScale = 1e-12;
// The shortest run.*_interval (strain, or time under stress control): a million events per unit.
constexpr double kMinEventInterval = 1e-6;
// The longest contact.relaxation_time (strain units at the reference rate): it is T·Γ̇ for a
// dashpot time T, so this is T = 1 (a dashpot as slow as the flow itself, no contact model
// any more) at the largest reference rate kMaxFlowScale. Far above it the dashpot ζ_n ∝ k_n t_n
// overflowed: 1e100 and 1e300 gave non-finite residuals, and backward Euler's KINSOL line
// search spun without end on them.
constexpr double kMaxRelaxationTime = kMaxFlowScale;

Bounds above(double lo) { return {lo, std::nullopt, true, false}; }
Bounds at_least(double lo) { return {lo, std::nullopt, false, false}; }
Bounds above_up_to(double lo, double hi) { return {lo, hi, true, false}; }
Bounds from_to(double lo, double hi) { return {lo, hi, false, false}; }

// Field adapters: convert between ParameterValue and the C++ field types.
void assign(double& f, const ParameterValue& v) { f = std::get<double>(v); }
void assign(std::optional<double>& f, const ParameterValue& v) { f = std::get<double>(v); }
void assign(int& f, const ParameterValue& v) { f = static_cast<int>(std::get<long>(v)); }
void assign(unsigned& f, const ParameterValue& v) { f = static_cast<unsigned>(std::get<long>(v)); }
void assign(long& f, const ParameterValue& v) { f = std::get<long>(v); }
void assign(bool& f, const ParameterValue& v) { f = std::get<bool>(v); }
void assign(std::string& f, const ParameterValue& v) { f = std::get<std::string>(v); }
void assign(fs::path& f, const ParameterValue& v) { f = std::get<std::string>(v); }

std::optional<ParameterValue> value_of(double f) { return f; }
std::optional<ParameterValue> value_of(const std::optional<double>& f) {
  return f ? std::optional<ParameterValue>(*f) : std::nullopt;
}
std::optional<ParameterValue> value_of(int f) { return static_cast<long>(f); }
std::optional<ParameterValue> value_of(unsigned f) { return static_cast<long>(f); }
std::optional<ParameterValue> value_of(long f) { return f; }
std::optional<ParameterValue> value_of(bool f) { return f; }
std::optional<ParameterValue> value_of(const std::string& f) { return ParameterValue(std::string(f)); }
std::optional<ParameterValue> value_of(const fs::path& f) { return ParameterValue(f.string()); }

// `field` is a generic lambda `[](auto& p) -> auto& { return p.section.member; }`, usable on
// const and non-const parameters alike.
template <class Field>
KeySpec key(std::string_view section, std::string_view name, Kind kind, Bounds bounds,
            std::vector<std::string_view> choices, std::string_view note, Field field) {
  using T = std::remove_cvref_t<decltype(field(std::declval<CaseParameters&>()))>;
  KeySpec s;
  s.section = section;
  s.name = name;
  s.kind = kind;
  s.bounds = bounds;
  s.choices = std::move(choices);
  s.note = note;
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>)
    s.integer_max = static_cast<long>(std::min<unsigned long>(std::numeric_limits<T>::max(), LONG_MAX));
  s.store = [field](CaseParameters& p, const ParameterValue& v) { assign(field(p), v); };
  s.fetch = [field](const CaseParameters& p) { return value_of(field(p)); };
  s.given = [](const CaseParameters&) { return true; };
  return s;
}

template <class Field>
KeySpec real(std::string_view section, std::string_view name, Bounds b, std::string_view note, Field f) {
  return key(section, name, Kind::real, b, {}, note, f);
}
template <class Field>
KeySpec integer(std::string_view section, std::string_view name, Bounds b, std::string_view note, Field f) {
  return key(section, name, Kind::integer, b, {}, note, f);
}
template <class Field>
KeySpec choice(std::string_view section, std::string_view name, std::vector<std::string_view> choices,
               std::string_view note, Field f) {
  return key(section, name, Kind::choice, {}, std::move(choices), note, f);
}

KeySpec only_if(KeySpec s, Given present) {
  Fetch fetch = s.fetch;
  s.fetch = [fetch, present](const CaseParameters& p) { return present(p) ? fetch(p) : std::nullopt; };
  s.given = present;
  return s;
}

// A key a contact law owns: stored by name, listed (flatten) only under its law.
KeySpec law_key(const ContactLawInfo& law, const LawKey& k) {
  KeySpec s;
  s.section = "contact";
  s.name = k.name;
  s.kind = Kind::real;
  s.bounds.lo_open = k.lo_open;
  s.bounds.hi_open = k.hi_open;
  if (std::isfinite(k.lo)) s.bounds.lo = k.lo;
  if (std::isfinite(k.hi)) s.bounds.hi = k.hi;
  s.note = k.note;
  const std::string name(k.name);
  const std::string_view owner = law.name;
  s.store = [name](CaseParameters& p, const ParameterValue& v) { p.contact.law_values[name] = std::get<double>(v); };
  s.fetch = [owner, k](const CaseParameters& p) -> std::optional<ParameterValue> {
    if (p.contact.law != owner) return std::nullopt;
    return law_value(p.contact.law_values, k);
  };
  s.given = [owner, name](const CaseParameters& p) {
    return p.contact.law == owner && p.contact.law_values.count(name) > 0;
  };
  return s;
}

}  // namespace

// Every case-file key in the order of interface.md; defaults live in parameters.hpp (data table).
const std::vector<KeySpec>& specs() {
  static const std::vector<KeySpec> table = [] {
    const auto rate_control = [](const CaseParameters& p) { return p.flow.control == FlowControl::rate; };
    const auto stress_control = [](const CaseParameters& p) { return p.flow.control == FlowControl::stress; };
    const auto generated = [](const CaseParameters& p) { return p.system.configuration.empty(); };
    std::vector<KeySpec> t;
    t.push_back(key(
        "", "name", Kind::text, {}, {}, "names the output folder; default: the case file's stem",
        [](auto& p) -> auto& { return p.name; }));
    t.push_back(only_if(key(
                            "system", "configuration", Kind::path, {}, {},
                            "HDF5 (oobleck init) or LF_DEM text (.dat); or generate from n, phi",
                            [](auto& p) -> auto& { return p.system.configuration; }),
                        [](const CaseParameters& p) { return !p.system.configuration.empty(); }));
    // flatten lists the configuration even when empty (generate), like every path.
    t.back().fetch = [](const CaseParameters& p) { return value_of(p.system.configuration); };
    t.push_back(only_if(
        integer(
            "system", "n", from_to(2, kMaxGeneratedParticles),
            "generate: particle count (memory: ~0.4 MB each in a run)", [](auto& p) -> auto& { return p.system.n; }),
        generated));
    t.push_back(only_if(real(
                            "system", "phi", above_up_to(0, 0.64), "generate: volume fraction",
                            [](auto& p) -> auto& { return p.system.phi; }),
                        generated));
    t.push_back(real(
        "system", "size_ratio", at_least(1), "a2/a1; equal volume fractions",
        [](auto& p) -> auto& { return p.system.size_ratio; }));
    t.push_back(integer(
        "system", "seed", from_to(0, UINT_MAX), "generate: random seed",
        [](auto& p) -> auto& { return p.system.seed; }));
    t.push_back(choice(
        "system", "box", {"cubic", "slab"}, "slab: shear plane square, depth half",
        [](auto& p) -> auto& { return p.system.box; }));
    t.push_back(
        only_if(real(
                    "flow", "shear_rate", from_to(kMinFlowScale, kMaxFlowScale), "rate control: 6 pi eta0 a1^2 gammadot / F_R*",
                    [](auto& p) -> auto& { return p.flow.shear_rate; }),
                rate_control));
    t.push_back(only_if(real(
                            "flow", "stress", from_to(kMinFlowScale, kMaxFlowScale), "stress control: eta_r times the rate",
                            [](auto& p) -> auto& { return p.flow.stress; }),
                        stress_control));
    t.push_back(choice(
        "hydrodynamics", "lubrication", {"tangential", "normal", "none"}, "",
        [](auto& p) -> auto& { return p.hydrodynamics.lubrication; }));
    t.push_back(real(
        "hydrodynamics", "regularization", above_up_to(0, 0.1), "delta",
        [](auto& p) -> auto& { return p.hydrodynamics.regularization; }));
    t.push_back(real(
        "hydrodynamics", "max_gap", above_up_to(0, 5), "lubrication range in reduced gap",
        [](auto& p) -> auto& { return p.hydrodynamics.max_gap; }));
    t.push_back(real(
        "hydrodynamics", "cutoff_width", at_least(0),
        "smooth taper of the pair range over [max_gap - width, max_gap]; 0: sharp cut-off (LF_DEM)",
        [](auto& p) -> auto& { return p.hydrodynamics.cutoff_width; }));
    t.push_back(key(
        "hydrodynamics", "stokes_drag", Kind::boolean, {}, {}, "",
        [](auto& p) -> auto& { return p.hydrodynamics.stokes_drag; }));
    std::vector<std::string_view> law_names;
    for (const ContactLawInfo& law : contact_laws()) law_names.push_back(law.name);
    t.push_back(choice(
        "contact", "law", law_names, "contacts/contact_laws.hpp; the keys below kn..sliding are every law's",
        [](auto& p) -> auto& { return p.contact.law; }));
    t.push_back(real(
        "contact", "kn", above(0), "hydrodynamic units at the reference rate",
        [](auto& p) -> auto& { return p.contact.kn; }));
    KeySpec kt = real(
        "contact", "kt", at_least(0), "absent: 0.5 kn", [](auto& p) -> auto& { return p.contact.kt; });
    kt.fetch = [](const CaseParameters& p) { return value_of(p.contact.tangential_stiffness()); };
    kt.given = [](const CaseParameters& p) { return p.contact.kt.has_value(); };
    t.push_back(kt);
    t.push_back(real(
        "contact", "mu", at_least(0), "Coulomb friction coefficient", [](auto& p) -> auto& { return p.contact.mu; }));
    t.push_back(real(
        "contact", "relaxation_time", above_up_to(0, kMaxRelaxationTime), "normal dashpot, strain units",
        [](auto& p) -> auto& { return p.contact.relaxation_time; }));
    t.push_back(real(
        "contact", "dashpot_onset", from_to(0, 0.1),
        "overlap (reduced gap) over which the squeeze passes from lubrication to the dashpot; 0: at h = 0",
        [](auto& p) -> auto& { return p.contact.dashpot_onset; }));
    t.push_back(choice(
        "contact", "sliding", {"cone", "relaxed"},
        "cone: a sliding stretch stays on the Coulomb cone (the fixed steps' limit); relaxed: it relaxes onto the "
        "cone over relaxation_time (a viscoplastic regularization, a different model: docs/model.md)",
        [](auto& p) -> auto& { return p.contact.sliding; }));
    for (const ContactLawInfo& law : contact_laws())
      for (const LawKey& k : law.keys) t.push_back(law_key(law, k));
    t.push_back(real(
        "repulsion", "length", above(0), "Debye length / a1", [](auto& p) -> auto& { return p.repulsion.length; }));
    // The integrator keys say which methods read them, from the table of integrators/registry.hpp.
    static std::list<std::string> notes;  // owns the generated notes (KeySpec holds string_views)
    const auto note = [](std::string text) -> std::string_view { return notes.emplace_back(std::move(text)); };
    const std::string adaptive = integrator_names_where([](const IntegratorRow& r) { return r.adaptive(); });
    const std::string fixed_step = integrator_names_where([](const IntegratorRow& r) { return !r.adaptive(); });
    const std::string locating = integrator_names_where([](const IntegratorRow& r) { return r.exact_events; });
    const std::string disp_max_rule =
        integrator_names_where([](const IntegratorRow& r) { return r.step_control == StepControl::dt_or_disp_max; });
    t.push_back(choice(
        "integrator", "method", integrator_names(), note("`oobleck methods` describes each"),
        [](auto& p) -> auto& { return p.integrator.method; }));
    t.push_back(real(
        "integrator", "rtol", above_up_to(1e-14, 0.1), note(adaptive),
        [](auto& p) -> auto& { return p.integrator.rtol; }));
    t.push_back(real(
        "integrator", "atol", above(0), note(adaptive + ": positions (a1)"),
        [](auto& p) -> auto& { return p.integrator.atol; }));
    t.push_back(real(
        "integrator", "stretch_atol_scale", above(0), note(adaptive + ": stretches' absolute tolerance over atol"),
        [](auto& p) -> auto& { return p.integrator.stretch_atol_scale; }));
    t.push_back(choice(
        "integrator", "events", {"step-through", "contacts", "exact"}, note("contacts, exact: " + locating),
        [](auto& p) -> auto& { return p.integrator.events; }));
    t.push_back(choice(
        "integrator", "scheme", {"oobleck", "lfdem"},
        "predictor-corrector: oobleck's (modes held over the step, stretch rates in the ODE) or LF_DEM's own "
        "(contact update and Coulomb projection after predictor and corrector, its step rule, no stability cap)",
        [](auto& p) -> auto& { return p.integrator.scheme; }));
    t.push_back(choice(
        "integrator", "stress_jacobian", {"exact", "frozen-rate"},
        "bdf under stress control: the Newton matrix with the shear rate's dependence on the state (exact) or "
        "with the shear rate frozen at each setup (frozen-rate); docs/numerics.md has the measurement",
        [](auto& p) -> auto& { return p.integrator.stress_jacobian; }));
    KeySpec dt = real(
        "integrator", "dt", above(0), note(fixed_step + ": strain step; absent: disp_max rule"),
        [](auto& p) -> auto& { return p.integrator.dt; });
    dt.given = [](const CaseParameters& p) { return p.integrator.dt.has_value(); };
    t.push_back(dt);
    t.push_back(real(
        "integrator", "disp_max", above(0), note(disp_max_rule + ": dt = disp_max / max speed when dt is absent"),
        [](auto& p) -> auto& { return p.integrator.disp_max; }));
    t.push_back(real(
        "integrator", "skin", above(0), "pair-list skin, a1 units",
        [](auto& p) -> auto& { return p.integrator.skin; }));
    t.push_back(choice(
        "integrator", "linear_solver", {"cholmod", "klu"}, "resistance-matrix solves",
        [](auto& p) -> auto& { return p.integrator.linear_solver; }));
    t.push_back(choice(
        "integrator", "newton_solver", {"umfpack", "klu", "gmres"},
        "Newton matrix: direct factorization, or GMRES on a CHOLMOD factor of its symmetric part",
        [](auto& p) -> auto& { return p.integrator.newton_solver; }));
    t.push_back(real(
        "integrator", "rhs_tolerance", at_least(0),
        "PCG relative residual on the last factor of R; 0: refactor at every evaluation",
        [](auto& p) -> auto& { return p.integrator.rhs_tolerance; }));
    t.push_back(real(
        "integrator", "newton_tolerance", at_least(0),
        "GMRES relative residual on the Newton matrix with a stale factor; 0: factor at every setup",
        [](auto& p) -> auto& { return p.integrator.newton_tolerance; }));
    t.push_back(integer(
        "integrator", "max_order", from_to(1, 5), note(adaptive),
        [](auto& p) -> auto& { return p.integrator.max_order; }));
    t.push_back(integer(
        "integrator", "max_newton_iterations", from_to(1, 20), note(adaptive + ": Newton iterations per step attempt"),
        [](auto& p) -> auto& { return p.integrator.max_newton_iterations; }));
    t.push_back(integer(
        "integrator", "slip_passes", from_to(1, 100),
        "events = exact: passes of the sliding contacts' re-check after a switch (each re-solves the force "
        "balance); one still switching at its last pass is counted (stats unsettled_slips, flag unsettled)",
        [](auto& p) -> auto& { return p.integrator.slip_passes; }));
    t.push_back(integer(
        "integrator", "max_steps", above(0), "per run segment",
        [](auto& p) -> auto& { return p.integrator.max_steps; }));
    t.push_back(real(
        "integrator", "min_step", above(0), "stall floor: mean step over 200 steps, times max(1, |strain|)",
        [](auto& p) -> auto& { return p.integrator.min_step; }));
    t.push_back(real(
        "integrator", "stall_seconds", above(0), "stall window of wall time (every method): see stall_strain",
        [](auto& p) -> auto& { return p.integrator.stall_seconds; }));
    t.push_back(real(
        "integrator", "stall_strain", above(0),
        "stall: less strain than this, times max(1, |strain|), per stall_seconds",
        [](auto& p) -> auto& { return p.integrator.stall_strain; }));
    t.push_back(key(
        "integrator", "stability_cap", Kind::boolean, {}, {},
        note(disp_max_rule + ": cap the disp_max step by the stiffest contact, stop on a growing oscillation; "
             "false: LF_DEM's plain stepping"),
        [](auto& p) -> auto& { return p.integrator.stability_cap; }));
    t.push_back(real(
        "run", "strain", above(0), "total strain (the first of strain and time reached ends the run)",
        [](auto& p) -> auto& { return p.run.strain; }));
    t.push_back(only_if(
        real("run", "time", above(0),
             "total time in units 1/rate (stress control: eta0/sigma, sigma~ x the time column); absent: none",
             [](auto& p) -> auto& { return p.run.time; }),
        [](const CaseParameters& p) { return std::isfinite(p.run.time); }));
    const std::string interval = " between {} (strain; stress control: time in units eta0/sigma)";
    // >= 1e-6: 1e-310 (and 1e-12) were accepted and failed as a solver stall or CVODE's "tstop
    // behind t" (exit 3); the loop places events to 1e-9 x max(interval, 1e-6), steps below min_step stall.
    const Bounds event_interval = at_least(kMinEventInterval);
    t.push_back(real(
        "run", "output_interval", event_interval, note(fmt::format(fmt::runtime(interval), "time-series rows")),
        [](auto& p) -> auto& { return p.run.output_interval; }));
    t.push_back(real(
        "run", "snapshot_interval", event_interval, note(fmt::format(fmt::runtime(interval), "configuration snapshots")),
        [](auto& p) -> auto& { return p.run.snapshot_interval; }));
    t.push_back(real(
        "run", "checkpoint_interval", event_interval, note(fmt::format(fmt::runtime(interval), "exact-restart checkpoints") +
                                                      "; default 0.1, under stress control 10"),
        [](auto& p) -> auto& { return p.run.checkpoint_interval; }));
    KeySpec checkpoint_wall = real(
        // >= 1 s: each checkpoint rewrites run.h5 (1e-9 was accepted, and checkpointed at strain 0 forever).
        "run", "checkpoint_wall", at_least(1),
        "wall seconds between extra checkpoints at the step reached (counted from the end of the last one's write, "
        "and at least one step apart); absent: none",
        [](auto& p) -> auto& { return p.run.checkpoint_wall; });
    checkpoint_wall.given = [](const CaseParameters& p) { return p.run.checkpoint_wall.has_value(); };
    t.push_back(checkpoint_wall);
    t.push_back(real(
        "run", "jam_window", above(0), "stress control: the time window (units eta0/sigma) of the jammed test",
        [](auto& p) -> auto& { return p.run.jam_window; }));
    t.push_back(real(
        "run", "jam_rate", at_least(0),
        "stress control: jammed when |strain change| over jam_window < jam_rate x jam_window; 0: never",
        [](auto& p) -> auto& { return p.run.jam_rate; }));
    KeySpec dir = key(
        "output", "dir", Kind::path, {}, {}, "absent: out/<name>", [](auto& p) -> auto& { return p.output.dir; });
    dir.given = [](const CaseParameters& p) { return !p.output.dir.empty(); };
    t.push_back(dir);
    return t;
  }();
  return table;
}

const KeySpec* find_spec(std::string_view section, std::string_view name) {
  for (const KeySpec& s : specs())
    if (s.section == section && s.name == name) return &s;
  return nullptr;
}

std::vector<std::string_view> sections() {
  std::vector<std::string_view> out;
  for (const KeySpec& s : specs())
    if (!s.section.empty() && std::find(out.begin(), out.end(), s.section) == out.end()) out.push_back(s.section);
  return out;
}

bool is_section(std::string_view name) {
  const auto all = sections();
  return std::find(all.begin(), all.end(), name) != all.end();
}

std::vector<std::string_view> keys_of(std::string_view section) {
  std::vector<std::string_view> out;
  for (const KeySpec& s : specs())
    if (s.section == section) out.push_back(s.name);
  return out;
}

std::string join(const std::vector<std::string_view>& items, std::string_view separator, std::string_view before,
                 std::string_view after) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i)
    out += fmt::format("{}{}{}{}", i ? separator : "", before, items[i], after);
  return out;
}

std::string number_text(double v) { return fmt::format("{}", v); }

// A TOML basic string with the escapes TOML requires.
std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"')
      out += "\\\"";
    else if (c == '\\')
      out += "\\\\";
    else if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += "\\t";
    else if (u < 0x20 || u == 0x7f)
      out += fmt::format("\\u{:04X}", u);
    else
      out += c;
  }
  return out + "\"";
}

namespace {

// A TOML float: the shortest text that reads back exactly, with a '.' when fmt gives none.
std::string toml_float(double v) {
  std::string s = number_text(v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

std::string toml_value(const ParameterValue& v) {
  struct {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(long i) const { return std::to_string(i); }
    std::string operator()(double d) const { return toml_float(d); }
    std::string operator()(const std::string& s) const { return toml_string(s); }
  } render;
  return std::visit(render, v);
}

}  // namespace oobleck::case_schema
