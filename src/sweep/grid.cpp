// Grid files: parsing (toml++) and checking. Their expansion into run points: grid_expand.cpp.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "oobleck/io/case_base.hpp"
#include "oobleck/io/case_file.hpp"
#include "oobleck/io/input_file.hpp"
#include "oobleck/io/output_directory.hpp"
#include "oobleck/sweep/shell_quote.hpp"
#include "oobleck/sweep/sweep.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

namespace fs = std::filesystem;

namespace {

long line_of(const toml::source_region& r) { return static_cast<long>(r.begin.line); }

[[noreturn]] void fail(const fs::path& file, long line, const std::string& message) {
  throw InputError(file, line, message);
}

// A scalar TOML node as TOML value text (what --set reads back to the same value).
std::string value_text(const toml::node& node, const fs::path& file, const std::string& key) {
  if (const auto* v = node.as_integer()) return fmt::format("{}", v->get());
  if (const auto* v = node.as_floating_point()) return toml_value_text(v->get());
  if (const auto* v = node.as_boolean()) return v->get() ? "true" : "false";
  if (const auto* v = node.as_string()) {
    // A control character did not read back as a --set value: toml++'s error, exit 3, no file:line.
    if (const auto bad = script_text_problem(key, v->get())) fail(file, line_of(node.source()), *bad);
    return toml_quoted(v->get());
  }
  fail(file, line_of(node.source()), fmt::format("{}: expected a number, a string or a boolean", key));
}

// Walks a table, flattening nested tables into dotted keys, except tables that have one of
// `leaf_keys` (generators, conditions), which are handed over whole. Order: file order.
using Visit = std::function<void(const std::string& key, const toml::node& node, long line)>;
void walk(const toml::table& table, const std::string& prefix, const std::set<std::string>& leaf_keys,
          const Visit& visit) {
  std::vector<std::tuple<long, long, std::string, const toml::node*>> items;
  for (auto&& [k, node] : table)
    items.emplace_back(line_of(k.source()), static_cast<long>(k.source().begin.column), std::string(k.str()), &node);
  std::sort(items.begin(), items.end(), [](const auto& a, const auto& b) {
    return std::tie(std::get<0>(a), std::get<1>(a)) < std::tie(std::get<0>(b), std::get<1>(b));
  });
  for (const auto& [line, column, k, node] : items) {
    const std::string key = prefix.empty() ? k : prefix + "." + k;
    if (const auto* t = node->as_table()) {
      bool leaf = false;
      for (auto&& [sub, v] : *t) leaf = leaf || leaf_keys.count(std::string(sub.str()));
      if (!leaf) {
        walk(*t, key, leaf_keys, visit);
        continue;
      }
    }
    visit(key, *node, line);
  }
}

const toml::table& as_table(const toml::node& node, const fs::path& file, const std::string& what) {
  const auto* t = node.as_table();
  if (!t) fail(file, line_of(node.source()), fmt::format("{} must be a table", what));
  return *t;
}

double as_number(const toml::node& node, const fs::path& file, const std::string& what) {
  if (const auto* v = node.as_integer()) return static_cast<double>(v->get());
  if (const auto* v = node.as_floating_point()) return v->get();
  fail(file, line_of(node.source()), fmt::format("{} must be a number", what));
}

double round_significant(double v, int digits) {
  if (v == 0 || !std::isfinite(v)) return v;
  return std::stod(fmt::format("{:.{}g}", v, digits));
}

// Most values one generator may make: an axis of a sweep, each value a run (or more).
constexpr long kMaxAxisValues = 10000;

// [grid] values: a list, one scalar, or a generator {from, to, per_decade | count, spacing, digits}.
std::vector<std::string> axis_values(const std::string& key, const toml::node& node, const fs::path& file) {
  std::vector<std::string> out;
  const long line = line_of(node.source());
  if (const auto* a = node.as_array()) {
    for (const auto& v : *a) out.push_back(value_text(v, file, key));
  } else if (const auto* t = node.as_table()) {
    double from = 0, to = 0;
    std::optional<double> per_decade, count;
    std::string spacing = "linear";
    int digits = 3;
    for (auto&& [k, v] : *t) {
      const std::string name(k.str());
      if (name == "from") from = as_number(v, file, key + ".from");
      else if (name == "to") to = as_number(v, file, key + ".to");
      else if (name == "per_decade") per_decade = as_number(v, file, key + ".per_decade");
      else if (name == "count") count = as_number(v, file, key + ".count");
      else if (name == "digits") digits = static_cast<int>(as_number(v, file, key + ".digits"));
      else if (name == "spacing") {
        if (!v.is_string() || (*v.value<std::string>() != "log" && *v.value<std::string>() != "linear"))
          fail(file, line_of(v.source()), fmt::format("{}.spacing must be \"log\" or \"linear\"", key));
        spacing = *v.value<std::string>();
      } else {
        fail(file, line_of(k.source()),
             fmt::format("{}: unknown generator key '{}' (accepted: from, to, per_decade, count, spacing, digits)", key, name));
      }
    }
    if (!t->contains("from") || !t->contains("to"))
      fail(file, line, fmt::format("{}: a generator needs from and to", key));
    if (per_decade.has_value() == count.has_value())
      fail(file, line, fmt::format("{}: a generator needs exactly one of per_decade (log spacing) and count", key));
    if (digits < 1 || digits > 17) fail(file, line, fmt::format("{}.digits must be 1 to 17", key));
    if (per_decade) {
      if (!(from > 0 && to > 0 && *per_decade >= 1))
        fail(file, line, fmt::format("{}: per_decade needs from, to > 0 and per_decade >= 1", key));
      const double decades = std::log10(to / from);
      // Bounded before anything is allocated: count = 1e9 reserved gigabytes before failing.
      if (!(std::abs(decades) * *per_decade < kMaxAxisValues))
        fail(file, line,
             fmt::format("{}: per_decade = {} from {} to {} gives {} values (accepted: at most {} per axis)", key,
                         *per_decade, from, to, std::abs(decades) * *per_decade + 1, kMaxAxisValues));
      const long steps = std::lround(std::abs(decades) * *per_decade);
      if (std::abs(std::abs(decades) * *per_decade - static_cast<double>(steps)) > 1e-6)
        fail(file, line, fmt::format("{}: from and to must be a whole number of 1/per_decade decades apart", key));
      for (long k = 0; k <= steps; ++k)
        out.push_back(toml_value_text(round_significant(from * std::pow(10.0, decades * k / std::max(1L, steps)), digits)));
    } else {
      if (!(*count >= 1 && *count <= kMaxAxisValues) || std::abs(*count - std::round(*count)) > 1e-9)
        fail(file, line,
             fmt::format("{}.count = {} is out of range (accepted: a whole number 1 to {})", key, *count,
                         kMaxAxisValues));
      const long n = std::lround(*count);
      if (spacing == "log" && !(from > 0 && to > 0)) fail(file, line, fmt::format("{}: log spacing needs from, to > 0", key));
      for (long k = 0; k < n; ++k) {
        const double f = n == 1 ? 0.0 : static_cast<double>(k) / static_cast<double>(n - 1);
        const double v = spacing == "log" ? from * std::pow(to / from, f) : from + (to - from) * f;
        out.push_back(toml_value_text(round_significant(v, digits)));
      }
    }
  } else {
    out.push_back(value_text(node, file, key));
  }
  if (out.empty()) fail(file, line, fmt::format("{}: no values", key));
  std::set<std::string> seen;
  for (const auto& v : out)
    if (!seen.insert(v).second) fail(file, line, fmt::format("{}: the value {} is listed twice", key, v));
  return out;
}

void require_case_key(const std::string& key, const fs::path& file, long line, const std::string& what) {
  if (!is_case_key(key))
    fail(file, line, fmt::format("{}: {} is not a case key, so it would never apply (accepted: a dotted case key, "
                                 "e.g. flow.shear_rate)", what, key));
}

// A condition on an unknown key, a NaN bound or an empty window never held, and said nothing.
void check_condition_can_hold(const GridCondition& c, const fs::path& file, long line) {
  require_case_key(c.key, file, line, "a condition");
  if ((c.min && std::isnan(*c.min)) || (c.max && std::isnan(*c.max)))
    fail(file, line, fmt::format("{}: a bound is NaN, so the condition never holds (accepted: numbers)", c.key));
  if (c.min && c.max && *c.min > *c.max)
    fail(file, line, fmt::format("{}: min = {} above max = {} is an empty window (accepted: min <= max)", c.key,
                                 toml_value_text(*c.min), toml_value_text(*c.max)));
}

std::vector<GridCondition> conditions(const toml::node& node, const fs::path& file, const std::string& what) {
  std::vector<GridCondition> out;
  walk(as_table(node, file, what), "", {"min", "max", "values"}, [&](const std::string& key, const toml::node& n, long line) {
    GridCondition c;
    c.key = key;
    if (const auto* t = n.as_table()) {
      for (auto&& [k, v] : *t) {
        const std::string name(k.str());
        if (name == "min") c.min = as_number(v, file, key + ".min");
        else if (name == "max") c.max = as_number(v, file, key + ".max");
        else if (name == "values") {
          const auto* a = v.as_array();
          if (!a) fail(file, line_of(v.source()), fmt::format("{}.values must be a list", key));
          for (const auto& x : *a) c.values.push_back(value_text(x, file, key));
        } else {
          fail(file, line_of(k.source()), fmt::format("{}: unknown condition key '{}' (accepted: min, max, values)", key, name));
        }
      }
    } else if (const auto* a = n.as_array()) {
      for (const auto& x : *a) c.values.push_back(value_text(x, file, key));
    } else {
      c.values.push_back(value_text(n, file, key));
    }
    if (c.values.empty() && !c.min && !c.max) fail(file, line, fmt::format("{}: an empty condition", key));
    check_condition_can_hold(c, file, line);
    out.push_back(std::move(c));
  });
  return out;
}

std::vector<std::pair<std::string, std::string>> settings(const toml::node& node, const fs::path& file,
                                                          const std::string& what) {
  std::vector<std::pair<std::string, std::string>> out;
  walk(as_table(node, file, what), "", {}, [&](const std::string& key, const toml::node& n, long) {
    out.emplace_back(key, value_text(n, file, key));
  });
  return out;
}

// system.configuration and output.dir given in a grid file resolve against its folder.
std::string resolve_path_value(const std::string& key, const std::string& text, const fs::path& grid_file) {
  if (key != "system.configuration" && key != "output.dir") return text;
  toml::table t = toml::parse("v = " + text);
  const auto s = t["v"].value<std::string>();
  if (!s || s->empty() || fs::path(*s).is_absolute()) return text;
  return toml_quoted((fs::absolute(grid_file).parent_path() / *s).lexically_normal().string());
}

// A grid file path, relative to the grid file's folder unless absolute.
fs::path grid_relative_path(const toml::node& node, const fs::path& folder) {
  const fs::path p = *node.value<std::string>();
  return (p.is_absolute() ? p : folder / p).lexically_normal();
}

// [grid]: one axis per dotted case key, labelled by its last component until [labels] says otherwise.
void read_grid_axes(const toml::node& node, const fs::path& origin, Grid& g) {
  walk(as_table(node, origin, "[grid]"), "", {"from", "to", "per_decade", "count"},
       [&](const std::string& axis_key, const toml::node& n, long) {
         GridAxis a;
         a.key = axis_key;
         a.label = axis_key.substr(axis_key.rfind('.') + 1);
         for (const auto& v : axis_values(axis_key, n, origin)) a.values.push_back(resolve_path_value(axis_key, v, origin));
         g.axes.push_back(std::move(a));
       });
}

// [[rule]]: settings applied to the runs where every condition holds.
void read_grid_rules(const toml::node& node, const fs::path& origin, long line, Grid& g) {
  const auto* a = node.as_array();
  if (!a) fail(origin, line, "rules are written [[rule]] (an array of tables)");
  for (const auto& item : *a) {
    const toml::table& t = as_table(item, origin, "[[rule]]");
    GridRule r;
    r.line = line_of(t.source());
    for (auto&& [rk, rv] : t) {
      const std::string name(rk.str());
      if (name == "where") r.where = conditions(rv, origin, "[[rule]] where");
      else if (name == "set") {
        for (auto& [sk, sv] : settings(rv, origin, "[[rule]] set")) r.set.emplace_back(sk, resolve_path_value(sk, sv, origin));
      } else if (name != "comment") {
        fail(origin, line_of(rk.source()), fmt::format("[[rule]]: unknown key '{}' (accepted: where, set, comment)", name));
      }
    }
    if (r.set.empty()) fail(origin, r.line, "[[rule]] needs set = { \"KEY\" = VALUE, ... }");
    g.rules.push_back(std::move(r));
  }
}

// [variant.NAME]: a copy of the grid with its own settings and scale factors; the name goes into folder names.
GridVariant read_grid_variant(const toml::key& vk, const toml::node& vn, const fs::path& origin) {
  GridVariant v;
  v.name = std::string(vk.str());
  v.line = line_of(vk.source());
  if (const auto bad = unsafe_folder_name("[variant." + v.name + "] name", v.name)) fail(origin, line_of(vk.source()), *bad);
  for (auto&& [fk, fv] : as_table(vn, origin, "[variant." + v.name + "]")) {
    const std::string name(fk.str());
    if (name == "where") v.where = conditions(fv, origin, "[variant." + v.name + "] where");
    else if (name == "set") {
      for (auto& [sk, sv] : settings(fv, origin, "set")) v.set.emplace_back(sk, resolve_path_value(sk, sv, origin));
    } else if (name == "scale") {
      walk(as_table(fv, origin, "scale"), "", {}, [&](const std::string& sk, const toml::node& sn, long) {
        v.scale.emplace_back(sk, as_number(sn, origin, "scale." + sk));
      });
    } else if (name != "comment") {
      fail(origin, line_of(fk.source()),
           fmt::format("[variant.{}]: unknown key '{}' (accepted: where, set, scale, comment)", v.name, name));
    }
  }
  return v;
}

// Every [variant.NAME], in the order of the file.
void read_grid_variants(const toml::node& node, const fs::path& origin, Grid& g) {
  std::vector<std::pair<long, GridVariant>> variants;
  for (auto&& [vk, vn] : as_table(node, origin, "[variant]"))
    variants.emplace_back(line_of(vk.source()), read_grid_variant(vk, vn, origin));
  std::sort(variants.begin(), variants.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [l, v] : variants) g.variants.push_back(std::move(v));
}

// [labels]: column names for [grid] keys (read after [grid], which may come later in the file).
void apply_grid_labels(const toml::table& root, const fs::path& origin, Grid& g) {
  const auto* labels = root.get("labels");
  if (!labels) return;
  walk(as_table(*labels, origin, "[labels]"), "", {}, [&](const std::string& key, const toml::node& node, long line) {
    auto it = std::find_if(g.axes.begin(), g.axes.end(), [&](const GridAxis& a) { return a.key == key; });
    if (it == g.axes.end()) fail(origin, line, fmt::format("[labels]: {} is not a [grid] key", key));
    if (!node.is_string()) fail(origin, line, fmt::format("[labels] {}: expected a string (a folder-name label)", key));
    it->label = *node.value<std::string>();
    // The label starts every folder name of the grid (label + value): "../x" would write outside the root.
    if (const auto bad = unsafe_folder_name("[labels] " + key, it->label)) fail(origin, line, *bad);
  });
}

// [slurm]: the sbatch resources of `sweep --slurm` (keys and ranges: apply_slurm_setting).
void read_slurm_table(const toml::node& node, const fs::path& origin, Grid& g) {
  for (auto&& [k, v] : as_table(node, origin, "[slurm]")) {
    const std::string key(k.str());
    const long line = line_of(k.source());
    std::string text;
    if (const auto* s = v.as_string()) text = s->get();
    else if (const auto* i = v.as_integer()) text = fmt::format("{}", i->get());
    else text = value_text(v, origin, "[slurm] " + key);  // a float or boolean: refused with the key's range
    apply_slurm_setting(g.slurm, key, text, origin, line);
  }
}

// The runs a grid expands to, bounded before expand_grid walks them (10 000 x 10 000 values
// would resolve a case 1e8 times).
constexpr double kMaxGridPoints = 100000;

void check_grid_size(const Grid& g, const fs::path& origin) {
  double points = static_cast<double>(std::max<std::size_t>(1, g.variants.size()));
  for (const GridAxis& a : g.axes) points *= static_cast<double>(a.values.size());
  if (points > kMaxGridPoints)
    fail(origin, 0, fmt::format("[grid]: the axes{} give {:g} runs (accepted: at most {:g})",
                                g.variants.empty() ? "" : " and variants", points, kMaxGridPoints));
}

// A rule or variant that changes an axis key ran another value than sweep.csv's column showed.
void check_axes_untouched(const Grid& g, const fs::path& origin) {
  const auto refuse_axis = [&](const std::string& key, long line, const std::string& what) {
    for (const GridAxis& a : g.axes)
      if (a.key == key)
        fail(origin, line, fmt::format("{} changes {}, a [grid] axis: sweep.csv would show the grid's value, not the "
                                       "one that ran (accepted: keys that are not [grid] axes)", what, key));
  };
  for (const GridRule& r : g.rules)
    for (const auto& [k, v] : r.set) {
      require_case_key(k, origin, r.line, "[[rule]] set");
      refuse_axis(k, r.line, "[[rule]] set");
    }
  for (const GridVariant& v : g.variants) {
    for (const auto& [k, value] : v.set) refuse_axis(k, v.line, fmt::format("[variant.{}] set", v.name));
    for (const auto& [k, factor] : v.scale) refuse_axis(k, v.line, fmt::format("[variant.{}] scale", v.name));
  }
}

}  // namespace

std::string toml_value_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::string s = fmt::format("{}", v);
  return s;
}

Grid parse_grid(const std::string& toml_text, const fs::path& origin) {
  toml::table root;
  try {
    root = toml::parse(toml_text, origin.string());
  } catch (const toml::parse_error& e) {
    fail(origin, line_of(e.source()), fmt::format("TOML syntax error: {}", std::string(e.description())));
  }
  Grid g;
  g.file = fs::absolute(origin).lexically_normal();
  g.name = origin.stem().string();
  const fs::path folder = g.file.parent_path();
  bool has_grid = false;
  for (auto&& [k, node] : root) {
    const std::string key(k.str());
    const long line = line_of(k.source());
    if (key == "name") {
      if (!node.is_string()) fail(origin, line, "name must be a string");
      g.name = *node.value<std::string>();
      if (const auto bad = unsafe_folder_name("name", g.name)) fail(origin, line, *bad);  // out/<name>
    } else if (key == "base") {
      g.base_case = base_file(node.value_exact<std::string>(), origin, line, {g.file});
    } else if (key == "out") {
      if (!node.is_string()) fail(origin, line, "out must be a string (the output root)");
      g.out = grid_relative_path(node, folder);
      // The output root goes into the sbatch script of --slurm, where a newline would end a line.
      if (const auto bad = script_text_problem("out", g.out.string())) fail(origin, line, *bad);
    } else if (key == "set") {
      for (auto& [sk, sv] : settings(node, origin, "[set]")) g.set.emplace_back(sk, resolve_path_value(sk, sv, origin));
    } else if (key == "grid") {
      has_grid = true;
      read_grid_axes(node, origin, g);
    } else if (key == "labels") {
      // handled after [grid] (any order in the file)
    } else if (key == "rule") {
      read_grid_rules(node, origin, line, g);
    } else if (key == "variant") {
      read_grid_variants(node, origin, g);
    } else if (key == "slurm") {
      read_slurm_table(node, origin, g);
    } else {
      fail(origin, line,
           fmt::format("unknown key '{}' (accepted: name, base, out, [set], [grid], [labels], [[rule]], [variant.NAME], "
                       "[slurm])",
                       key));
    }
  }
  if (const auto bad = unsafe_folder_name("name", g.name))  // the default, the grid file's stem, goes into out/<name> too
    fail(origin, 0, *bad + "; name defaults to the grid file's stem");
  if (g.base_case.empty()) fail(origin, 0, "base = \"CASE.toml\" (the base case) is missing");
  if (!has_grid) fail(origin, 0, "[grid] (lists of values for dotted case keys) is missing");
  apply_grid_labels(root, origin, g);
  std::set<std::string> keys;
  for (const auto& a : g.axes)
    if (!keys.insert(a.key).second) fail(origin, 0, fmt::format("[grid]: {} is given twice", a.key));
  check_grid_size(g, origin);
  check_axes_untouched(g, origin);
  return g;
}

Grid load_grid(const fs::path& file) {
  return parse_grid(read_regular_file(file, "the grid file", kMaxCaseFileBytes), file);
}

}  // namespace oobleck
