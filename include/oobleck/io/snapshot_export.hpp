// Export of run snapshots for visualization: extended XYZ (OVITO) and legacy VTK polydata
// (ParaView) of particles and contact bonds. Not an input format: nothing here reads them back.
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "oobleck/io/run_record.hpp"

namespace oobleck {

// Conventions shared by every writer below:
//  * Numbers are written in full precision (shortest decimal that round-trips the double).
//  * The Lees-Edwards box is the sheared periodic cell with vectors
//      a = (Lx, 0, 0),  b = (0, Ly, 0),  c = (tilt, 0, Lz),
//    where tilt = strain·Lz reduced modulo Lx into [0, Lx) (adding a multiple of a to c
//    describes the same lattice of images). The strain is the snapshot configuration's
//    Lees-Edwards strain. Positions are the wrapped ones of the run file, in the orthogonal
//    box [0, L)³; the lattice of periodic images they generate is the same as the sheared
//    cell's, so periodic analyses (OVITO's coordination, clusters, wrapping) agree.
//  * A particle is "large" (species L) when its radius exceeds the mean of the smallest
//    and largest radius of the snapshot, else "small" (S); a monodisperse system is all S.
//  * Contact count of a particle: the number of records in Snapshot::contacts naming it.

// Radius-based species label ('S' or 'L') of each particle, and contacts per particle.
std::vector<char> species_labels(const Configuration& configuration);
std::vector<int> contact_counts(const Snapshot& snapshot);

// One extended-XYZ frame (append frames to one stream for a multi-frame trajectory):
//   line 1: particle count
//   line 2: Lattice="ax ay az bx by bz cx cy cz" Origin="0 0 0"
//           Properties=species:S:1:pos:R:3:radius:R:1:contacts:I:1
//           Time=<strain> Strain=<strain> ElapsedTime=<time> pbc="T T T" Comment="<comment>"
//   then one line per particle: "S|L x y z radius contacts".
// OVITO maps species → Particle Type, pos → Position, radius → Radius; Time is the
// animation attribute. Double quotes and line breaks in the comment are replaced by ' and
// spaces. Throws InputError when a contact names a particle that does not exist.
void write_extended_xyz(std::ostream& out, const Snapshot& snapshot, const std::string& comment);

// Legacy ASCII VTK (version 3.0) POLYDATA of the particles: POINTS (centres) with one
// VERTEX cell each, so ParaView shows them as points, and POINT_DATA arrays "radius"
// (double) and "contacts" (int), written as FIELD arrays so every reader loads both;
// dataset field data "strain" and "elapsed_time". To draw spheres in ParaView: Glyph
// filter, Glyph Type = Sphere, Orientation = off, Scale Array = radius, Scale Factor = 2
// (the sphere source has unit diameter). Throws InputError if the file cannot be written.
void write_vtk_particles(const std::filesystem::path& file, const Snapshot& snapshot);

// Legacy ASCII VTK POLYDATA of the contacts: one LINE cell per contact between its own two
// points, from the centre of i to x_i + r, with r the Lees-Edwards minimum-image separation
// x_j − x_i. A bond inside the box ends exactly at x_j; a bond across a periodic boundary
// sticks out of the box instead of spanning it. CELL_DATA (FIELD arrays): "normal_force"
// (double, case force units), "tangential_force_magnitude" (double), "sliding" (int 0/1)
// and the 3-vector "tangential_force" (on i). In ParaView: Tube filter, colour by
// normal_force. Dataset field data as for the particles. Throws InputError if the file
// cannot be written or a contact names a particle that does not exist.
void write_vtk_contacts(const std::filesystem::path& file, const Snapshot& snapshot);

// Extended-XYZ frames (snapshot, comment) into one file (a trajectory when several).
// Throws InputError if the file cannot be written.
void write_extended_xyz_file(const std::filesystem::path& file,
                             const std::vector<std::pair<const Snapshot*, std::string>>& frames);

}  // namespace oobleck
