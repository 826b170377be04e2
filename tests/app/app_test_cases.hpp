// Tiny cases for the sweep and study tests: written into a test folder, each a few particles
// so a run takes milliseconds. Not test cases themselves.
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "oobleck/run/simulation.hpp"

namespace oobleck::testing {

// A run kept in memory and quiet: no run file, no progress line.
inline SimulationOptions in_memory() {
  SimulationOptions o;
  o.progress = false;
  o.write_file = false;
  return o;
}

struct Sphere {
  double x, y, z, radius;
};

// An LF_DEM text configuration in a cubic box of side `box`.
inline void write_lfdem_configuration(const std::filesystem::path& file, const std::vector<Sphere>& spheres, double box) {
  double volume = 0;
  int small = 0;
  for (const auto& s : spheres) {
    volume += 4.0 / 3.0 * std::numbers::pi * s.radius * s.radius * s.radius;
    small += s.radius == 1.0 ? 1 : 0;
  }
  std::ofstream out(file);
  out << "# np1 np2 vf lx ly lz vf1 vf2 disp\n";
  out << "# " << small << " " << spheres.size() - small << " " << volume / (box * box * box) << " " << box << " " << box
      << " " << box << " 0 0 0\n";
  out.precision(17);
  for (const auto& s : spheres) out << s.x << " " << s.y << " " << s.z << " " << s.radius << "\n";
}

// Fifty spheres at φ = 0.58 with soft friction (k_n 2000, k_t 1000, μ = 1), BDF at rtol 1e-4:
// contacts form, slide and break over a strain of 0.06; checkpoints every 0.02.
inline std::string dense_frictional_case(const std::string& name) {
  return "name = \"" + name + "\"\n" + R"([system]
n = 50
phi = 0.58
seed = 3
[flow]
shear_rate = 1
[contact]
kn = 2000
kt = 1000
mu = 1.0
[integrator]
method = "bdf"
rtol = 1e-4
atol = 1e-7
[run]
strain = 0.06
output_interval = 0.005
snapshot_interval = 1
checkpoint_interval = 0.02
)";
}

// Four spheres (two of each size) in an 8³ box, four pairs within lubrication range, none
// touching over a strain of 0.1: a smooth problem (no contact events). Returns the case file.
inline std::filesystem::path write_smooth_case(const std::filesystem::path& dir, const std::string& extra = "") {
  write_lfdem_configuration(dir / "smooth.dat",
                            {{2.0, 4.0, 3.0, 1.0}, {4.1, 4.0, 3.3, 1.0}, {2.8, 4.2, 5.6, 1.4}, {6.0, 2.0, 6.0, 1.4}}, 8.0);
  const std::filesystem::path file = dir / "smooth.toml";
  std::ofstream(file) << "# Four lubricated spheres, never touching: smooth (tests).\n"
                         "name = \"smooth\"\n[system]\nconfiguration = \"smooth.dat\"\n[flow]\nshear_rate = 1.0\n"
                         "[contact]\nkn = 1e4\n[integrator]\nmethod = \"bdf\"\nrtol = 1e-6\natol = 1e-9\n"
                         "rhs_tolerance = 0\n[run]\nstrain = 0.1\noutput_interval = 0.01\n"
                      << extra;
  return file;
}

// Two equal spheres on the compressional axis with Stokes drag only (no lubrication): they
// touch at once and stay in contact over a strain of 1, the overlap set by k_n.
inline std::filesystem::path write_contact_case(const std::filesystem::path& dir) {
  const double d = 2.002 / std::sqrt(2.0);
  write_lfdem_configuration(dir / "pair.dat", {{5.0, 5.0, 5.0, 1.0}, {5.0 - d, 5.0, 5.0 + d, 1.0}}, 10.0);
  const std::filesystem::path file = dir / "pair.toml";
  std::ofstream(file) << "# Two spheres pushed into contact by the flow (tests).\n"
                         "name = \"pair\"\n[system]\nconfiguration = \"pair.dat\"\n[flow]\nshear_rate = 10.0\n"
                         "[hydrodynamics]\nlubrication = \"none\"\n[contact]\nkn = 1e3\nmu = 1.0\n"
                         "[integrator]\nmethod = \"predictor-corrector\"\ndt = 1e-3\n[run]\nstrain = 1.0\n"
                         "output_interval = 0.01\n";
  return file;
}

}  // namespace oobleck::testing
