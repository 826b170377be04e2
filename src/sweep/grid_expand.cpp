// Grid expansion: the runs a parsed grid stands for (axes crossed, rules applied where their
// conditions hold on the resolved case, variants kept, folder names made), checked whole.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>

#include "oobleck/io/case_file.hpp"
#include "oobleck/io/output_directory.hpp"
#include "oobleck/sweep/sweep.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

namespace fs = std::filesystem;

namespace {

// --- conditions on a resolved case -----------------------------------------------------------

using Resolved = std::map<std::string, ParameterValue>;

Resolved resolve(const fs::path& base, const std::vector<std::string>& overrides) {
  Resolved r;
  for (auto& [k, v] : flatten(load_case(base, overrides))) r[k] = v;
  return r;
}

std::optional<double> number(const ParameterValue& v) {
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* l = std::get_if<long>(&v)) return static_cast<double>(*l);
  return std::nullopt;
}

ParameterValue parse_value(const std::string& text) {
  toml::table t = toml::parse("v = " + text);
  const toml::node& n = *t.get("v");
  if (const auto* v = n.as_integer()) return static_cast<long>(v->get());
  if (const auto* v = n.as_floating_point()) return v->get();
  if (const auto* v = n.as_boolean()) return v->get();
  return std::string(*n.value<std::string>());
}

bool equal_values(const ParameterValue& a, const ParameterValue& b) {
  const auto x = number(a), y = number(b);
  if (x && y) return std::abs(*x - *y) <= 1e-9 * std::max({1e-300, std::abs(*x), std::abs(*y)});
  if (x || y) return false;
  return a == b;
}

bool holds(const GridCondition& c, const Resolved& r) {
  const auto it = r.find(c.key);
  if (it == r.end()) return false;
  if (!c.values.empty()) {
    bool any = false;
    for (const auto& v : c.values) any = any || equal_values(parse_value(v), it->second);
    if (!any) return false;
  }
  if (c.min || c.max) {
    const auto x = number(it->second);
    if (!x) return false;
    if (c.min && *x < *c.min * (1 - 1e-12 * (*c.min > 0 ? 1 : -1))) return false;
    if (c.max && *x > *c.max * (1 + 1e-12 * (*c.max > 0 ? 1 : -1))) return false;
  }
  return true;
}

bool all_hold(const std::vector<GridCondition>& cs, const Resolved& r) {
  return std::all_of(cs.begin(), cs.end(), [&](const GridCondition& c) { return holds(c, r); });
}

// A value as it appears in a folder name: numbers compact (%g), strings sanitized.
std::string name_part(const std::string& text) {
  const ParameterValue v = parse_value(text);
  std::string s;
  if (const auto x = number(v)) s = fmt::format("{:g}", *x);
  else if (const auto* b = std::get_if<bool>(&v)) s = *b ? "true" : "false";
  else s = fs::path(std::get<std::string>(v)).stem().string();
  for (char& ch : s)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' || ch == '+')) ch = '-';
  return s;
}

std::string condition_keys(const std::vector<GridCondition>& where) {
  std::vector<std::string> keys;
  for (const GridCondition& c : where) keys.push_back(c.key);
  return fmt::format("{}", fmt::join(keys, ", "));
}

// A rule or variant whose `where` holds at no point did nothing, and a sweep that silently
// ignores it reports runs the user did not mean (issue 27: such rules said nothing).
void refuse_unused(const Grid& g, const std::vector<bool>& rule_applied, const std::vector<bool>& variant_kept) {
  for (std::size_t k = 0; k < g.rules.size(); ++k)
    if (!rule_applied[k])
      throw InputError(g.file, g.rules[k].line,
                       fmt::format("[[rule]] applies to no grid point: its where ({}) holds at none of them; "
                                   "fix the condition or remove the rule",
                                   condition_keys(g.rules[k].where)));
  for (std::size_t k = 0; k < g.variants.size(); ++k)
    if (!variant_kept[k])
      throw InputError(g.file, g.variants[k].line,
                       fmt::format("[variant.{}] keeps no grid point: its where ({}) holds at none of them; "
                                   "fix the condition or remove the variant",
                                   g.variants[k].name, condition_keys(g.variants[k].where)));
}

// One override per key: the last value given wins (as it would on the command line).
void keep_last_value_per_key(std::vector<std::string>& overrides) {
  std::vector<std::string> unique;
  std::set<std::string> seen;
  for (auto it = overrides.rbegin(); it != overrides.rend(); ++it)
    if (seen.insert(it->substr(0, it->find('='))).second) unique.push_back(*it);
  overrides.assign(unique.rbegin(), unique.rend());
}

}  // namespace

std::vector<RunPoint> expand_grid(const Grid& g) {
  std::vector<RunPoint> points;
  std::vector<const GridVariant*> variants;
  for (const auto& v : g.variants) variants.push_back(&v);
  if (variants.empty()) variants.push_back(nullptr);
  std::map<std::string, std::string> names;  // name → description of its first point
  std::vector<bool> rule_applied(g.rules.size(), false), variant_kept(g.variants.size(), false);
  for (const GridVariant* variant : variants) {
    std::vector<std::size_t> index(g.axes.size(), 0);
    for (bool more = true; more;) {
      RunPoint p;
      std::vector<std::string> parts;
      for (const auto& [k, v] : g.set) p.overrides.push_back(k + "=" + v);
      for (std::size_t a = 0; a < g.axes.size(); ++a) {
        const GridAxis& axis = g.axes[a];
        const std::string& value = axis.values[index[a]];
        p.overrides.push_back(axis.key + "=" + value);
        p.coordinates.emplace_back(axis.key, value);
        parts.push_back(axis.label + name_part(value));
      }
      const std::string where = fmt::format("grid point {}", fmt::join(parts, ", "));
      try {
        Resolved r = resolve(g.base_case, p.overrides);
        for (std::size_t k = 0; k < g.rules.size(); ++k)
          if (const GridRule& rule = g.rules[k]; all_hold(rule.where, r)) {
            rule_applied[k] = true;
            for (const auto& [key, v] : rule.set) p.overrides.push_back(key + "=" + v);
            r = resolve(g.base_case, p.overrides);
          }
        bool keep = true;
        if (variant) {
          keep = all_hold(variant->where, r);
          if (keep) {
            variant_kept[static_cast<std::size_t>(variant - g.variants.data())] = true;
            for (const auto& [k, v] : variant->set) p.overrides.push_back(k + "=" + v);
            if (!variant->set.empty()) r = resolve(g.base_case, p.overrides);
            std::vector<std::string> scaled;
            for (const auto& [k, factor] : variant->scale) {
              const auto it = r.find(k);
              const auto x = it == r.end() ? std::nullopt : number(it->second);
              if (!x) throw InputError(g.file, 0, fmt::format("[variant.{}] scale: {} has no numeric value to scale", variant->name, k));
              scaled.push_back(k + "=" + toml_value_text(*x * factor));
            }
            p.overrides.insert(p.overrides.end(), scaled.begin(), scaled.end());
            p.coordinates.emplace_back("variant", variant->name);
            parts.push_back(variant->name);
          }
        }
        if (keep) {
          p.name = fmt::format("{}", fmt::join(parts, "_"));
          if (p.name.empty()) p.name = "run";
          if (const auto bad = unsafe_folder_name("the grid point's folder", p.name)) throw InputError(g.file, 0, *bad);
          p.overrides.push_back("name=" + toml_quoted(p.name));
          keep_last_value_per_key(p.overrides);
          resolve(g.base_case, p.overrides);  // validates the complete point
          if (names.count(p.name))
            throw InputError(g.file, 0, fmt::format("two grid points get the folder name '{}': give [labels] or values that "
                                                    "differ in their first 6 significant digits", p.name));
          names[p.name] = where;
          points.push_back(std::move(p));
        }
      } catch (const InputError& e) {
        throw InputError(fmt::format("{}: {}: {}", g.file.string(), where, e.what()));
      }
      // Next combination: the last axis varies fastest.
      more = false;
      for (std::size_t a = g.axes.size(); a-- > 0;) {
        if (++index[a] < g.axes[a].values.size()) {
          more = true;
          break;
        }
        index[a] = 0;
      }
    }
  }
  refuse_unused(g, rule_applied, variant_kept);
  return points;
}

}  // namespace oobleck
