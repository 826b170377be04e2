// Packing benchmark: time `generate_packing` (the `oobleck init` generator) over the sizes and
// volume fractions used in production. Read the table: seconds and FIRE iterations per
// case, and the smallest surface gap achieved (a1 units, requested min_gap 0).
// Usage: packing_bench [seed]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "oobleck/geometry/packing.hpp"

int main(int argc, char** argv) {
  const unsigned seed = argc > 1 ? static_cast<unsigned>(std::strtoul(argv[1], nullptr, 10)) : 1u;
  const std::vector<std::pair<int, double>> cases = {{512, 0.56},  {512, 0.58},  {512, 0.60}, {2048, 0.56},
                                                     {2048, 0.58}, {4096, 0.56}, {4096, 0.58}};
  fmt::print("{:>6} {:>6} {:>9} {:>11} {:>11}\n", "n", "phi", "seconds", "iterations", "min_gap");
  int failures = 0;
  for (const auto& [n, phi] : cases) {
    oobleck::PackingOptions options;
    options.n = n;
    options.phi = phi;
    options.seed = seed;
    oobleck::PackingReport report;
    try {
      oobleck::generate_packing(options, &report);
      fmt::print("{:>6} {:>6.2f} {:>9.3f} {:>11} {:>11.3e}\n", n, phi, report.seconds, report.iterations,
                 report.min_gap);
    } catch (const std::exception& e) {
      ++failures;
      fmt::print("{:>6} {:>6.2f} failed: {}\n", n, phi, e.what());
    }
    std::fflush(stdout);
  }
  return failures == 0 ? 0 : 1;
}
