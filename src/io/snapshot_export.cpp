#include "oobleck/io/snapshot_export.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>

#include "oobleck/util/errors.hpp"
#include "print_to.hpp"

namespace oobleck {

namespace fs = std::filesystem;

namespace {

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
      throw InputError(fmt::format("snapshot at strain {}: contact {}-{} names a particle outside 0..{}", s.strain, c.i,
                                   c.j, n - 1));
}

std::string sanitized(const std::string& comment) {
  std::string s = comment;
  for (char& ch : s) {
    if (ch == '"') ch = '\'';
    if (ch == '\n' || ch == '\r') ch = ' ';
  }
  return s;
}

// Per-particle motion is written only when the snapshot recorded it for every particle.
bool has_motion(const Snapshot& s) {
  const std::size_t n = s.configuration.size();
  return n > 0 && s.velocities.size() == n && s.angular_velocities.size() == n && s.particle_stress.size() == n;
}

VtkArray real_array(const std::string& name, int components, std::vector<double> values) {
  return VtkArray{name, components, false, std::move(values), {}};
}

VtkArray vec3_array(const std::string& name, const std::vector<Vec3>& rows) {
  std::vector<double> flat;
  for (const Vec3& v : rows) flat.insert(flat.end(), {v.x(), v.y(), v.z()});
  return real_array(name, 3, std::move(flat));
}

// Field data of every set: when (strain, time) and the cell it sits in.
std::vector<VtkArray> snapshot_field_data(const Snapshot& s) {
  std::vector<VtkArray> field{real_array("strain", 1, {s.strain}), real_array("elapsed_time", 1, {s.time})};
  field.push_back(vec3_array("cell_vectors", lees_edwards_cell(s.configuration)));
  field.back().components = 9;
  field.push_back(real_array("cell_origin", 3, {0, 0, 0}));
  return field;
}

}  // namespace

std::vector<std::string> species_labels(const Configuration& configuration) {
  const auto& radii = configuration.radii;
  std::vector<std::string> labels(radii.size(), "Si");
  if (radii.empty()) return labels;
  const auto [smallest, largest] = std::minmax_element(radii.begin(), radii.end());
  const double threshold = 0.5 * (*smallest + *largest);
  for (std::size_t i = 0; i < radii.size(); ++i)
    if (radii[i] > threshold) labels[i] = "La";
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

std::vector<Vec3> lees_edwards_cell(const Configuration& c) {
  return {Vec3(c.box.lx(), 0, 0), Vec3(0, c.box.ly(), 0), Vec3(lees_edwards_tilt(c), 0, c.box.lz())};
}

std::vector<Vec3> sheared_cell_positions(const Configuration& c) {
  const double lx = c.box.lx(), slope = lees_edwards_tilt(c) / c.box.lz();
  std::vector<Vec3> wrapped = c.positions;
  for (Vec3& x : wrapped) {
    const double shifted = x.x() - std::floor((x.x() - slope * x.z()) / lx) * lx;
    // Round-off may leave x − slope·z a hair outside [0, Lx): the unshifted value is as good.
    if (std::isfinite(shifted)) x.x() = shifted;
  }
  return wrapped;
}

void write_extended_xyz(std::ostream& out, const Snapshot& snapshot, const std::string& comment) {
  const Configuration& c = snapshot.configuration;
  const std::vector<int> counts = contact_counts(snapshot);
  const std::vector<std::string> species = species_labels(c);
  const std::vector<Vec3> positions = sheared_cell_positions(c);
  const bool motion = has_motion(snapshot);
  print_to(out, "{}\n", c.size());
  print_to(out, "Lattice=\"{} 0 0 0 {} 0 {} 0 {}\" Origin=\"0 0 0\" ", c.box.lx(), c.box.ly(), lees_edwards_tilt(c),
           c.box.lz());
  print_to(out, "Properties=species:S:1:pos:R:3:radius:R:1:contacts:I:1{} ",
           motion ? ":velo:R:3:angular_velocity:R:3" : "");
  print_to(out, "Time={} Strain={} ElapsedTime={} pbc=\"T T T\" Comment=\"{}\"\n", snapshot.strain, snapshot.strain,
           snapshot.time, sanitized(comment));
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Vec3& x = positions[i];
    print_to(out, "{} {} {} {} {} {}", species[i], x.x(), x.y(), x.z(), c.radii[i], counts[i]);
    if (motion) {
      const Vec3 &v = snapshot.velocities[i], &w = snapshot.angular_velocities[i];
      print_to(out, " {} {} {} {} {} {}", v.x(), v.y(), v.z(), w.x(), w.y(), w.z());
    }
    print_to(out, "\n");
  }
}

void write_extended_xyz_file(const fs::path& file, const std::vector<std::pair<const Snapshot*, std::string>>& frames) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(file, 0, "cannot open the file for writing");
  for (const auto& [snapshot, comment] : frames) write_extended_xyz(out, *snapshot, comment);
  out.flush();
  if (!out) throw InputError(file, 0, "writing the file failed");
}

VtkPolyData particles_polydata(const Snapshot& snapshot) {
  const Configuration& c = snapshot.configuration;
  VtkPolyData d;
  d.title = fmt::format("oobleck snapshot particles at strain {}", snapshot.strain);
  d.points = sheared_cell_positions(c);
  for (std::size_t i = 0; i < c.size(); ++i) d.vertices.push_back({static_cast<std::int64_t>(i)});
  d.point_data.push_back(real_array("radius", 1, c.radii));
  const std::vector<int> counts = contact_counts(snapshot);
  d.point_data.push_back(VtkArray{"contacts", 1, true, {}, std::vector<std::int32_t>(counts.begin(), counts.end())});
  if (has_motion(snapshot)) {
    d.point_data.push_back(vec3_array("velocity", snapshot.velocities));
    d.point_data.push_back(vec3_array("angular_velocity", snapshot.angular_velocities));
    std::vector<double> stress;
    for (const Mat3& m : snapshot.particle_stress)
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) stress.push_back(m(r, k));
    d.point_data.push_back(real_array("stress", 9, std::move(stress)));
  }
  d.field_data = snapshot_field_data(snapshot);
  return d;
}

VtkPolyData contacts_polydata(const Snapshot& snapshot) {
  const Configuration& c = snapshot.configuration;
  check_contact_indices(snapshot);
  const std::vector<Vec3> positions = sheared_cell_positions(c);
  VtkPolyData d;
  d.title = fmt::format("oobleck snapshot contacts at strain {}", snapshot.strain);
  std::vector<double> fn, ft_norm;
  std::vector<std::int32_t> sliding;
  std::vector<Vec3> ft;
  for (const ContactRecord& k : snapshot.contacts) {
    const Vec3& xi = positions[static_cast<std::size_t>(k.i)];
    const Vec3& xj = positions[static_cast<std::size_t>(k.j)];
    const Vec3 r = c.box.minimum_image(xj - xi, c.strain);
    const Vec3 end = (xi + r - xj).norm() <= 1e-12 * c.box.lx() ? xj : Vec3(xi + r);  // inside: exactly x_j
    const auto first = static_cast<std::int64_t>(d.points.size());
    d.points.push_back(xi);
    d.points.push_back(end);
    d.lines.push_back({first, first + 1});
    fn.push_back(k.normal_force);
    ft_norm.push_back(k.tangential_force.norm());
    sliding.push_back(k.sliding ? 1 : 0);
    ft.push_back(k.tangential_force);
  }
  if (!snapshot.contacts.empty()) {
    d.cell_data.push_back(real_array("normal_force", 1, std::move(fn)));
    d.cell_data.push_back(real_array("tangential_force_magnitude", 1, std::move(ft_norm)));
    d.cell_data.push_back(VtkArray{"sliding", 1, true, {}, std::move(sliding)});
    d.cell_data.push_back(vec3_array("tangential_force", ft));
  }
  d.field_data = snapshot_field_data(snapshot);
  return d;
}

VtkPolyData cell_polydata(const Snapshot& snapshot) {
  const std::vector<Vec3> v = lees_edwards_cell(snapshot.configuration);
  VtkPolyData d;
  d.title = fmt::format("oobleck Lees-Edwards cell at strain {}", snapshot.strain);
  for (int k = 0; k < 8; ++k)  // corner k = (k&1) a + (k>>1 &1) b + (k>>2 &1) c
    d.points.push_back(double(k & 1) * v[0] + double((k >> 1) & 1) * v[1] + double((k >> 2) & 1) * v[2]);
  for (std::int64_t k = 0; k < 8; ++k)
    for (std::int64_t bit : {1, 2, 4})
      if (!(k & bit)) d.lines.push_back({k, k | bit});
  d.field_data = snapshot_field_data(snapshot);
  return d;
}

void write_vtk_particles(const fs::path& file, const Snapshot& snapshot) {
  write_vtk_legacy(file, particles_polydata(snapshot));
}

void write_vtk_contacts(const fs::path& file, const Snapshot& snapshot) {
  write_vtk_legacy(file, contacts_polydata(snapshot));
}

}  // namespace oobleck
