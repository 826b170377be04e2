// Snapshot export for visualization: extended XYZ frames, VTK particles and contact bonds
// (minimum image across the Lees-Edwards boundary), and the export command's validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "oobleck/io/run_record.hpp"
#include "oobleck/cli/commands.hpp"  // command_export
#include "oobleck/io/snapshot_export.hpp"
#include "oobleck/util/errors.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using oobleck::ContactRecord;
using oobleck::ExportOptions;
using oobleck::InputError;
using oobleck::Snapshot;
using oobleck::Vec3;

namespace {

// A 10×10×10 box at strain 0.3 (image across +z shifted by +3 in x) with four particles:
//   0 small (5, 5, 7.3) touches 1 inside the box;
//   1 large (5, 5, 9.5) touches 3 across the z boundary: r = x3 − x1 + (3, 0, 10) = (2, 0, 1);
//   2 large (8, 2, 3)   touches nothing;
//   3 small (4, 5, 0.5).
Snapshot four_particle_snapshot() {
  Snapshot s;
  s.strain = 0.3;
  s.time = 1.5;
  s.configuration.box = oobleck::Box(10, 10, 10);
  s.configuration.strain = 0.3;
  s.configuration.positions = {Vec3(5, 5, 7.3), Vec3(5, 5, 9.5), Vec3(8, 2, 3), Vec3(4, 5, 0.5)};
  s.configuration.radii = {1.0, 1.4, 1.4, 1.0};
  s.contacts.push_back(ContactRecord{0, 1, 0.25, Vec3(0.1, 0, 0), Vec3(0.01, 0, 0), false});
  s.contacts.push_back(ContactRecord{1, 3, 0.75, Vec3(0, 0.3, 0.4), Vec3(0, 0.02, 0), true});
  return s;
}

// The value of key="..." or key=value on an extended-XYZ comment line.
std::string xyz_value(const std::string& line, const std::string& key) {
  const std::size_t at = line.find(key + "=");
  if (at == std::string::npos) return "";
  std::size_t begin = at + key.size() + 1;
  if (line[begin] == '"') {
    ++begin;
    return line.substr(begin, line.find('"', begin) - begin);
  }
  return line.substr(begin, line.find(' ', begin) - begin);
}

// The stream positioned just after the first line starting with `header`; fails if absent.
std::istringstream after_line(const std::string& text, const std::string& header) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(header, 0) == 0) return std::istringstream(text.substr(static_cast<std::size_t>(in.tellg())));
  ADD_FAILURE() << "no line starting with '" << header << "' in\n" << text;
  return std::istringstream();
}

template <class T>
std::vector<T> read_values(std::istringstream in, std::size_t count) {
  std::vector<T> v(count);
  for (auto& x : v) in >> x;
  EXPECT_FALSE(in.fail());
  return v;
}

// Runs f, expects an InputError whose message contains every fragment.
template <class F>
void expect_input_error(F f, const std::vector<std::string>& fragments) {
  try {
    f();
    ADD_FAILURE() << "no InputError; expected one containing '" << fragments.front() << "'";
  } catch (const InputError& e) {
    for (const auto& fragment : fragments)
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
          << "message: " << e.what() << "\nmissing: " << fragment;
  }
}

int count_lines(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

}  // namespace

TEST(SnapshotExport, xyz_has_count_lattice_and_one_line_per_particle) {
  const Snapshot s = four_particle_snapshot();
  std::ostringstream out;
  oobleck::write_extended_xyz(out, s, "a \"quoted\"\ncomment");
  std::istringstream in(out.str());
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "4");
  std::string header;
  ASSERT_TRUE(std::getline(in, header));

  std::istringstream lattice(xyz_value(header, "Lattice"));
  std::vector<double> cell(9, std::nan(""));
  for (double& v : cell) lattice >> v;
  const std::vector<double> expected_cell{10, 0, 0, 0, 10, 0, 3, 0, 10};  // c = (strain·Lz, 0, Lz)
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(cell[k], expected_cell[k], 1e-12) << "lattice component " << k;
  EXPECT_EQ(xyz_value(header, "Properties"), "species:S:1:pos:R:3:radius:R:1:contacts:I:1");
  EXPECT_EQ(std::stod(xyz_value(header, "Time")), 0.3);
  EXPECT_EQ(xyz_value(header, "pbc"), "T T T");
  EXPECT_EQ(xyz_value(header, "Comment"), "a 'quoted' comment");

  const std::vector<std::string> species{"Si", "La", "La", "Si"};
  const std::vector<int> contacts{1, 2, 0, 1};
  for (std::size_t i = 0; i < 4; ++i) {
    ASSERT_TRUE(std::getline(in, line)) << "particle " << i;
    std::istringstream fields(line);
    std::string label;
    double x, y, z, a;
    int n;
    fields >> label >> x >> y >> z >> a >> n;
    ASSERT_FALSE(fields.fail()) << line;
    EXPECT_EQ(label, species[i]);
    EXPECT_EQ(x, s.configuration.positions[i].x());  // full precision: read back exactly
    EXPECT_EQ(y, s.configuration.positions[i].y());
    EXPECT_EQ(z, s.configuration.positions[i].z());
    EXPECT_EQ(a, s.configuration.radii[i]);
    EXPECT_EQ(n, contacts[i]);
  }
  EXPECT_FALSE(std::getline(in, line)) << "extra line: " << line;
}

TEST(SnapshotExport, xyz_lattice_tilt_is_reduced_into_the_box_length) {
  Snapshot s = four_particle_snapshot();
  s.configuration.strain = 2.3;  // shift 23 ≡ 3 (mod 10)
  std::ostringstream out;
  oobleck::write_extended_xyz(out, s, "");
  std::istringstream in(out.str());
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  std::istringstream lattice(xyz_value(line, "Lattice"));
  std::vector<double> cell(9);
  for (double& v : cell) lattice >> v;
  EXPECT_NEAR(cell[6], 3.0, 1e-12);
}

TEST(SnapshotExport, vtk_particles_lists_points_and_radii) {
  const Snapshot s = four_particle_snapshot();
  const fs::path file = oobleck::testing::temp_dir("snapshot_export_particles") / "particles.vtk";
  oobleck::write_vtk_particles(file, s);
  const std::string text = oobleck::testing::read_text(file);
  EXPECT_EQ(text.rfind("# vtk DataFile Version 3.0\n", 0), 0u);
  EXPECT_NE(text.find("\nASCII\nDATASET POLYDATA\n"), std::string::npos);

  const auto points = read_values<double>(after_line(text, "POINTS 4 double"), 12);
  for (std::size_t i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(points[3 * i + k], s.configuration.positions[i][k]);
  const auto vertices = read_values<int>(after_line(text, "VERTICES 4 8"), 8);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(vertices[2 * i], 1);
    EXPECT_EQ(vertices[2 * i + 1], i);
  }
  EXPECT_EQ(read_values<double>(after_line(text, "radius 1 4 double"), 4), s.configuration.radii);
  EXPECT_EQ(read_values<int>(after_line(text, "contacts 1 4 int"), 4), (std::vector<int>{1, 2, 0, 1}));
  EXPECT_NE(text.find("POINT_DATA 4\nFIELD FieldData 2\nradius 1 4 double\n"), std::string::npos);
}

TEST(SnapshotExport, vtk_contact_bonds_use_the_minimum_image) {
  const Snapshot s = four_particle_snapshot();
  const fs::path file = oobleck::testing::temp_dir("snapshot_export_contacts") / "contacts.vtk";
  oobleck::write_vtk_contacts(file, s);
  const std::string text = oobleck::testing::read_text(file);

  const auto p = read_values<double>(after_line(text, "POINTS 4 double"), 12);
  const auto lines = read_values<int>(after_line(text, "LINES 2 6"), 6);
  EXPECT_EQ(lines, (std::vector<int>{2, 0, 1, 2, 2, 3}));
  auto point = [&](int k) { return Vec3(p[3 * k], p[3 * k + 1], p[3 * k + 2]); };

  // Inside the box: from x0 exactly to x1.
  EXPECT_EQ(point(0), s.configuration.positions[0]);
  EXPECT_EQ(point(1), s.configuration.positions[1]);
  // Across z: from x1 to x1 + (2, 0, 1), out of the top of the box, length √5 — not the
  // box-spanning |x3 − x1| = |(−1, 0, −9)|.
  const Vec3 x1 = s.configuration.positions[1], x3 = s.configuration.positions[3];
  const Vec3 r = s.configuration.box.minimum_image(x3 - x1, s.configuration.strain);
  EXPECT_EQ(point(2), x1);
  EXPECT_NEAR((point(3) - point(2)).norm(), r.norm(), 1e-12);
  EXPECT_NEAR((point(3) - point(2)).norm(), std::sqrt(5.0), 1e-12);
  EXPECT_GT((x3 - x1).norm(), 9.0);
  EXPECT_NEAR(point(3).x(), 7.0, 1e-12);
  EXPECT_NEAR(point(3).z(), 10.5, 1e-12);

  EXPECT_NE(text.find("CELL_DATA 2\nFIELD FieldData 4\n"), std::string::npos);
  EXPECT_EQ(read_values<double>(after_line(text, "normal_force 1 2 double"), 2), (std::vector<double>{0.25, 0.75}));
  const auto ft = read_values<double>(after_line(text, "tangential_force_magnitude 1 2 double"), 2);
  EXPECT_NEAR(ft[0], 0.1, 1e-15);
  EXPECT_NEAR(ft[1], 0.5, 1e-15);
  EXPECT_EQ(read_values<int>(after_line(text, "sliding 1 2 int"), 2), (std::vector<int>{0, 1}));
  EXPECT_EQ(read_values<double>(after_line(text, "tangential_force 3 2 double"), 6),
            (std::vector<double>{0.1, 0, 0, 0, 0.3, 0.4}));
}

TEST(SnapshotExport, export_command_validates_format_and_snapshot_index) {
  const fs::path dir = oobleck::testing::temp_dir("snapshot_export_command");
  oobleck::RunRecord record;
  record.case_toml = "# test";
  record.initial = four_particle_snapshot().configuration;
  record.initial.strain = 0;
  record.snapshots.push_back(four_particle_snapshot());
  Snapshot second = four_particle_snapshot();
  second.strain = second.configuration.strain = 0.8;
  second.contacts.pop_back();
  record.snapshots.push_back(second);
  const fs::path run_file = dir / "run.h5";
  oobleck::write_run_file(run_file, record);

  ExportOptions bad_format{run_file, dir / "bad", "pdb", std::nullopt};
  expect_input_error([&] { oobleck::command_export(bad_format); }, {"pdb", "xyz, vtk, vtp, both"});
  for (int index : {2, -1}) {
    ExportOptions bad_index{run_file, dir / "bad", "xyz", index};
    expect_input_error([&] { oobleck::command_export(bad_index); }, {std::to_string(index), "0..1"});
  }
  EXPECT_FALSE(fs::exists(dir / "bad"));

  oobleck::RunRecord empty = record;
  empty.snapshots.clear();
  const fs::path empty_file = dir / "empty.h5";
  oobleck::write_run_file(empty_file, empty);
  expect_input_error([&] { oobleck::command_export({empty_file, dir / "bad", "xyz", std::nullopt}); },
                     {"no snapshots"});

  // xyz and vtk: one trajectory with two frames, three VTK files per snapshot, three series.
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(oobleck::command_export({run_file, dir / "all", "both", std::nullopt}), 0);
  const std::string printed = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(count_lines(printed), 1 + 2 * 3 + 3) << printed;
  const std::string trajectory = oobleck::testing::read_text(dir / "all" / "trajectory.xyz");
  EXPECT_EQ(count_lines(trajectory), 2 * (2 + 4));
  EXPECT_NE(trajectory.find("Time=0.8 "), std::string::npos);
  for (int k : {0, 1})
    for (const char* part : {"particles", "contacts", "cell"}) {
      const fs::path f = dir / "all" / ("snapshot_" + std::to_string(k) + "_" + part + ".vtk");
      EXPECT_TRUE(fs::exists(f)) << f;
      EXPECT_NE(printed.find(f.string()), std::string::npos) << printed;
    }
  EXPECT_NE(oobleck::testing::read_text(dir / "all" / "snapshot_1_contacts.vtk").find("POINTS 2 double\n"), std::string::npos);

  // One snapshot in xyz: only snapshot_1.xyz, read back from the run file.
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(oobleck::command_export({run_file, dir / "one", "xyz", 1}), 0);
  EXPECT_EQ(count_lines(::testing::internal::GetCapturedStdout()), 1);
  const std::string one = oobleck::testing::read_text(dir / "one" / "snapshot_1.xyz");
  EXPECT_EQ(count_lines(one), 2 + 4);
  // Tilt 8 at strain 0.8: x − 0.8 z = 5 − 7.6 < 0, so in the sheared cell particle 1 is at x = 15.
  EXPECT_NE(one.find("\nLa 15 5 9.5 1.4 1\n"), std::string::npos) << one;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "one"), fs::directory_iterator()), 1);
}
