// Every case-file key as a typed, validated value (see ../shared/docs/interface.md for
// the contract). Not the parser: io/case_file.hpp reads TOML and --set overrides into it.
#pragma once

#include <filesystem>
#include <map>
#include <limits>
#include <optional>
#include <string>

#include "oobleck/integrators/integrator_parameters.hpp"
#include "oobleck/problem/flow_control.hpp"

namespace oobleck {

struct SystemParameters {
  std::filesystem::path configuration;  // HDF5 (oobleck init) or LF_DEM text (.dat); resolved
                                        // relative to the case file's folder. Empty: generate.
  int n = 0;                            // generate: particle count (≥ 2)
  double phi = 0;                       // generate: volume fraction (0, 0.64]
  double size_ratio = 1.4;              // a2/a1 ≥ 1, equal volume fractions of the species
  unsigned seed = 1;
  std::string box = "cubic";            // cubic | slab (shear plane square, depth half)
};

struct FlowParameters {
  FlowControl control = FlowControl::rate;
  double shear_rate = 0;  // Γ̇ = 6πη0 a1² γ̇ / F_R* (rate control), > 0
  double stress = 0;      // σ̃ = η_r Γ̇ (stress control), > 0
  // The reference rate all hydrodynamic units refer to: Γ̇ (rate control) or σ̃ (stress).
  double reference_rate() const { return control == FlowControl::rate ? shear_rate : stress; }
};

struct HydrodynamicsParameters {
  std::string lubrication = "tangential";  // tangential | normal | none
  double regularization = 1e-3;            // δ, (0, 0.1]
  double max_gap = 0.5;                    // lubrication range in reduced gap, (0, 5]
  double cutoff_width = 0.05;              // C² taper of every pair law over [max_gap − w, max_gap]; 0: sharp
  bool stokes_drag = true;
};

struct ContactCaseParameters {
  std::string law = "coulomb";    // a name from contacts/contact_laws.hpp's registry
  std::map<std::string, double, std::less<>> law_values;  // the given keys the law owns (e.g. kr), by name
  double kn = 1e5;                // hydrodynamic units at the reference rate, > 0
  std::optional<double> kt;       // default 0.5 kn, ≥ 0
  double mu = 1.0;                // ≥ 0
  double relaxation_time = 1e-3;  // normal dashpot, strain units at the reference rate, > 0
  double dashpot_onset = 0.0;     // overlap (reduced gap) over which lubrication hands over to the dashpot; 0: at h = 0
  std::string sliding = "cone";   // cone: a sliding stretch moves with the cone; relaxed: relaxes onto it over t_n
  double tangential_stiffness() const { return kt.value_or(0.5 * kn); }
};

struct RepulsionCaseParameters {
  double length = 0.05;  // Debye length λ_D / a1, > 0
};

// The run ends at whichever of `strain` and `time` comes first (or when jammed). Intervals are
// of the integrators' independent variable: strain under rate control, time in units 1/γ̇_ref
// = η0/σ (σ̃ × the `time` column) under stress control, where γ̇ may vanish.
// The default checkpoint interval under stress control, in time (units η0/σ): each checkpoint
// re-initializes BDF, and rate control's 0.1 taken as time came ~20x as often per strain at
// η_r ≈ 20 (+10 % steps); 10 is 0.5 strain at η_r = 20, 0.01-0.05 on the thickened branch.
inline constexpr double kStressCheckpointInterval = 10;

struct RunParameters {
  double strain = 5.0;              // total strain of the run, > 0
  double time = std::numeric_limits<double>::infinity();  // total time, units 1/γ̇_ref, > 0; inf: none
  double output_interval = 0.01;    // time-series rows, > 0
  double snapshot_interval = 0.5;   // configuration snapshots, > 0
  double checkpoint_interval = 0.1; // exact-restart checkpoints, > 0 (stress control: kStressCheckpointInterval)
  std::optional<double> checkpoint_wall;  // also a checkpoint every this many wall seconds, > 0; absent: none
  double jam_window = 20;           // stress control: time window of the jammed test, > 0
  double jam_rate = 1e-4;           // jammed: |Δγ| over the window < jam_rate × window; 0: never
};

struct OutputParameters {
  std::filesystem::path dir;  // empty: out/<case name>
};

struct CaseParameters {
  std::string name;                 // default: the case file's stem
  std::filesystem::path case_file;  // where it was read from (empty for built-in defaults)
  SystemParameters system;
  FlowParameters flow;
  HydrodynamicsParameters hydrodynamics;
  ContactCaseParameters contact;
  RepulsionCaseParameters repulsion;
  IntegratorParameters integrator;
  RunParameters run;
  OutputParameters output;
};

}  // namespace oobleck
