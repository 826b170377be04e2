#include "oobleck/integrators/integrator_stats.hpp"

#include <cstddef>

namespace oobleck {

namespace {

// Every member of IntegratorStats has exactly one row: a member without one (or a row naming
// a member twice) changes these sums, and the build stops here.
constexpr bool every_member_has_one_row() {
  std::size_t bytes = 0;
  for (const IntegratorCounter& c : kIntegratorCounters) {
    if ((c.count == nullptr) == (c.seconds == nullptr)) return false;
    for (const IntegratorCounter& d : kIntegratorCounters)
      if (&c != &d && (c.name == d.name || (c.count && c.count == d.count) || (c.seconds && c.seconds == d.seconds)))
        return false;
    bytes += c.count ? sizeof(long) : sizeof(double);
  }
  return bytes == sizeof(IntegratorStats);
}
static_assert(every_member_has_one_row(), "kIntegratorCounters must list every member of IntegratorStats once");

}  // namespace

IntegratorStats& IntegratorStats::operator+=(const IntegratorStats& o) {
  for (const IntegratorCounter& c : kIntegratorCounters) {
    if (c.count)
      this->*c.count += o.*c.count;
    else
      this->*c.seconds += o.*c.seconds;
  }
  return *this;
}

IntegratorStats counters_since(const IntegratorStats& now, const IntegratorStats& before) {
  IntegratorStats d = now;
  for (const IntegratorCounter& c : kIntegratorCounters) {
    if (c.count)
      d.*c.count -= before.*c.count;
    else
      d.*c.seconds -= before.*c.seconds;
  }
  return d;
}

}  // namespace oobleck
