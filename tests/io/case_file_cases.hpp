// What the case-file tests share (private to tests/io/case_file*_test.cpp): a minimal case,
// the interface.md example, and the one-line error message of a parse. Not tests themselves.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "oobleck/integrators/registry.hpp"
#include "oobleck/io/case_file.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck::case_file_testing {

namespace fs = std::filesystem;

inline const char* kMinimal = R"(# minimal generated case
[system]
n = 16
phi = 0.3
[flow]
shear_rate = 0.1
)";

inline fs::path write_file(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
  return path;
}

// The message of the InputError `f` throws ("" and a test failure if it throws none).
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
    return message;
  }
  ADD_FAILURE() << "no InputError thrown";
  return "";
}

inline std::string parse_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return error_of([&] { parse_case(text, "case.toml", overrides); });
}

// kMinimal with `line` appended in section `section` (appended as the last lines).
inline std::string minimal_with(const std::string& section, const std::string& line) {
  return std::string(kMinimal) + "[" + section + "]\n" + line + "\n";
}
constexpr int kAppendedLine = 8;  // the line number of `line` in minimal_with

// The rows of the integrator table, as the accepted values of integrator.method list them.
inline std::string every_method() {
  return integrator_names_where([](const IntegratorRow&) { return true; });
}

inline const ParameterValue* find(const std::vector<std::pair<std::string, ParameterValue>>& flat,
                                  const std::string& k) {
  for (const auto& [name, value] : flat)
    if (name == k) return &value;
  return nullptr;
}

// The example of interface.md; `configuration` and n/phi are alternatives there, so the
// test picks one with `system_lines`.
inline std::string interface_example(const std::string& system_lines) {
  return R"(name = "phi056_rate0.1"            # optional; names the output folder
[system]
)" + system_lines +
         R"(size_ratio = 1.4                    # a2/a1; equal volume fractions
seed = 1
box = "cubic"                       # cubic | slab (PRL n=2048: shear plane square, depth half)
[flow]
shear_rate = 0.1                    # rate control
# stress = 1.0                      # stress control, instead
[hydrodynamics]
lubrication = "tangential"          # tangential | normal | none
regularization = 1e-3               # delta
max_gap = 0.5                       # lubrication range in reduced gap
stokes_drag = true
[contact]
kn = 1e5                            # hydrodynamic units, PRL scaling
kt = 5e4                            # default 0.5 kn
mu = 1.0                            # Coulomb friction coefficient
relaxation_time = 1e-3              # normal dashpot relaxation time, strain units
[repulsion]
length = 0.05                       # Debye length / a1
[integrator]
method = "bdf"                      # bdf | euler | predictor-corrector | backward-euler
rtol = 1e-5                         # bdf
atol = 1e-8                         # bdf (positions; stretches scale with it)
events = "exact"                    # exact | step-through   (bdf)
dt = 1e-4                           # fixed-step methods: fixed strain step, or
disp_max = 1e-3                     # LF_DEM-style adaptive rule when dt is absent
skin = 0.5                          # pair-list skin, a1 units
[run]
strain = 5.0
output_interval = 0.01              # strain between time-series rows
snapshot_interval = 0.5             # strain between configuration snapshots
checkpoint_interval = 0.1
)";
}

}  // namespace oobleck::case_file_testing
