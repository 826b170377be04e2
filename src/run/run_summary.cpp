// The --json summaries of a run record (run, info, restart) and of one observation (evaluate),
// built from the output-quantity and counter tables. Not the run itself (simulation.cpp).
#include <algorithm>
#include <cmath>

#include "oobleck/run/simulation.hpp"

namespace oobleck {

namespace {

// The --json "stats" object: every counter of the table, the cost breakdown under "cost".
nlohmann::json stats_json(const IntegratorStats& s) {
  nlohmann::json j, cost;
  for (const IntegratorCounter& c : kIntegratorCounters) {
    nlohmann::json& into = c.group == CounterGroup::cost ? cost : j;
    if (c.count) into[std::string(c.name)] = s.*c.count;
    else into[std::string(c.name)] = s.*c.seconds;
  }
  j["cost"] = cost;
  return j;
}

// `key` is a dotted path ("viscosity_components.solvent").
nlohmann::json& at_key(nlohmann::json& j, std::string_view key) {
  std::string pointer = "/" + std::string(key);
  std::replace(pointer.begin(), pointer.end(), '.', '/');
  return j[nlohmann::json::json_pointer(pointer)];
}

}  // namespace

nlohmann::json run_summary(const RunRecord& r) {
  nlohmann::json j;
  const TimeSeries& ts = r.series;
  j["n"] = r.initial.size();
  j["phi"] = r.initial.volume_fraction();
  j["status"] = r.status;
  if (!r.diagnosis.empty()) j["diagnosis"] = r.diagnosis;
  if (ts.rows() == 0) return j;
  const double strain = ts.column("strain").back();
  j["strain"] = strain - r.start_strain;
  nlohmann::json mean;
  const SteadySummary steady = steady_summary(ts, r.stats, r.summary_window);  // what /summary holds
  for (const OutputQuantity* q : quantities_reported_in(QuantityReport::summary)) {
    if (!ts.has(*q)) continue;  // a file from a version without this quantity
    at_key(j, q->summary_key()) = ts.column(*q).back();
    const QuantitySummary* s = steady.find(std::string(q->name));
    at_key(mean, q->summary_key()) = s ? s->steady.mean : std::nan("");
  }
  mean["from_strain"] = steady.from_strain - r.start_strain;
  j["mean"] = mean;
  j["stats"] = stats_json(r.stats);
  return j;
}

nlohmann::json observation_summary(const Observation& o, double reference_rate, FlowControl control,
                                   const ContactClusters& clusters) {
  const IntegratorStats no_steps;
  const QuantitySample sample{o, reference_rate, clusters, no_steps};
  nlohmann::json j;
  for (const OutputQuantity* q : quantities_reported_in(QuantityReport::summary))
    at_key(j, q->summary_key()) = q->value(sample);
  j["strain"] = o.strain;
  j["n"] = o.particles;
  j["phi"] = o.phi;
  j["control"] = control == FlowControl::rate ? "rate" : "stress";
  const Mat3 total = o.stress.total() / solvent_viscosity / o.shear_rate;
  j["stress_tensor"] = {{total(0, 0), total(0, 1), total(0, 2)}, {total(1, 0), total(1, 1), total(1, 2)},
                        {total(2, 0), total(2, 1), total(2, 2)}};
  j["stress_eigenvalues"] = o.rheology.total_eigenvalues;
  j["contact_stress_eigenvalues"] = o.rheology.contact_eigenvalues;
  return j;
}

}  // namespace oobleck
