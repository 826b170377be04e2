// One table of key descriptions (KeySpec) drives validation, flatten() and to_toml(), so
// the three cannot disagree on names, order, types or ranges.
#include "oobleck/io/case_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <list>
#include <map>
#include <optional>
#include <sstream>
#include <type_traits>

#include "oobleck/contacts/contact_laws.hpp"
#include "oobleck/integrators/registry.hpp"
#include "oobleck/io/output_directory.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {
namespace {

namespace fs = std::filesystem;

enum class Kind { boolean, integer, real, text, path, choice };

// An interval of accepted numbers; unset ends are unbounded.
struct Bounds {
  std::optional<double> lo, hi;
  bool lo_open = false, hi_open = false;

  bool contains(double v) const {
    if (std::isnan(v)) return false;
    if (lo && (lo_open ? !(v > *lo) : !(v >= *lo))) return false;
    if (hi && (hi_open ? !(v < *hi) : !(v <= *hi))) return false;
    return true;
  }
  std::string describe(bool integer) const {
    if (integer && lo && hi && !lo_open && !hi_open) return fmt::format("{} to {}", *lo, *hi);
    std::string lower = lo ? fmt::format("{} {}", lo_open ? ">" : ">=", *lo) : "";
    std::string upper = hi ? fmt::format("{} {}", hi_open ? "<" : "<=", *hi) : "";
    if (lo && hi) return lower + " and " + upper;
    return lo ? lower : hi ? upper : "any";
  }
};

Bounds above(double lo) { return {lo, std::nullopt, true, false}; }
Bounds at_least(double lo) { return {lo, std::nullopt, false, false}; }
Bounds above_up_to(double lo, double hi) { return {lo, hi, true, false}; }
Bounds from_to(double lo, double hi) { return {lo, hi, false, false}; }

using Store = std::function<void(CaseParameters&, const ParameterValue&)>;
using Fetch = std::function<std::optional<ParameterValue>(const CaseParameters&)>;
using Given = std::function<bool(const CaseParameters&)>;

struct KeySpec {
  std::string_view section;  // "" for top-level keys
  std::string_view name;
  Kind kind = Kind::real;
  Bounds bounds;
  std::vector<std::string_view> choices;
  std::string_view note;        // the comment to_toml writes beside the key
  long integer_max = LONG_MAX;  // what the C++ field can hold
  Store store;
  Fetch fetch;  // nullopt: the key has no value (flatten skips it)
  Given given;  // false: absent from the case (to_toml writes it as a comment)

  std::string dotted() const { return section.empty() ? std::string(name) : fmt::format("{}.{}", section, name); }
};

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
            "system", "n", at_least(2), "generate: particle count", [](auto& p) -> auto& { return p.system.n; }),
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
    t.push_back(only_if(real(
                            "flow", "shear_rate", above(0), "rate control: 6 pi eta0 a1^2 gammadot / F_R*",
                            [](auto& p) -> auto& { return p.flow.shear_rate; }),
                        rate_control));
    t.push_back(only_if(real(
                            "flow", "stress", above(0), "stress control: eta_r times the rate",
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
        "contact", "law", law_names, "contacts/contact_laws.hpp; the keys below kn..dashpot_onset are every law's",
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
        "contact", "relaxation_time", above(0), "normal dashpot, strain units",
        [](auto& p) -> auto& { return p.contact.relaxation_time; }));
    t.push_back(real(
        "contact", "dashpot_onset", from_to(0, 0.1),
        "overlap (reduced gap) over which the squeeze passes from lubrication to the dashpot; 0: at h = 0",
        [](auto& p) -> auto& { return p.contact.dashpot_onset; }));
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
        "integrator", "events", {"step-through", "exact"}, note("exact: " + locating),
        [](auto& p) -> auto& { return p.integrator.events; }));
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
        "integrator", "max_steps", above(0), "per run segment",
        [](auto& p) -> auto& { return p.integrator.max_steps; }));
    t.push_back(real(
        "integrator", "min_step", above(0), "stall floor: mean step over 200 steps, times max(1, |strain|)",
        [](auto& p) -> auto& { return p.integrator.min_step; }));
    t.push_back(real(
        "run", "strain", above(0), "total strain", [](auto& p) -> auto& { return p.run.strain; }));
    t.push_back(real(
        "run", "output_interval", above(0), "strain between time-series rows",
        [](auto& p) -> auto& { return p.run.output_interval; }));
    t.push_back(real(
        "run", "snapshot_interval", above(0), "strain between configuration snapshots",
        [](auto& p) -> auto& { return p.run.snapshot_interval; }));
    t.push_back(real(
        "run", "checkpoint_interval", above(0), "strain between exact-restart checkpoints",
        [](auto& p) -> auto& { return p.run.checkpoint_interval; }));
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

std::string join(const std::vector<std::string_view>& items, std::string_view separator, std::string_view before = "",
                 std::string_view after = "") {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i)
    out += fmt::format("{}{}{}{}", i ? separator : "", before, items[i], after);
  return out;
}

// Optimal-string-alignment distance: edits plus adjacent transpositions ("nmae" → "name": 1).
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1])});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// "; did you mean X?" for a close misspelling, else "".
std::string suggestion(std::string_view wrong, const std::vector<std::string_view>& candidates,
                       std::string_view before = "", std::string_view after = "") {
  std::string_view best;
  std::size_t best_distance = (wrong.size() < 5 ? 1 : 2) + 1;  // accept 1 edit in short words, 2 in longer
  for (std::string_view c : candidates) {
    const std::size_t d = edit_distance(wrong, c);
    if (d < best_distance) best = c, best_distance = d;
  }
  return best.empty() ? "" : fmt::format("; did you mean {}{}{}?", before, best, after);
}

std::string accepted_sections() { return join(sections(), ", ", "[", "]"); }

// Where a value came from: a line of the case file, or a --set override.
struct Where {
  fs::path file;
  long line = 0;
  std::string override_text;  // non-empty: from "--set override_text"
  bool from_override() const { return !override_text.empty(); }
};
Where in_file(const fs::path& file, long line) { return Where{file, line, {}}; }
Where in_override(const std::string& text) { return Where{{}, 0, text}; }

InputError error_at(const Where& where, const std::string& message) {
  if (where.from_override()) return InputError("--set " + where.override_text + ": " + message);
  return InputError(where.file, where.line, message);
}

[[noreturn]] void fail(const Where& where, const std::string& message) { throw error_at(where, message); }

struct Entry {
  const toml::node* node = nullptr;
  Where where;
};

std::string one_line(std::string_view text) {
  std::string out(text);
  std::replace(out.begin(), out.end(), '\n', ' ');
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

// A TOML float: the shortest text that reads back exactly, with a '.' when fmt gives none.
std::string toml_float(double v) {
  std::string s = number_text(v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string toml_value(const ParameterValue& v) {
  struct {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(long i) const { return std::to_string(i); }
    std::string operator()(double d) const { return toml_float(d); }
    std::string operator()(const std::string& s) const { return toml_string(s); }
  } render;
  return std::visit(render, v);
}

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "nothing";
  }
}

// The value as written, for messages ("" for tables and arrays).
std::string shown(const toml::node& node) {
  if (auto* s = node.as_string()) return " = " + toml_string(s->get());
  if (auto* i = node.as_integer()) return " = " + std::to_string(i->get());
  if (auto* f = node.as_floating_point()) return " = " + number_text(f->get());
  if (auto* b = node.as_boolean()) return b->get() ? " = true" : " = false";
  if (node.is_value()) {
    std::ostringstream os;
    node.visit([&os](auto&& v) { os << v; });
    return " = " + os.str();
  }
  return "";
}

std::string expected_type(const KeySpec& s) {
  switch (s.kind) {
    case Kind::boolean:
      return "a boolean (true or false)";
    case Kind::integer:
      return "an integer";
    case Kind::real:
      return "a float (integers accepted)";
    case Kind::text:
      return "a string";
    case Kind::path:
      return "a string (a file path)";
    case Kind::choice:
      return fmt::format("a string, one of {}", join(s.choices, ", "));
  }
  return "";
}

// Type, range and enumeration checks of one value.
ParameterValue read(const KeySpec& s, const Entry& e) {
  const toml::node& node = *e.node;
  const auto wrong_type = [&] {
    return error_at(e.where, fmt::format("{}{} has the wrong type: expected {}, got {}", s.dotted(), shown(node),
                                         expected_type(s), type_name(node)));
  };
  const auto out_of_range = [&](const std::string& value, const std::string& extra) {
    return error_at(e.where, fmt::format("{} = {} is out of range (accepted: {}{})", s.dotted(), value,
                                         s.bounds.describe(s.kind == Kind::integer), extra));
  };
  switch (s.kind) {
    case Kind::boolean:
      if (auto* b = node.as_boolean()) return b->get();
      throw wrong_type();
    case Kind::integer: {
      auto* i = node.as_integer();
      if (!i) throw wrong_type();
      const long v = static_cast<long>(i->get());
      if (!s.bounds.contains(static_cast<double>(v))) throw out_of_range(std::to_string(v), "");
      if (v > s.integer_max) throw out_of_range(std::to_string(v), fmt::format(", at most {}", s.integer_max));
      return v;
    }
    case Kind::real: {
      double v = 0;
      if (auto* f = node.as_floating_point())
        v = f->get();
      else if (auto* i = node.as_integer())
        v = static_cast<double>(i->get());
      else
        throw wrong_type();
      if (!std::isfinite(v) || !s.bounds.contains(v)) throw out_of_range(number_text(v), "");
      return v;
    }
    case Kind::text:
    case Kind::path:
    case Kind::choice: {
      auto* str = node.as_string();
      if (!str) throw wrong_type();
      const std::string& v = str->get();
      if (s.kind == Kind::choice && std::find(s.choices.begin(), s.choices.end(), v) == s.choices.end())
        fail(e.where,
             fmt::format("{} = {} is not accepted (accepted: {})", s.dotted(), toml_string(v), join(s.choices, ", ")));
      if (s.kind != Kind::path && v.empty()) fail(e.where, fmt::format("{} is empty", s.dotted()));
      return v;
    }
  }
  throw wrong_type();
}

long line_of(const toml::source_region& r) { return static_cast<long>(r.begin.line); }

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return "";
  return std::string(s.substr(first, s.find_last_not_of(" \t") - first + 1));
}

std::string unknown_key_message(std::string_view section, std::string_view name) {
  if (section.empty()) {
    std::vector<std::string_view> candidates = keys_of("");
    for (std::string_view sec : sections()) candidates.push_back(sec);
    return fmt::format("unknown top-level key {}{} (accepted at top level: {} and the sections {})", name,
                       suggestion(name, candidates), join(keys_of(""), ", "), accepted_sections());
  }
  // A top-level key written after a [section] header lands in that section: say so.
  const std::string misplaced =
      find_spec("", name) ? fmt::format("; top-level keys such as {} go before the first [section]", name) : "";
  return fmt::format("unknown key {}.{}{}{} (accepted in [{}]: {})", section, name, suggestion(name, keys_of(section)),
                     misplaced, section, join(keys_of(section), ", "));
}

std::string unknown_section_message(std::string_view name) {
  return fmt::format("unknown section [{}]{} (accepted sections: {})", name, suggestion(name, sections(), "[", "]"),
                     accepted_sections());
}

// Keys of which a case gives one alternative: an override of one replaces the file's others.
std::vector<std::string> alternatives_of(const std::string& dotted) {
  if (dotted == "flow.shear_rate") return {"flow.stress"};
  if (dotted == "flow.stress") return {"flow.shear_rate"};
  if (dotted == "system.configuration") return {"system.n", "system.phi"};
  if (dotted == "system.n" || dotted == "system.phi") return {"system.configuration"};
  return {};
}

// Well-formed UTF-8 (no overlong forms, surrogates or code points above U+10FFFF), as TOML requires.
bool valid_utf8(std::string_view s) {
  std::size_t k = 0;
  while (k < s.size()) {
    const auto c = static_cast<unsigned char>(s[k]);
    const int extra = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xE ? 2 : (c >> 3) == 0x1E ? 3 : -1;
    if (extra < 0 || k + extra >= s.size() + (extra == 0 ? 1 : 0)) return false;
    unsigned long code = extra == 0 ? c : c & (0x3F >> extra);
    for (int e = 1; e <= extra; ++e) {
      const auto t = static_cast<unsigned char>(s[k + e]);
      if ((t >> 6) != 0x2) return false;
      code = (code << 6) | (t & 0x3F);
    }
    static constexpr unsigned long smallest[] = {0, 0x80, 0x800, 0x10000};
    if (code < smallest[extra] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return false;
    k += static_cast<std::size_t>(extra) + 1;
  }
  return true;
}

// Resolves a relative path against the case file's folder (file values) or the working
// directory (--set values, as shell users expect).
fs::path resolve(const fs::path& p, const Where& where, const fs::path& case_folder) {
  if (p.empty() || p.is_absolute()) return p.lexically_normal();
  return ((where.from_override() ? fs::current_path() : case_folder) / p).lexically_normal();
}

}  // namespace

CaseParameters parse_case(std::string_view toml_text, const fs::path& origin,
                          const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(toml_text, origin.string());
  } catch (const toml::parse_error& e) {
    fail(in_file(origin, line_of(e.source())),
         fmt::format("TOML syntax error at column {}: {}", e.source().begin.column, one_line(e.description())));
  }

  // Every given key, by dotted name; unknown ones are reported earliest line first.
  std::map<std::string, Entry> entries;
  std::map<std::string, Where> section_where;
  std::vector<InputError> problems;
  for (auto&& [name, node] : root) {
    const std::string key(name.str());
    const Where where = in_file(origin, line_of(name.source()));
    if (find_spec("", key)) {
      entries[key] = {&node, where};
    } else if (is_section(key)) {
      const toml::table* table = node.as_table();
      if (!table) {
        problems.push_back(error_at(where, fmt::format("{}{} has the wrong type: expected a section [{}], got {}", key,
                                                       shown(node), key, type_name(node))));
        continue;
      }
      section_where[key] = in_file(origin, line_of(table->source()) > 0 ? line_of(table->source()) : where.line);
      for (auto&& [sub_name, sub_node] : *table) {
        const Where sub_where = in_file(origin, line_of(sub_name.source()));
        if (find_spec(key, sub_name.str()))
          entries[key + "." + std::string(sub_name.str())] = {&sub_node, sub_where};
        else
          problems.push_back(error_at(sub_where, unknown_key_message(key, sub_name.str())));
      }
    } else {
      problems.push_back(
          error_at(where, node.is_table() ? unknown_section_message(key) : unknown_key_message("", key)));
    }
  }
  if (!problems.empty())
    throw *std::min_element(problems.begin(), problems.end(),
                            [](const InputError& a, const InputError& b) { return a.line() < b.line(); });

  std::list<toml::table> override_values;  // owns the overrides' nodes (stable addresses)
  for (const std::string& text : overrides) {
    const Where where = in_override(text);
    const auto equals = text.find('=');
    const std::string dotted = trim(std::string_view(text).substr(0, equals));
    if (equals == std::string::npos || dotted.empty())
      fail(where, "expected KEY=VALUE with a dotted case-file key, e.g. --set flow.shear_rate=0.1");
    const auto dot = dotted.find('.');
    const std::string section = dot == std::string::npos ? "" : dotted.substr(0, dot);
    const std::string name = dot == std::string::npos ? dotted : dotted.substr(dot + 1);
    if (section.empty() && is_section(name))
      fail(where, fmt::format("[{}] is a section; --set takes one of its keys ({})", name,
                              join(keys_of(name), ", ", name + ".")));
    if (!section.empty() && !is_section(section)) fail(where, unknown_section_message(section));
    const KeySpec* spec = find_spec(section, name);
    if (!spec) fail(where, unknown_key_message(section, name));

    // TOML value syntax first (0.1, true, "euler"), else the bare text (euler, conf.dat).
    const std::string value = trim(std::string_view(text).substr(equals + 1));
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + value, "--set " + text);
    } catch (const toml::parse_error&) {
      parsed = toml::table{};
    }
    const bool wants_string = spec->kind == Kind::text || spec->kind == Kind::path || spec->kind == Kind::choice;
    if (parsed.size() != 1 || !parsed.contains("v") || (wants_string && !parsed["v"].is_string())) {
      // Bare text must be what a TOML file can hold, or to_toml's case (run.h5, restart) would not read back.
      if (!valid_utf8(value)) fail(where, "the value is not valid UTF-8 text");
      parsed = toml::table{};
      parsed.insert("v", value);
    }
    override_values.push_back(std::move(parsed));
    for (const std::string& other : alternatives_of(dotted)) {
      const auto it = entries.find(other);
      if (it != entries.end() && !it->second.where.from_override()) entries.erase(it);
    }
    entries[dotted] = {override_values.back().get("v"), where};
  }

  CaseParameters p;
  const fs::path case_folder = origin.empty() ? fs::current_path() : fs::absolute(origin).parent_path();
  if (!origin.empty()) p.case_file = fs::absolute(origin).lexically_normal();
  p.name = origin.stem().empty() ? "case" : origin.stem().string();
  for (const KeySpec& s : specs()) {
    const auto it = entries.find(s.dotted());
    if (it != entries.end()) s.store(p, read(s, it->second));
  }

  const auto given = [&](const std::string& k) { return entries.count(k) > 0; };
  const auto where_of = [&](const std::string& k) { return entries.at(k).where; };
  const auto section_or_file = [&](const std::string& section) {
    const auto it = section_where.find(section);
    return it != section_where.end() ? it->second : in_file(origin, 0);
  };

  if (given("flow.shear_rate") && given("flow.stress"))
    fail(where_of("flow.stress"),
         "[flow] takes exactly one of shear_rate (rate control) and stress (stress control), not both");
  if (!given("flow.shear_rate") && !given("flow.stress"))
    fail(section_or_file("flow"), "[flow] needs one of shear_rate (rate control) or stress (stress control)");
  p.flow.control = given("flow.stress") ? FlowControl::stress : FlowControl::rate;

  const bool has_configuration = given("system.configuration");
  if (has_configuration && (given("system.n") || given("system.phi")))
    fail(where_of(given("system.n") ? "system.n" : "system.phi"),
         "[system] takes either configuration or n and phi (generate), not both");
  if (!has_configuration) {
    if (given("system.n") != given("system.phi"))
      fail(where_of(given("system.n") ? "system.n" : "system.phi"),
           "[system] needs both n and phi to generate a configuration (or configuration = \"FILE\")");
    if (!given("system.n"))
      fail(section_or_file("system"), "[system] needs either configuration = \"FILE\" or both n and phi");
  }

  if (has_configuration) {
    const Where& where = where_of("system.configuration");
    if (p.system.configuration.empty()) fail(where, "system.configuration is empty");
    const fs::path written = p.system.configuration;
    p.system.configuration = resolve(written, where, case_folder);
    std::error_code ec;
    if (!fs::exists(p.system.configuration, ec))
      fail(where, fmt::format("system.configuration = {}: no such file {}", toml_string(written.string()),
                              p.system.configuration.string()));
    if (fs::is_directory(p.system.configuration, ec))
      fail(where, fmt::format("system.configuration = {}: {} is a folder, not a file", toml_string(written.string()),
                              p.system.configuration.string()));
  }
  // A law's own key under another law is a mistake (it would be silently ignored).
  const ContactLawInfo& law = contact_law_info(p.contact.law);
  for (const auto& entry : p.contact.law_values) {  // not a structured binding: clang 14 cannot capture one
    const std::string& name = entry.first;
    const bool owned = std::any_of(law.keys.begin(), law.keys.end(), [&](const LawKey& k) { return k.name == name; });
    if (!owned) {
      std::vector<std::string_view> owners;
      for (const ContactLawInfo& other : contact_laws())
        for (const LawKey& k : other.keys)
          if (k.name == name) owners.push_back(other.name);
      fail(where_of("contact." + name), fmt::format("contact.{} belongs to contact.law = {}, not {}", name,
                                                    join(owners, " or "), p.contact.law));
    }
  }
  if (const auto conflict = integrator_key_conflict(p.integrator, p.flow.control == FlowControl::rate))
    fail(given(conflict->key) ? where_of(conflict->key) : section_or_file("integrator"), conflict->message);
  if (given("output.dir")) p.output.dir = resolve(p.output.dir, where_of("output.dir"), case_folder);
  if (auto bad = unsafe_folder_name("name", p.name)) fail(given("name") ? where_of("name") : in_file(origin, 0), *bad);
  return p;
}

CaseParameters load_case(const fs::path& file, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (fs::is_directory(file, ec)) throw InputError(file, 0, "is a folder, not a case file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, 0, fmt::format("cannot open the case file ({})", std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_case(text.str(), file, overrides);
}

std::vector<std::pair<std::string, ParameterValue>> flatten(const CaseParameters& parameters) {
  std::vector<std::pair<std::string, ParameterValue>> out;
  for (const KeySpec& s : specs())
    if (auto v = s.fetch(parameters)) out.emplace_back(s.dotted(), std::move(*v));
  return out;
}

std::string to_toml(const CaseParameters& parameters) {
  std::string out = "# A resolved oobleck case: every key with its value; commented keys are absent.\n";
  if (!parameters.case_file.empty()) out += fmt::format("# Resolved from {}\n", parameters.case_file.string());
  std::string_view section = "";
  for (const KeySpec& s : specs()) {
    if (s.section != section) {
      section = s.section;
      out += fmt::format("\n[{}]\n", section);
    }
    std::string comment(s.note);
    const std::string accepted = s.kind == Kind::choice ? join(s.choices, " | ")
                                 : (s.kind == Kind::real || s.kind == Kind::integer)
                                     ? s.bounds.describe(s.kind == Kind::integer)
                                     : "";
    if (!accepted.empty()) comment = comment.empty() ? accepted : comment + "; " + accepted;
    const std::optional<ParameterValue> value = s.fetch(parameters);
    // An absent key becomes a comment, showing its resolved value when it has one (kt).
    const bool shows_value =
        value && !(std::holds_alternative<std::string>(*value) && std::get<std::string>(*value).empty());
    std::string line = shows_value ? fmt::format("{} = {}", s.name, toml_value(*value)) : fmt::format("{} =", s.name);
    if (!s.given(parameters) || !value) line = "# " + line;
    if (!comment.empty()) line = fmt::format("{:<40} # {}", line, comment);
    out += line + "\n";
  }
  return out;
}

}  // namespace oobleck
