// Reading and writing particle configurations: LF_DEM text (.dat/.txt) and oobleck HDF5 (.h5).
// Not the run output: run.h5 as a whole is written by the output observer, which stores its
// initial configuration and snapshots through write_configuration(Group&, …).
#pragma once

#include <filesystem>
#include <string_view>

#include "oobleck/geometry/configuration.hpp"
#include "oobleck/io/hdf5.hpp"

namespace oobleck {

// HDF5 layout (in /configuration of a configuration file, or in any run-file subgroup):
// datasets positions (n × 3, a1 units) and radii (n); attributes lx, ly, lz, strain and
// format = configuration_format.
inline constexpr std::string_view configuration_format = "oobleck-configuration-1";

// LF_DEM text: "# <names>", "# <one value per name>", then "x y z a" per line. The names, in
// any order, each once: np1 np2 vf lx ly lz vf1 vf2, and optionally the Lees-Edwards shift as
// dispx (what LF_DEM reads) and/or disp (LF_DEM's generator, older oobleck; equal if both) and
// dispy = 0. Strain = shift / lz. Every problem is an InputError naming the file and line. Positions are
// kept as written (not wrapped into the box). Also refused: what breaks the limits of
// geometry/starting_configuration.hpp (radii, positions far outside the box, |strain|, an overlap
// deeper than kMaxStartOverlap; a shallower one is a warning on stderr) and a file that is not a
// regular file (a FIFO, /dev/zero).
Configuration read_lfdem(const std::filesystem::path& file);
// Header "np1 np2 vf lx ly lz vf1 vf2 disp dispx" (the shift in both, so LF_DEM reads it).
// Numbers in their shortest exact form, so reading back gives the same doubles (strain up to
// the rounding of the shift strain · lz). np1 counts the particles of the smallest radius, np2
// the rest; particles keep their order.
void write_lfdem(const std::filesystem::path& file, const Configuration& configuration);

// A file holding one configuration in /configuration (created or truncated).
void write_configuration_hdf5(const std::filesystem::path& file, const Configuration& configuration);
Configuration read_configuration_hdf5(const std::filesystem::path& file);

// The same layout in an open group (run-file initial configuration, snapshots/<k>).
void write_configuration(hdf5::Group& group, const Configuration& configuration);
Configuration read_configuration(const hdf5::Group& group);

// By extension: .dat or .txt → LF_DEM text, .h5 or .hdf5 → HDF5 (case-insensitive); else
// InputError. Every configuration read has passed Configuration::validate(); the HDF5 file reader
// (not the run-file groups) checks the starting limits as read_lfdem does.
Configuration read_configuration(const std::filesystem::path& file);
void write_configuration(const std::filesystem::path& file, const Configuration& configuration);

}  // namespace oobleck
