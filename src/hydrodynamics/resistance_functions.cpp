#include "oobleck/hydrodynamics/resistance_functions.hpp"

#include <cmath>

namespace oobleck::jeffrey_onishi {

namespace {
double p1(double l) { return 1.0 + l; }
double cube(double x) { return x * x * x; }
}  // namespace

double xa11(double l) { return 2 * l * l / cube(p1(l)); }
double xa12(double l) { return -2 / p1(l) * xa11(l); }
double xa21(double l) { return xa12(l); }
double xa22(double l) { return xa11(1 / l); }

double ya11(double l) { return 4.0 / 15 * l * (2 + l + 2 * l * l) / cube(p1(l)); }
double ya12(double l) { return -2 / p1(l) * ya11(l); }
double ya21(double l) { return ya12(l); }
double ya22(double l) { return ya11(1 / l); }

double yb11(double l) { return -1.0 / 5 * l * (4 + l) / (p1(l) * p1(l)); }
double yb12(double l) { return -4 / (p1(l) * p1(l)) * yb11(l); }
double yb21(double l) { return -yb12(1 / l); }
double yb22(double l) { return -yb11(1 / l); }

double yc11(double l) { return 2.0 / 5 * l / p1(l); }
double yc12(double l) { return 4.0 / 5 * l * l / std::pow(p1(l), 4); }
double yc21(double l) { return yc12(1 / l); }
double yc22(double l) { return yc11(1 / l); }

double xg11(double l) { return 3 * l * l / cube(p1(l)); }
double xg12(double l) { return -xg11(l); }
double xg21(double l) { return -xg12(1 / l); }
double xg22(double l) { return -xg11(1 / l); }

double yg11(double l) { return 1.0 / 10 * l * (4 - l + 7 * l * l) / cube(p1(l)); }
double yg12(double l) { return -yg11(l); }
double yg21(double l) { return -yg12(1 / l); }
double yg22(double l) { return -yg11(1 / l); }

double yh11(double l) { return 1.0 / 10 * l * (2 - l) / (p1(l) * p1(l)); }
double yh12(double l) { return 1.0 / 20 * l * l * (1 + 7 * l) / (p1(l) * p1(l)); }
double yh21(double l) { return yh12(1 / l); }
double yh22(double l) { return yh11(1 / l); }

double xm11(double l) { return 6.0 / 5 * l * l / cube(p1(l)); }
double xm12(double l) { return 6.0 / 5 * l * l * l / cube(p1(l)); }
double xm21(double l) { return xm12(1 / l); }
double xm22(double l) { return xm11(1 / l); }

double ym11(double l) { return 6.0 / 25 * l * (1 - l + 4 * l * l) / cube(p1(l)); }
double ym12(double l) { return 3.0 / 50 * l * l * (7 - 10 * l + 7 * l * l) / cube(p1(l)); }
double ym21(double l) { return ym12(1 / l); }
double ym22(double l) { return ym11(1 / l); }

}  // namespace oobleck::jeffrey_onishi
