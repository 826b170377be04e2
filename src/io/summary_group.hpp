// run.h5's /summary group: the steady summary of the series beside it (io/steady_summary.hpp).
// Attributes skip_fraction, blocks, from_strain, max_overlap_peak, flags, columns (the
// quantities, comma-separated); datasets mean, error, samples, drift_sigmas in that order.
#pragma once

#include "oobleck/io/hdf5.hpp"
#include "oobleck/io/steady_summary.hpp"

namespace oobleck {

void write_summary(hdf5::Group& g, const SteadySummary& s);
// Throws hdf5::Error naming the group when it disagrees with itself.
SteadySummary read_summary(const hdf5::Group& g);

}  // namespace oobleck
