// What the studies share on the input side: their option values (ranges, lists) and the log-log slope.
#include "oobleck/study/study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "oobleck/integrators/registry.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

namespace {

double parse_positive(const std::string& s, const std::string& option) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || !(v > 0) || !std::isfinite(v))
    throw InputError(fmt::format("{}: '{}' is not a positive number", option, s));
  return v;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  const auto b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

std::vector<double> parse_range(const std::string& text, const std::string& option, double factor) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) return parse_number_list(text, option);
  const double a = parse_positive(trim(text.substr(0, colon)), option);
  const double b = parse_positive(trim(text.substr(colon + 1)), option);
  if (b > a)
    throw InputError(
        fmt::format("{} {}: the range runs from the largest to the smallest value (a:b, a ≥ b)", option, text));
  std::vector<double> out;
  for (double v = a; v >= b * (1 - 1e-9) && out.size() < 64; v /= factor) {
    // Decades: exact powers of ten times a's mantissa, not accumulated round-off.
    out.push_back(std::stod(fmt::format("{:.12g}", v)));
  }
  return out;
}

}  // namespace

std::vector<double> parse_number_list(const std::string& text, const std::string& option) {
  std::vector<double> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');)
    if (!trim(item).empty()) out.push_back(parse_positive(trim(item), option));
  if (out.empty()) throw InputError(fmt::format("{}: no values given", option));
  return out;
}

std::vector<double> parse_decades(const std::string& text, const std::string& option) {
  return parse_range(text, option, 10.0);
}
std::vector<double> parse_halvings(const std::string& text, const std::string& option) {
  return parse_range(text, option, 2.0);
}

double log_log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t k = 0; k < std::min(x.size(), y.size()); ++k) {
    if (!(x[k] > 0 && y[k] > 0) || !std::isfinite(x[k]) || !std::isfinite(y[k])) continue;
    const double lx = std::log(x[k]), ly = std::log(y[k]);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly, ++n;
  }
  if (n < 2) return std::nan("");
  const double d = n * sxx - sx * sx;
  return d > 0 ? (n * sxy - sx * sy) / d : std::nan("");
}

std::vector<std::string> every_integrator_name() {
  std::vector<std::string> out;
  for (const IntegratorRow& row : integrator_table()) out.emplace_back(row.name);
  return out;
}

}  // namespace oobleck
