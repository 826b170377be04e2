#include "oobleck/stress/stress.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "oobleck/hydrodynamics/lubrication.hpp"

namespace oobleck {

StressComponents& StressComponents::operator+=(const StressComponents& o) {
  solvent += o.solvent;
  einstein += o.einstein;
  hydro += o.hydro;
  contact += o.contact;
  dashpot += o.dashpot;
  repulsion += o.repulsion;
  return *this;
}

StressComponents StressComponents::scaled(double s) const {
  StressComponents c = *this;
  for (Mat3* m : {&c.solvent, &c.einstein, &c.hydro, &c.contact, &c.dashpot, &c.repulsion}) *m *= s;
  return c;
}

std::array<double, 3> normalized_eigenvalues(const Mat3& m) {
  const Mat3 sym = 0.5 * (m + m.transpose());
  Eigen::SelfAdjointEigenSolver<Mat3> es(sym, Eigen::EigenvaluesOnly);
  const double tr = std::abs(sym.trace());
  const double scale = tr > 0 ? tr : 1.0;
  const auto& ev = es.eigenvalues();
  return {ev[0] / scale, ev[1] / scale, ev[2] / scale};
}

Rheology rheology(const StressComponents& s, double shear_rate) {
  const double scale = 1.0 / (solvent_viscosity * shear_rate);
  auto shear = [&](const Mat3& m) { return 0.5 * (m(0, 2) + m(2, 0)) * scale; };
  Rheology r;
  r.solvent = shear(s.solvent);
  r.einstein = shear(s.einstein);
  r.hydro = shear(s.hydro);
  r.contact = shear(s.contact);
  r.dashpot = shear(s.dashpot);
  r.repulsion = shear(s.repulsion);
  r.viscosity = r.solvent + r.einstein + r.hydro + r.contact + r.dashpot + r.repulsion;
  const Mat3 total = s.total();
  r.n1 = (total(0, 0) - total(2, 2)) * scale;
  r.n2 = (total(2, 2) - total(1, 1)) * scale;
  r.pressure = -s.particle().trace() / 3.0 * scale;
  r.total_eigenvalues = normalized_eigenvalues(total);
  r.contact_eigenvalues = normalized_eigenvalues(s.contact);
  return r;
}

}  // namespace oobleck
