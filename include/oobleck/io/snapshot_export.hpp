// Export of run snapshots for visualization: extended XYZ (OVITO, ASE), VTK polydata (legacy
// ASCII .vtk or XML binary .vtp, ParaView) of particles, contact bonds and the Lees-Edwards cell,
// and the time collections (.pvd, .vtk.series) that give ParaView the strain as time.
// Not an input format: nothing here reads them back.
#pragma once

#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "oobleck/io/run_record.hpp"

namespace oobleck {

// Conventions shared by every writer below:
//  * Numbers are written in full precision (ASCII: the shortest decimal that round-trips the
//    double; binary: the doubles themselves).
//  * The Lees-Edwards box is the sheared periodic cell with vectors
//      a = (Lx, 0, 0),  b = (0, Ly, 0),  c = (tilt, 0, Lz),
//    where tilt = strain·Lz reduced modulo Lx into [0, Lx) (adding a multiple of a to c
//    describes the same lattice of images), origin 0. The strain is the snapshot
//    configuration's Lees-Edwards strain.
//  * Positions are wrapped into that sheared cell: z in [0, Lz) as in the run file, and x
//    shifted by a multiple of Lx so that x − tilt·z/Lz is in [0, Lx). Every particle then lies
//    inside the drawn cell, and the lattice of periodic images is the run's, so periodic
//    analyses (OVITO's coordination, clusters, wrapping) agree.
//  * Species are element symbols so that ASE (which requires chemical symbols) and OVITO both
//    read them: "La" for a large particle (radius above the mean of the smallest and largest
//    radius of the snapshot), else "Si" (small); a monodisperse system is all "Si". The radius
//    column, not the element, gives the size.
//  * Contact count of a particle: the number of records in Snapshot::contacts naming it.
//  * Per-particle motion and stress (Snapshot::velocities, ...) are written when the snapshot
//    has them (files of older versions do not).

// Species symbol ("Si" or "La") of each particle, and contacts per particle.
std::vector<std::string> species_labels(const Configuration& configuration);
std::vector<int> contact_counts(const Snapshot& snapshot);
// The Lees-Edwards cell vectors a, b, c (rows) and the positions wrapped into that cell.
std::vector<Vec3> lees_edwards_cell(const Configuration& configuration);
std::vector<Vec3> sheared_cell_positions(const Configuration& configuration);

// One extended-XYZ frame (append frames to one stream for a multi-frame trajectory):
//   line 1: particle count
//   line 2: Lattice="ax ay az bx by bz cx cy cz" Origin="0 0 0"
//           Properties=species:S:1:pos:R:3:radius:R:1:contacts:I:1[:velo:R:3:angular_velocity:R:3]
//           Time=<strain> Strain=<strain> ElapsedTime=<time> pbc="T T T" Comment="<comment>"
//   then one line per particle: "Si|La x y z radius contacts [vx vy vz wx wy wz]".
// OVITO maps species → Particle Type, pos → Position, radius → Radius, velo → Velocity; Time
// is the animation attribute. ASE reads species as chemical symbols and the rest as arrays.
// Double quotes and line breaks in the comment are replaced by ' and spaces. Throws
// InputError when a contact names a particle that does not exist.
void write_extended_xyz(std::ostream& out, const Snapshot& snapshot, const std::string& comment);

// Extended-XYZ frames (snapshot, comment) into one file (a trajectory when several).
// Throws InputError if the file cannot be written.
void write_extended_xyz_file(const std::filesystem::path& file,
                             const std::vector<std::pair<const Snapshot*, std::string>>& frames);

// One VTK polydata set in memory: points, one cell per vertex or per line, and named arrays.
struct VtkArray {
  std::string name;
  int components = 1;
  bool integer = false;                // Int32 values, else Float64 ones
  std::vector<double> reals;           // tuples × components when !integer
  std::vector<std::int32_t> integers;  // tuples × components when integer
};
struct VtkPolyData {
  std::string title;
  std::vector<Vec3> points;
  std::vector<std::vector<std::int64_t>> vertices, lines;  // point indices of each cell
  std::vector<VtkArray> point_data, cell_data, field_data;
};

// The particles: one VERTEX per centre; point arrays "radius", "contacts" and, when recorded,
// "velocity", "angular_velocity" (relative to the imposed flow) and "stress" (9 components,
// η0γ̇). To draw spheres in ParaView: Glyph filter, Glyph Type = Sphere, Orientation = off,
// Scale Array = radius, Scale Factor = 2 (the sphere source has unit diameter).
VtkPolyData particles_polydata(const Snapshot& snapshot);
// The contacts: one LINE per contact from the (wrapped) centre of i to x_i + r, with r the
// Lees-Edwards minimum-image separation; a bond inside the cell ends exactly at x_j, a bond
// across a periodic boundary sticks out of it. Cell arrays "normal_force" (case force units),
// "tangential_force_magnitude", "sliding" (0/1) and the 3-vector "tangential_force" (on i).
// In ParaView: Tube filter, colour by normal_force.
VtkPolyData contacts_polydata(const Snapshot& snapshot);
// The Lees-Edwards cell: its 8 corners and 12 edges as LINE cells (Representation: wireframe).
VtkPolyData cell_polydata(const Snapshot& snapshot);
// Every set carries field data "strain", "elapsed_time", "cell_vectors" (a, b, c: 9 values)
// and "cell_origin" (3). Sets built from a snapshot throw InputError when a contact names a
// particle that does not exist.

// Legacy ASCII VTK (version 3.0) POLYDATA; attribute arrays are FIELD arrays, so every reader
// loads all of them. Throws InputError if the file cannot be written.
void write_vtk_legacy(const std::filesystem::path& file, const VtkPolyData& data);
// XML VTK PolyData (.vtp, version 1.0): every array in one appended block of raw binary
// (UInt64 byte-count headers, the machine's byte order, declared). Throws InputError if the
// file cannot be written.
void write_vtp(const std::filesystem::path& file, const VtkPolyData& data);

// A time collection of files (relative names) and their strains: ParaView's .pvd (XML files
// only) and its .vtk.series JSON (any file it reads, legacy .vtk included). Throws InputError
// if the file cannot be written.
using TimeCollection = std::vector<std::pair<double, std::string>>;
void write_pvd(const std::filesystem::path& file, const TimeCollection& entries);
void write_vtk_series(const std::filesystem::path& file, const TimeCollection& entries);

// The legacy writers of one snapshot's particles and contacts (write_vtk_legacy of the sets).
void write_vtk_particles(const std::filesystem::path& file, const Snapshot& snapshot);
void write_vtk_contacts(const std::filesystem::path& file, const Snapshot& snapshot);

}  // namespace oobleck
