// libFuzzer harness: the sweep grid reader (parse_grid) and its expansion into run points
// (expand_grid). The input is grid TOML text; its `base = "fuzz_base.toml"` names a small case
// this harness writes once. Bad input may only raise InputError (exit 2 with a message); anything
// else — another exception, a crash, a hang, a leak — is a bug. A grid that expands must give
// points with safe folder names whose overrides read back as a case.
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "oobleck/io/case_file.hpp"
#include "oobleck/io/output_directory.hpp"
#include "oobleck/sweep/sweep.hpp"
#include "oobleck/util/errors.hpp"

namespace {

namespace fs = std::filesystem;

// The folder of the grid file: holds the base case every seed names.
const fs::path& grid_folder() {
  static const fs::path folder = [] {
    const fs::path f = fs::temp_directory_path() / ("oobleck_grid_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(f);
    std::ofstream(f / "fuzz_base.toml") << "name = \"base\"\n[system]\nn = 8\nphi = 0.3\n[flow]\nshear_rate = 1\n"
                                           "[run]\nstrain = 0.1\n";
    return f;
  }();
  return folder;
}

// Expanding resolves the case once per point from disk: beyond this many the input is only read.
constexpr std::size_t kMostPointsExpanded = 64;

std::size_t point_count(const oobleck::Grid& g) {
  std::size_t points = std::max<std::size_t>(1, g.variants.size());
  for (const oobleck::GridAxis& a : g.axes) points *= a.values.size();
  return points;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<oobleck::RunPoint> points;
  oobleck::Grid grid;
  try {
    grid = oobleck::parse_grid(input, grid_folder() / "fuzz.toml");
    if (point_count(grid) > kMostPointsExpanded) return 0;
    points = oobleck::expand_grid(grid);
  } catch (const oobleck::InputError&) {
    return 0;
  }
  for (const oobleck::RunPoint& p : points) {
    if (oobleck::unsafe_folder_name("point", p.name)) __builtin_trap();  // a folder outside the root
    try {
      oobleck::load_case(grid.base_case, p.overrides);  // expand_grid validated it: it must read again
    } catch (const oobleck::InputError&) {
      __builtin_trap();
    }
  }
  return 0;
}
