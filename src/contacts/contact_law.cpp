#include "oobleck/contacts/contact_law.hpp"

namespace oobleck {

Vec3 project_stretch(const PairGeometry& g, const Vec3& stretch, const ContactParameters& p) {
  if (!g.in_contact()) return Vec3::Zero();
  const Vec3& n = g.normal;
  Vec3 ts = stretch - n * n.dot(stretch);
  const double cone = p.cone(g.gap);
  const double norm = ts.norm();
  if (norm > cone) ts *= (norm > 0 ? cone / norm : 0.0);
  return ts;
}

}  // namespace oobleck
