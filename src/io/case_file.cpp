// The case-file reader: TOML text and --set overrides → the given keys with where each was
// given → values checked against the KeySpec table (case_schema.cpp) → cross-key rules.
#include "oobleck/io/case_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <list>
#include <map>
#include <sstream>

#include "case_schema.hpp"
#include "oobleck/contacts/contact_laws.hpp"
#include "oobleck/integrators/registry.hpp"
#include "oobleck/io/case_base.hpp"
#include "oobleck/io/case_file_fit.hpp"
#include "oobleck/io/input_file.hpp"
#include "oobleck/io/output_directory.hpp"
#include "oobleck/util/errors.hpp"
#include "oobleck/util/utf8.hpp"

namespace oobleck {
namespace {

namespace fs = std::filesystem;
using namespace case_schema;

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

// Resolves a relative path against the folder of the file that gives it (a base's own values
// against the base's folder), or the working directory (--set values, as shell users expect).
fs::path resolve(const fs::path& p, const Where& where, const fs::path& case_folder) {
  if (p.empty() || p.is_absolute()) return p.lexically_normal();
  if (where.from_override()) return (fs::current_path() / p).lexically_normal();
  return ((where.file.empty() ? case_folder : fs::absolute(where.file).parent_path()) / p).lexically_normal();
}

// The keys a case gives, by dotted name, each with where it was given (a file line or a --set).
struct GivenKeys {
  fs::path origin;
  std::list<toml::table> files;            // own the nodes of the file and of its bases
  std::list<toml::table> override_values;  // owns the overrides' nodes (stable addresses)
  std::map<std::string, Entry> entries;
  std::map<std::string, Where> section_where;

  bool has(const std::string& k) const { return entries.count(k) > 0; }
  const Where& where_of(const std::string& k) const { return entries.at(k).where; }
  Where section_or_file(const std::string& section) const {
    const auto it = section_where.find(section);
    return it != section_where.end() ? it->second : in_file(origin, 0);
  }
};

void read_keys_of(std::string_view toml_text, const fs::path& origin, GivenKeys& given, std::vector<fs::path>& chain);

// `base = "FILE"`: the base's keys (and its bases', checked for cycles) first, each where it
// was given; the keys of this file then replace them (and their alternatives, as --set does).
void read_base_keys(const toml::table& file, const fs::path& origin, GivenKeys& given, std::vector<fs::path>& chain) {
  const toml::node* node = file.get("base");
  if (!node) return;
  const fs::path base =
      base_file(node->value_exact<std::string>(), origin, line_of(file.find("base")->first.source()), chain);
  read_keys_of(read_regular_file(base, "a base case file", kMaxCaseFileBytes), base, given, chain);
}

// Parses one file of a base chain and records every key it gives; unknown ones are reported
// earliest line first.
void read_keys_of(std::string_view toml_text, const fs::path& origin, GivenKeys& given, std::vector<fs::path>& chain) {
  toml::table& file = given.files.emplace_back();
  try {
    file = toml::parse(toml_text, origin.string());
  } catch (const toml::parse_error& e) {
    fail(in_file(origin, line_of(e.source())),
         fmt::format("TOML syntax error at column {}: {}", e.source().begin.column, one_line(e.description())));
  }
  const bool is_base = !chain.empty();  // its name and output.dir name its own run: not inherited
  chain.push_back(origin.empty() ? origin : fs::absolute(origin).lexically_normal());
  read_base_keys(file, origin, given, chain);
  chain.pop_back();
  const auto give = [&](const std::string& dotted, const toml::node& node, const Where& where) {
    if (is_base && (dotted == "name" || dotted == "output.dir")) return;
    for (const std::string& other : alternatives_of(dotted)) {  // a base's alternative gives way; this file's stays
      const auto it = given.entries.find(other);
      if (it != given.entries.end() && it->second.where.file != origin) given.entries.erase(it);
    }
    given.entries[dotted] = {&node, where};
  };
  std::vector<InputError> problems;
  for (auto&& [name, node] : file) {
    const std::string key(name.str());
    const Where where = in_file(origin, line_of(name.source()));
    if (key == "base") continue;
    if (find_spec("", key)) {
      give(key, node, where);
    } else if (is_section(key)) {
      const toml::table* table = node.as_table();
      if (!table) {
        problems.push_back(error_at(where, fmt::format("{}{} has the wrong type: expected a section [{}], got {}", key,
                                                       shown(node), key, type_name(node))));
        continue;
      }
      given.section_where[key] = in_file(origin, line_of(table->source()) > 0 ? line_of(table->source()) : where.line);
      for (auto&& [sub_name, sub_node] : *table) {
        const Where sub_where = in_file(origin, line_of(sub_name.source()));
        if (find_spec(key, sub_name.str()))
          give(key + "." + std::string(sub_name.str()), sub_node, sub_where);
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
}

// Parses the case file (and its bases) and records every key it gives.
void read_file_keys(std::string_view toml_text, GivenKeys& given) {
  std::vector<fs::path> chain;
  read_keys_of(toml_text, given.origin, given, chain);
}

// A --set of the other control key than the case file's would switch rate and stress control
// silently: --set changes the control's value only; a case with `base =` switches it.
void refuse_control_switch(const std::string& dotted, const Where& where, const GivenKeys& given) {
  if (dotted != "flow.shear_rate" && dotted != "flow.stress") return;
  const std::string other = dotted == "flow.stress" ? "flow.shear_rate" : "flow.stress";
  if (!given.has(other) || given.where_of(other).from_override()) return;
  const Where& file = given.where_of(other);
  const std::string value = trim(std::string_view(where.override_text).substr(where.override_text.find('=') + 1));
  fail(where,
       fmt::format("the case gives {} ({}:{}: {} control); --set changes the value of the case's control "
                   "but does not switch it: a case file with base = {} and [flow] {} = {} runs it under {} control",
                   other, file.file.string(), file.line, other == "flow.stress" ? "stress" : "rate",
                   toml_string(file.file.filename().string()), dotted.substr(5), value,
                   dotted == "flow.stress" ? "stress" : "rate"));
}

// One --set KEY=VALUE: replaces the file's value of KEY (and of its alternatives, see alternatives_of).
void apply_override(const std::string& text, GivenKeys& given) {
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
  refuse_control_switch(dotted, where, given);
  given.override_values.push_back(std::move(parsed));
  for (const std::string& other : alternatives_of(dotted)) {
    const auto it = given.entries.find(other);
    if (it != given.entries.end() && !it->second.where.from_override()) given.entries.erase(it);
  }
  given.entries[dotted] = {given.override_values.back().get("v"), where};
}

// Each given value, checked against its KeySpec, stored over the defaults of parameters.hpp.
CaseParameters stored_values(const GivenKeys& given) {
  CaseParameters p;
  if (!given.origin.empty()) p.case_file = fs::absolute(given.origin).lexically_normal();
  p.name = given.origin.stem().empty() ? "case" : given.origin.stem().string();
  for (const KeySpec& s : specs()) {
    const auto it = given.entries.find(s.dotted());
    if (it != given.entries.end()) s.store(p, read(s, it->second));
  }
  return p;
}

// [flow] gives exactly one of shear_rate and stress: that one sets the control.
FlowControl flow_control(const GivenKeys& given) {
  if (given.has("flow.shear_rate") && given.has("flow.stress"))
    fail(given.where_of("flow.stress"),
         "[flow] takes exactly one of shear_rate (rate control) and stress (stress control), not both");
  if (!given.has("flow.shear_rate") && !given.has("flow.stress"))
    fail(given.section_or_file("flow"), "[flow] needs one of shear_rate (rate control) or stress (stress control)");
  return given.has("flow.stress") ? FlowControl::stress : FlowControl::rate;
}

// [system] gives either a configuration file or both n and phi (generate).
void check_configuration_source(const GivenKeys& given) {
  const bool has_configuration = given.has("system.configuration");
  if (has_configuration && (given.has("system.n") || given.has("system.phi")))
    fail(given.where_of(given.has("system.n") ? "system.n" : "system.phi"),
         "[system] takes either configuration or n and phi (generate), not both");
  if (!has_configuration) {
    if (given.has("system.n") != given.has("system.phi"))
      fail(given.where_of(given.has("system.n") ? "system.n" : "system.phi"),
           "[system] needs both n and phi to generate a configuration (or configuration = \"FILE\")");
    if (!given.has("system.n"))
      fail(given.section_or_file("system"), "[system] needs either configuration = \"FILE\" or both n and phi");
  }
}

// The configuration file, resolved (see resolve); it must exist and be a file.
void resolve_configuration(const GivenKeys& given, const fs::path& case_folder, CaseParameters& p) {
  const Where& where = given.where_of("system.configuration");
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
  // run.h5 stores the resolved path in its case text (TOML: UTF-8 only); restart could not read it back.
  if (!valid_utf8(p.system.configuration.string()))
    fail(where, fmt::format("system.configuration resolves to {}, which is not UTF-8 text: run.h5 keeps its case as "
                            "TOML text, which cannot hold it (accepted: a path of UTF-8 text)",
                            utf8_escaped(p.system.configuration.string())));
}

// A law's own key under another law is a mistake (it would be silently ignored).
void check_law_keys(const GivenKeys& given, const CaseParameters& p) {
  const ContactLawInfo& law = contact_law_info(p.contact.law);
  for (const auto& entry : p.contact.law_values) {  // not a structured binding: clang 14 cannot capture one
    const std::string& name = entry.first;
    const bool owned = std::any_of(law.keys.begin(), law.keys.end(), [&](const LawKey& k) { return k.name == name; });
    if (!owned) {
      std::vector<std::string_view> owners;
      for (const ContactLawInfo& other : contact_laws())
        for (const LawKey& k : other.keys)
          if (k.name == name) owners.push_back(other.name);
      fail(given.where_of("contact." + name),
           fmt::format("contact.{} belongs to contact.law = {}, not {}", name, join(owners, " or "), p.contact.law));
    }
  }
}

}  // namespace

fs::path base_file(const std::optional<std::string>& value, const fs::path& file, long line,
                   const std::vector<fs::path>& chain) {
  if (!value) throw InputError(file, line, "base must be a string (the base case file)");
  const fs::path written = *value;
  const fs::path folder = file.empty() ? fs::current_path() : fs::absolute(file).parent_path();
  const fs::path base = (written.is_absolute() ? written : folder / written).lexically_normal();
  std::error_code ec;
  if (!fs::exists(base, ec)) throw InputError(file, line, fmt::format("base = {}: no such file", base.string()));
  // A FIFO, a device or a huge file: refused here, at the line that names it, before it is opened.
  if (const auto problem = unreadable_file_problem(base, "a base case file", kMaxCaseFileBytes))
    throw InputError(file, line, fmt::format("base = {}: {}", base.string(), *problem));
  if (chain.size() > kMaxBaseDepth)  // the cycle test below is then at most kMaxBaseDepth comparisons
    throw InputError(file, line,
                     fmt::format("base = {}: the chain of bases is deeper than {} files (accepted: a case file and "
                                 "at most {} bases below it)",
                                 toml_string(written.string()), kMaxBaseDepth, kMaxBaseDepth));
  for (const fs::path& f : chain)
    if (!f.empty() && fs::equivalent(f, base, ec)) {
      std::string cycle;
      for (const fs::path& g : chain) cycle += g.filename().string() + " -> ";
      throw InputError(file, line,
                       fmt::format("base = {}: a cycle of bases ({}{})", toml_string(written.string()), cycle,
                                   base.filename().string()));
    }
  return base;
}

// A generated bidisperse case needs one large sphere: n_large = round(n / (1 + size_ratio^3))
// (geometry/packing.hpp) was 0 for size_ratio 3 at n = 12, and the case ran monodisperse.
void check_large_species_present(const GivenKeys& given, const CaseParameters& p) {
  if (given.has("system.configuration") || p.system.size_ratio == 1) return;
  const double cube = p.system.size_ratio * p.system.size_ratio * p.system.size_ratio;
  if (std::lround(p.system.n / (1 + cube)) > 0) return;
  const double smallest = std::ceil((1 + cube) / 2);
  const std::string more = smallest <= kMaxGeneratedParticles
                               ? fmt::format("system.n >= {} at this size_ratio", number_text(smallest))
                               : fmt::format("no system.n up to {} at this size_ratio", kMaxGeneratedParticles);
  fail(given.where_of(given.has("system.size_ratio") ? "system.size_ratio" : "system.n"),
       fmt::format("system.size_ratio = {} with system.n = {} generates no large sphere (round(n / (1 + size_ratio^3)) "
                   "= 0): the case would be monodisperse (accepted: {}, or size_ratio = 1)",
                   number_text(p.system.size_ratio), p.system.n, more));
}

// The pair laws taper over [max_gap - cutoff_width, max_gap]: a width beyond max_gap would taper
// below contact (measured: eta_r 13.8 -> 2.25 with cutoff_width 1 > max_gap 0.5).
void check_taper_within_range(const GivenKeys& given, const CaseParameters& p) {
  const HydrodynamicsParameters& h = p.hydrodynamics;
  if (h.cutoff_width <= h.max_gap) return;
  const std::string key =
      given.has("hydrodynamics.cutoff_width") ? "hydrodynamics.cutoff_width" : "hydrodynamics.max_gap";
  fail(given.has(key) ? given.where_of(key) : given.section_or_file("hydrodynamics"),
       fmt::format("hydrodynamics.cutoff_width = {} exceeds hydrodynamics.max_gap = {}: the taper of the pair range "
                   "would reach below contact (accepted: cutoff_width <= max_gap)",
                   number_text(h.cutoff_width), number_text(h.max_gap)));
}

CaseParameters parse_case(std::string_view toml_text, const fs::path& origin,
                          const std::vector<std::string>& overrides) {
  GivenKeys given;
  given.origin = origin;
  read_file_keys(toml_text, given);
  for (const std::string& text : overrides) apply_override(text, given);

  const fs::path case_folder = origin.empty() ? fs::current_path() : fs::absolute(origin).parent_path();
  CaseParameters p = stored_values(given);
  p.flow.control = flow_control(given);
  if (p.flow.control == FlowControl::stress && !given.has("run.checkpoint_interval"))
    p.run.checkpoint_interval = kStressCheckpointInterval;
  check_configuration_source(given);
  check_large_species_present(given, p);
  if (given.has("system.configuration")) resolve_configuration(given, case_folder, p);
  check_law_keys(given, p);
  check_taper_within_range(given, p);
  if (const auto conflict = integrator_key_conflict(p.integrator, p.flow.control == FlowControl::rate))
    fail(given.has(conflict->key) ? given.where_of(conflict->key) : given.section_or_file("integrator"),
         conflict->message);
  if (given.has("output.dir")) p.output.dir = resolve(p.output.dir, given.where_of("output.dir"), case_folder);
  if (auto bad = unsafe_folder_name("name", p.name))
    fail(given.has("name") ? given.where_of("name") : in_file(origin, 0), *bad);
  return p;
}

std::string toml_quoted(std::string_view s) { return toml_string(s); }

std::string path_override(std::string_view dotted, const fs::path& path, std::string_view what) {
  if (!valid_utf8(path.string()))
    throw InputError(fmt::format("{} {} is not UTF-8 text: run.h5 keeps its case as TOML text, which cannot hold "
                                 "it, and restart could not read the run back (accepted: a path of UTF-8 text)",
                                 what, utf8_escaped(path.string())));
  return fmt::format("{}={}", dotted, toml_string(path.string()));
}

CaseParameters load_case(const fs::path& file, const std::vector<std::string>& overrides) {
  return parse_case(read_regular_file(file, "the case file", kMaxCaseFileBytes), file, overrides);
}

}  // namespace oobleck
