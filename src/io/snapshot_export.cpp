#include "oobleck/io/snapshot_export.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>
#include <system_error>

#include <fmt/format.h>

#include "oobleck/util/errors.hpp"

namespace oobleck {

namespace fs = std::filesystem;

namespace {

// fmt's "{}" for a double is the shortest decimal that reads back to the same double.
template <class... Args>
void print_to(std::ostream& out, fmt::format_string<Args...> format, Args&&... args) {
  fmt::format_to(std::ostreambuf_iterator<char>(out), format, std::forward<Args>(args)...);
}

// The x component of the third cell vector: strain·Lz reduced into [0, Lx).
double lees_edwards_tilt(const Configuration& c) {
  const double shift = c.strain * c.box.lz(), lx = c.box.lx();
  double tilt = shift - std::floor(shift / lx) * lx;
  if (!(tilt < lx) || tilt < 0) tilt = 0;  // round-off at the period (or a non-finite strain)
  return tilt;
}

void check_contact_indices(const Snapshot& s) {
  const auto n = static_cast<long>(s.configuration.size());
  for (const ContactRecord& c : s.contacts)
    if (c.i < 0 || c.j < 0 || c.i >= n || c.j >= n)
      throw InputError(fmt::format("snapshot at strain {}: contact {}-{} names a particle outside 0..{}", s.strain,
                                   c.i, c.j, n - 1));
}

std::string sanitized(const std::string& comment) {
  std::string s = comment;
  for (char& ch : s) {
    if (ch == '"') ch = '\'';
    if (ch == '\n' || ch == '\r') ch = ' ';
  }
  return s;
}

std::ofstream open_output(const fs::path& file) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(file, 0, "cannot open the file for writing");
  return out;
}

void finish_output(std::ofstream& out, const fs::path& file) {
  out.flush();
  if (!out) throw InputError(file, 0, "writing the file failed");
}

void write_vtk_header(std::ostream& out, const Snapshot& s, const std::string& what) {
  print_to(out, "# vtk DataFile Version 3.0\n");
  print_to(out, "oobleck snapshot {} at strain {}\n", what, s.strain);  // title: at most 255 characters
  print_to(out, "ASCII\nDATASET POLYDATA\n");
  print_to(out, "FIELD FieldData 2\nstrain 1 1 double\n{}\nelapsed_time 1 1 double\n{}\n", s.strain, s.time);
}

}  // namespace

std::vector<char> species_labels(const Configuration& configuration) {
  const auto& radii = configuration.radii;
  std::vector<char> labels(radii.size(), 'S');
  if (radii.empty()) return labels;
  const auto [smallest, largest] = std::minmax_element(radii.begin(), radii.end());
  const double threshold = 0.5 * (*smallest + *largest);
  for (std::size_t i = 0; i < radii.size(); ++i)
    if (radii[i] > threshold) labels[i] = 'L';
  return labels;
}

std::vector<int> contact_counts(const Snapshot& snapshot) {
  check_contact_indices(snapshot);
  std::vector<int> counts(snapshot.configuration.size(), 0);
  for (const ContactRecord& c : snapshot.contacts) {
    ++counts[static_cast<std::size_t>(c.i)];
    ++counts[static_cast<std::size_t>(c.j)];
  }
  return counts;
}

void write_extended_xyz(std::ostream& out, const Snapshot& snapshot, const std::string& comment) {
  const Configuration& c = snapshot.configuration;
  const std::vector<int> counts = contact_counts(snapshot);
  const std::vector<char> species = species_labels(c);
  print_to(out, "{}\n", c.size());
  print_to(out, "Lattice=\"{} 0 0 0 {} 0 {} 0 {}\" Origin=\"0 0 0\" ", c.box.lx(), c.box.ly(), lees_edwards_tilt(c),
           c.box.lz());
  print_to(out, "Properties=species:S:1:pos:R:3:radius:R:1:contacts:I:1 ");
  print_to(out, "Time={} Strain={} ElapsedTime={} pbc=\"T T T\" Comment=\"{}\"\n", snapshot.strain, snapshot.strain,
           snapshot.time, sanitized(comment));
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Vec3& x = c.positions[i];
    print_to(out, "{} {} {} {} {} {}\n", species[i], x.x(), x.y(), x.z(), c.radii[i], counts[i]);
  }
}

void write_vtk_particles(const fs::path& file, const Snapshot& snapshot) {
  const Configuration& c = snapshot.configuration;
  const std::vector<int> counts = contact_counts(snapshot);
  std::ofstream out = open_output(file);
  write_vtk_header(out, snapshot, "particles");
  const std::size_t n = c.size();
  print_to(out, "POINTS {} double\n", n);
  for (const Vec3& x : c.positions) print_to(out, "{} {} {}\n", x.x(), x.y(), x.z());
  if (n > 0) {
    print_to(out, "VERTICES {} {}\n", n, 2 * n);
    for (std::size_t i = 0; i < n; ++i) print_to(out, "1 {}\n", i);
    // Attribute arrays as FIELD arrays: every VTK legacy reader loads all of them (several
    // SCALARS sections would be read only up to the first by readers without ReadAllScalars).
    print_to(out, "POINT_DATA {}\nFIELD FieldData 2\n", n);
    print_to(out, "radius 1 {} double\n", n);
    for (double a : c.radii) print_to(out, "{}\n", a);
    print_to(out, "contacts 1 {} int\n", n);
    for (int k : counts) print_to(out, "{}\n", k);
  }
  finish_output(out, file);
}

void write_vtk_contacts(const fs::path& file, const Snapshot& snapshot) {
  const Configuration& c = snapshot.configuration;
  check_contact_indices(snapshot);
  std::ofstream out = open_output(file);
  write_vtk_header(out, snapshot, "contacts");
  const std::size_t n = snapshot.contacts.size();
  print_to(out, "POINTS {} double\n", 2 * n);
  for (const ContactRecord& k : snapshot.contacts) {
    const Vec3& xi = c.positions[static_cast<std::size_t>(k.i)];
    const Vec3& xj = c.positions[static_cast<std::size_t>(k.j)];
    Vec3i image;
    const Vec3 r = c.box.minimum_image(xj - xi, c.strain, &image);
    const Vec3 end = image.isZero() ? xj : Vec3(xi + r);  // inside the box: exactly x_j
    print_to(out, "{} {} {}\n{} {} {}\n", xi.x(), xi.y(), xi.z(), end.x(), end.y(), end.z());
  }
  if (n > 0) {
    print_to(out, "LINES {} {}\n", n, 3 * n);
    for (std::size_t b = 0; b < n; ++b) print_to(out, "2 {} {}\n", 2 * b, 2 * b + 1);
    print_to(out, "CELL_DATA {}\nFIELD FieldData 4\n", n);
    print_to(out, "normal_force 1 {} double\n", n);
    for (const ContactRecord& k : snapshot.contacts) print_to(out, "{}\n", k.normal_force);
    print_to(out, "tangential_force_magnitude 1 {} double\n", n);
    for (const ContactRecord& k : snapshot.contacts) print_to(out, "{}\n", k.tangential_force.norm());
    print_to(out, "sliding 1 {} int\n", n);
    for (const ContactRecord& k : snapshot.contacts) print_to(out, "{}\n", k.sliding ? 1 : 0);
    print_to(out, "tangential_force 3 {} double\n", n);
    for (const ContactRecord& k : snapshot.contacts)
      print_to(out, "{} {} {}\n", k.tangential_force.x(), k.tangential_force.y(), k.tangential_force.z());
  }
  finish_output(out, file);
}

void write_extended_xyz_file(const fs::path& file, const std::vector<std::pair<const Snapshot*, std::string>>& frames) {
  std::ofstream out = open_output(file);
  for (const auto& [snapshot, comment] : frames) write_extended_xyz(out, *snapshot, comment);
  finish_output(out, file);
}

}  // namespace oobleck
