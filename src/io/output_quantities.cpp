#include "oobleck/io/output_quantities.hpp"

namespace oobleck {

std::vector<const OutputQuantity*> quantities_reported_in(QuantityReport r) {
  std::vector<const OutputQuantity*> out;
  for (const OutputQuantity& q : kOutputQuantities)
    if (q.reported_in(r)) out.push_back(&q);
  return out;
}

ContactClusters observed_clusters(const Suspension& suspension) {
  const ForceBalance& balance = suspension.force_balance();
  std::vector<ContactBond> bonds;
  const auto& terms = balance.terms();
  const auto& pairs = balance.pairs();
  for (std::size_t s = 0; s < terms.size(); ++s)
    if (terms[s].touching) bonds.push_back({pairs[s].i, pairs[s].j, terms[s].geometry.r});
  return contact_clusters(suspension.particle_count(), bonds, balance.box().lengths());
}

}  // namespace oobleck
