// The one table of output quantities: name, units, description, how each is computed from an
// observed state, and where it is reported (run.h5 time series, the --json objects of run,
// evaluate and info, sweep.csv's steady means, analysis/'s averages). Not a writer: the run
// record, the summaries and the sweep read this table.
//
// Adding a quantity: one row of kOutputQuantities (docs/architecture.md, "Adding an output
// quantity"). Names in code go through QuantityName, so a misspelt literal does not compile.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "oobleck/integrators/integrator_stats.hpp"
#include "oobleck/problem/suspension.hpp"
#include "oobleck/stress/contact_network.hpp"

namespace oobleck {

// What one time-series row is computed from.
struct QuantitySample {
  const Observation& observation;
  double reference_rate;            // Γ̇ (rate control) or σ̃ (stress control) of the case
  const ContactClusters& clusters;  // of the touching pairs at the observation
  const IntegratorStats& stats;     // counters so far (zero for `oobleck evaluate`)
  double step_size = std::nan("");  // the integrator's last step (none for `oobleck evaluate`)
};

// How far a quantity is reported. Each level includes the ones before it.
enum class QuantityReport {
  series,      // the time series of run.h5 only (bookkeeping: strain, time, steps, ...)
  observable,  // also averaged over the steady part by analysis/ (run_row)
  summary,     // also in the --json objects (last row, mean over the last half) and sweep.csv
};

struct OutputQuantity {
  std::string_view name;         // /timeseries dataset, sweep.csv column, --json key
  std::string_view units;        // written as the dataset's `units` attribute
  std::string_view description;  // the dataset's `description` attribute; the analysis legends
  double (*value)(const QuantitySample&);
  QuantityReport report = QuantityReport::series;
  std::string_view json_key = {};  // dotted path in the --json objects when not the name

  constexpr bool reported_in(QuantityReport r) const { return report >= r; }
  constexpr std::string_view summary_key() const { return json_key.empty() ? name : json_key; }
};

namespace quantity_detail {
inline double per_particle(int count, const QuantitySample& s) {
  return 2.0 * count / static_cast<double>(s.observation.particles);  // each contact has two ends
}
inline double case_shear_rate(const QuantitySample& s) { return s.observation.shear_rate * s.reference_rate; }
}  // namespace quantity_detail

// The order is that of sweep.csv's columns and analysis/'s tables.
// clang-format off
inline constexpr OutputQuantity kOutputQuantities[] = {
    {"strain", "1", "accumulated shear strain γ",
     [](const QuantitySample& s) { return s.observation.strain; }},
    {"time", "6 pi eta0 a1^2/F_R*", "elapsed time",
     [](const QuantitySample& s) { return s.observation.time; }},
    {"viscosity", "eta0", "relative viscosity η_r (total, incl. solvent 1 and Einstein 5φ/2)",
     [](const QuantitySample& s) { return s.observation.rheology.viscosity; }, QuantityReport::summary},
    {"viscosity_solvent", "eta0", "η_r part: solvent (1)",
     [](const QuantitySample& s) { return s.observation.rheology.solvent; }, QuantityReport::summary,
     "viscosity_components.solvent"},
    {"viscosity_einstein", "eta0", "η_r part: Einstein one-body 5φ/2",
     [](const QuantitySample& s) { return s.observation.rheology.einstein; }, QuantityReport::summary,
     "viscosity_components.einstein"},
    {"viscosity_hydro", "eta0", "η_r part: hydrodynamic (lubrication)",
     [](const QuantitySample& s) { return s.observation.rheology.hydro; }, QuantityReport::summary,
     "viscosity_components.hydro"},
    {"viscosity_contact", "eta0", "η_r part: contact springs",
     [](const QuantitySample& s) { return s.observation.rheology.contact; }, QuantityReport::summary,
     "viscosity_components.contact"},
    {"viscosity_dashpot", "eta0", "η_r part: contact dashpots",
     [](const QuantitySample& s) { return s.observation.rheology.dashpot; }, QuantityReport::summary,
     "viscosity_components.dashpot"},
    {"viscosity_repulsion", "eta0", "η_r part: electrostatic repulsion",
     [](const QuantitySample& s) { return s.observation.rheology.repulsion; }, QuantityReport::summary,
     "viscosity_components.repulsion"},
    {"shear_rate", "F_R*/(6 pi eta0 a1^2)", "shear rate Γ̇ = 6πη0 a1² γ̇/F_R*",
     [](const QuantitySample& s) { return quantity_detail::case_shear_rate(s); }, QuantityReport::summary},
    {"stress", "F_R*/(6 pi a1^2)", "shear stress σ̃ = η_r Γ̇",
     [](const QuantitySample& s) { return s.observation.rheology.viscosity * quantity_detail::case_shear_rate(s); },
     QuantityReport::summary},
    {"N1", "eta0 gammadot", "first normal stress difference σxx − σzz",
     [](const QuantitySample& s) { return s.observation.rheology.n1; }, QuantityReport::summary},
    {"N2", "eta0 gammadot", "second normal stress difference σzz − σyy",
     [](const QuantitySample& s) { return s.observation.rheology.n2; }, QuantityReport::summary},
    {"pressure", "eta0 gammadot", "particle pressure Π = −tr(σ_particle)/3",
     [](const QuantitySample& s) { return s.observation.rheology.pressure; }, QuantityReport::summary},
    {"contacts_per_particle", "1", "contacts per particle",
     [](const QuantitySample& s) { return quantity_detail::per_particle(s.observation.counts.contacts, s); },
     QuantityReport::summary},
    {"frictional_contacts_per_particle", "1", "frictional contacts (|F_t| > 0) per particle",
     [](const QuantitySample& s) { return quantity_detail::per_particle(s.observation.counts.frictional, s); },
     QuantityReport::summary},
    {"sliding_contacts_per_particle", "1", "sliding contacts (|F_t| = μ F_n) per particle",
     [](const QuantitySample& s) { return quantity_detail::per_particle(s.observation.counts.sliding, s); },
     QuantityReport::summary},
    {"max_overlap", "mean radius", "largest overlap −h/ā over touching pairs",
     [](const QuantitySample& s) { return s.observation.counts.max_overlap; }, QuantityReport::summary},
    {"min_gap", "mean radius", "smallest gap h/ā over interacting pairs",
     [](const QuantitySample& s) { return s.observation.counts.min_gap; }, QuantityReport::summary},
    {"largest_cluster", "particles", "particles in the largest contact cluster",
     [](const QuantitySample& s) { return static_cast<double>(s.clusters.largest); }, QuantityReport::summary},
    {"percolation_x", "0/1", "largest cluster spans the box along x (flow)",
     [](const QuantitySample& s) { return s.clusters.percolates[0] ? 1.0 : 0.0; }, QuantityReport::observable},
    {"percolation_y", "0/1", "largest cluster spans the box along y (vorticity)",
     [](const QuantitySample& s) { return s.clusters.percolates[1] ? 1.0 : 0.0; }, QuantityReport::observable},
    {"percolation_z", "0/1", "largest cluster spans the box along z (gradient)",
     [](const QuantitySample& s) { return s.clusters.percolates[2] ? 1.0 : 0.0; }, QuantityReport::observable},
    {"stress_eigenvalue_1", "|trace|", "total stress, smallest eigenvalue",
     [](const QuantitySample& s) { return s.observation.rheology.total_eigenvalues[0]; }, QuantityReport::observable},
    {"stress_eigenvalue_2", "|trace|", "total stress, middle eigenvalue",
     [](const QuantitySample& s) { return s.observation.rheology.total_eigenvalues[1]; }, QuantityReport::observable},
    {"stress_eigenvalue_3", "|trace|", "total stress, largest eigenvalue",
     [](const QuantitySample& s) { return s.observation.rheology.total_eigenvalues[2]; }, QuantityReport::observable},
    {"contact_stress_eigenvalue_1", "|trace|", "contact stress, smallest eigenvalue",
     [](const QuantitySample& s) { return s.observation.rheology.contact_eigenvalues[0]; }, QuantityReport::observable},
    {"contact_stress_eigenvalue_2", "|trace|", "contact stress, middle eigenvalue",
     [](const QuantitySample& s) { return s.observation.rheology.contact_eigenvalues[1]; }, QuantityReport::observable},
    {"contact_stress_eigenvalue_3", "|trace|", "contact stress, largest eigenvalue",
     [](const QuantitySample& s) { return s.observation.rheology.contact_eigenvalues[2]; }, QuantityReport::observable},
    {"step_size", "strain", "the integrator's last step",
     [](const QuantitySample& s) { return s.step_size; }},
    {"steps", "1", "integrator steps so far",
     [](const QuantitySample& s) { return static_cast<double>(s.stats.steps); }},
    {"rhs_evals", "1", "right-hand-side evaluations so far",
     [](const QuantitySample& s) { return static_cast<double>(s.stats.rhs_evals); }},
    {"wall_seconds", "s", "wall-clock time so far",
     [](const QuantitySample& s) { return s.stats.wall_seconds; }},
};
// clang-format on

constexpr const OutputQuantity* find_quantity(std::string_view name) {
  for (const OutputQuantity& q : kOutputQuantities)
    if (q.name == name) return &q;
  return nullptr;
}

// Called only when a literal QuantityName names no row: the compiler then reports this name.
void no_such_output_quantity_in_kOutputQuantities();

// A name of kOutputQuantities. From a literal it is checked at compile time; from a runtime
// string (a file's column) it throws std::invalid_argument if the table lacks it.
class QuantityName {
 public:
  consteval QuantityName(const char* name) : quantity_(find_quantity(name)) {
    if (!quantity_) no_such_output_quantity_in_kOutputQuantities();
  }
  QuantityName(std::string_view name) : quantity_(find_quantity(name)) {
    if (!quantity_) throw std::invalid_argument("'" + std::string(name) + "' is not an output quantity");
  }
  QuantityName(const std::string& name) : QuantityName(std::string_view(name)) {}
  constexpr QuantityName(const OutputQuantity& q) : quantity_(&q) {}

  constexpr const OutputQuantity& quantity() const { return *quantity_; }
  std::string str() const { return std::string(quantity_->name); }

 private:
  const OutputQuantity* quantity_;
};

// Every quantity reported at least at level r, in table order.
std::vector<const OutputQuantity*> quantities_reported_in(QuantityReport r);

// The contact clusters of the touching pairs of the suspension's last observation.
ContactClusters observed_clusters(const Suspension& suspension);

}  // namespace oobleck
