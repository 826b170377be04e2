// The visualization formats beyond the basics: positions wrapped into the sheared cell, species
// ASE reads, per-particle motion and stress, the Lees-Edwards cell, XML binary VTK (.vtp, read
// back here by a small reader of its appended block) and the time collections (.pvd, .series).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "oobleck/cli/commands.hpp"  // command_export
#include "oobleck/io/run_record.hpp"
#include "oobleck/io/snapshot_export.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using oobleck::ContactRecord;
using oobleck::Mat3;
using oobleck::Snapshot;
using oobleck::Vec3;

namespace {

// 10×10×10 box at strain 0.3 (tilt 3): particle 1 at (1, 5, 9.5) has x − 0.3 z = −1.85 < 0, so
// in the sheared cell it sits at x = 11; the others are inside already. Contact 0-1 crosses x.
Snapshot sheared_snapshot(bool with_motion) {
  Snapshot s;
  s.strain = s.configuration.strain = 0.3;
  s.time = 0.6;
  s.configuration.box = oobleck::Box(10, 10, 10);
  s.configuration.positions = {Vec3(9.5, 5, 9.0), Vec3(1, 5, 9.5), Vec3(5, 2, 3)};
  s.configuration.radii = {1.0, 1.4, 1.0};
  s.contacts.push_back(ContactRecord{0, 1, 0.5, Vec3(0.1, 0, 0), Vec3(0, 0, 0), false});
  if (with_motion)
    for (int i = 0; i < 3; ++i) {
      s.velocities.emplace_back(0.1 * i, -0.2, 0.3);
      s.angular_velocities.emplace_back(0, 0.5 * i, 0);
      Mat3 m;
      m << 1, 2, 3 + i, 2, 5, 6, 3 + i, 6, 9;
      s.particle_stress.push_back(m);
    }
  return s;
}

// One array of a .vtp: its type, name, components and raw bytes from the appended block.
struct VtpArray {
  std::string type, name;
  int components = 1;
  std::string bytes;
  template <class T>
  std::vector<T> values() const {
    std::vector<T> v(bytes.size() / sizeof(T));
    std::memcpy(v.data(), bytes.data(), bytes.size());
    return v;
  }
};

// The DataArrays of a .vtp written with format="appended", header_type UInt64, raw encoding,
// keyed by "Section/Name" (Points/ has no name: "Points/").
std::map<std::string, VtpArray> read_vtp(const fs::path& file) {
  const std::string text = oobleck::testing::read_text(file);
  const std::string marker = "<AppendedData encoding=\"raw\">\n_";
  const std::size_t at = text.find(marker);
  EXPECT_NE(at, std::string::npos) << "no raw appended block";
  const std::string head = text.substr(0, at), block = text.substr(at + marker.size());
  EXPECT_NE(head.find("header_type=\"UInt64\""), std::string::npos);
  EXPECT_NE(head.find("byte_order=\"LittleEndian\""), std::string::npos);
  std::map<std::string, VtpArray> arrays;
  const std::regex section_or_array(R"(<(FieldData|PointData|CellData|Points|Verts|Lines)>|<DataArray ([^>]*)/>)");
  const std::regex attribute(R"re((\w+)="([^"]*)")re");
  std::string section;
  for (auto it = std::sregex_iterator(head.begin(), head.end(), section_or_array); it != std::sregex_iterator(); ++it) {
    if ((*it)[1].matched) {
      section = (*it)[1];
      continue;
    }
    std::map<std::string, std::string> attrs;
    const std::string list = (*it)[2];
    for (auto a = std::sregex_iterator(list.begin(), list.end(), attribute); a != std::sregex_iterator(); ++a)
      attrs[(*a)[1]] = (*a)[2];
    VtpArray array{attrs["type"], attrs["Name"],
                   attrs.count("NumberOfComponents") ? std::stoi(attrs["NumberOfComponents"]) : 1, ""};
    EXPECT_EQ(attrs["format"], "appended");
    const std::size_t offset = std::stoul(attrs["offset"]);
    std::uint64_t count = 0;
    EXPECT_LE(offset + sizeof count, block.size());
    std::memcpy(&count, block.data() + offset, sizeof count);
    EXPECT_LE(offset + sizeof count + count, block.size());
    array.bytes = block.substr(offset + sizeof count, count);
    arrays[section + "/" + array.name] = array;
  }
  EXPECT_NE(text.find("\n</AppendedData>\n</VTKFile>\n", at), std::string::npos);
  return arrays;
}

std::string xyz_header(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  return line;
}

}  // namespace

TEST(SnapshotExportFormats, positions_are_wrapped_into_the_sheared_cell) {
  const Snapshot s = sheared_snapshot(false);
  const auto p = oobleck::sheared_cell_positions(s.configuration);
  EXPECT_EQ(p[0], s.configuration.positions[0]);  // inside already: unchanged, bit for bit
  EXPECT_NEAR(p[1].x(), 11.0, 1e-12);
  EXPECT_EQ(p[1].z(), 9.5);
  for (const Vec3& x : p) {
    const double u = x.x() - 0.3 * x.z();
    EXPECT_GE(u, 0);
    EXPECT_LT(u, 10);
  }
  std::ostringstream out;
  oobleck::write_extended_xyz(out, s, "");
  EXPECT_NE(out.str().find("\nLa 11 5 9.5 1.4 1\n"), std::string::npos) << out.str();
}

TEST(SnapshotExportFormats, species_are_element_symbols_ase_accepts) {
  const Snapshot s = sheared_snapshot(false);
  EXPECT_EQ(oobleck::species_labels(s.configuration), (std::vector<std::string>{"Si", "La", "Si"}));
  oobleck::Configuration mono = s.configuration;
  mono.radii = {1, 1, 1};
  EXPECT_EQ(oobleck::species_labels(mono), (std::vector<std::string>{"Si", "Si", "Si"}));
}

TEST(SnapshotExportFormats, xyz_carries_velocities_and_angular_velocities_when_recorded) {
  const Snapshot s = sheared_snapshot(true);
  std::ostringstream out;
  oobleck::write_extended_xyz(out, s, "");
  EXPECT_NE(xyz_header(out.str()).find("Properties=species:S:1:pos:R:3:radius:R:1:contacts:I:1:velo:R:3:"
                                       "angular_velocity:R:3 "),
            std::string::npos)
      << out.str();
  EXPECT_NE(out.str().find("\nSi 5 2 3 1 0 0.2 -0.2 0.3 0 1 0\n"), std::string::npos) << out.str();
}

TEST(SnapshotExportFormats, vtp_holds_the_same_arrays_as_the_legacy_file_in_binary) {
  const Snapshot s = sheared_snapshot(true);
  const fs::path dir = oobleck::testing::temp_dir("snapshot_export_vtp");
  oobleck::write_vtp(dir / "particles.vtp", oobleck::particles_polydata(s));
  const auto a = read_vtp(dir / "particles.vtp");
  const auto points = a.at("Points/").values<double>();
  const auto wrapped = oobleck::sheared_cell_positions(s.configuration);
  ASSERT_EQ(points.size(), 9u);
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(points[3 * i + k], wrapped[i][k]);
  EXPECT_EQ(a.at("PointData/radius").values<double>(), s.configuration.radii);
  EXPECT_EQ(a.at("PointData/contacts").type, "Int32");
  EXPECT_EQ(a.at("PointData/contacts").values<std::int32_t>(), (std::vector<std::int32_t>{1, 1, 0}));
  EXPECT_EQ(a.at("PointData/velocity").components, 3);
  EXPECT_EQ(a.at("PointData/velocity").values<double>()[3], 0.1);
  EXPECT_EQ(a.at("PointData/stress").components, 9);
  const auto stress = a.at("PointData/stress").values<double>();
  ASSERT_EQ(stress.size(), 27u);
  EXPECT_EQ(stress[9 + 2], 4.0);  // particle 1, xz
  EXPECT_EQ(a.at("Verts/connectivity").values<std::int64_t>(), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(a.at("Verts/offsets").values<std::int64_t>(), (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(a.at("FieldData/strain").values<double>(), (std::vector<double>{0.3}));
  const auto cell = a.at("FieldData/cell_vectors").values<double>();
  EXPECT_EQ(cell.size(), 9u);
  EXPECT_NEAR(cell[6], 3.0, 1e-12);  // c = (tilt, 0, Lz)
  EXPECT_EQ(cell[8], 10.0);

  oobleck::write_vtp(dir / "contacts.vtp", oobleck::contacts_polydata(s));
  const auto c = read_vtp(dir / "contacts.vtp");
  EXPECT_EQ(c.at("Lines/connectivity").values<std::int64_t>(), (std::vector<std::int64_t>{0, 1}));
  EXPECT_EQ(c.at("CellData/normal_force").values<double>(), (std::vector<double>{0.5}));
  const auto ends = c.at("Points/").values<double>();
  // From x0 = (9.5, 5, 9) to x0 + r with r the minimum image of x1 − x0: (1.5, 0, 0.5).
  EXPECT_NEAR(ends[3] - ends[0], 1.5, 1e-12);
  EXPECT_NEAR(ends[5] - ends[2], 0.5, 1e-12);
}

TEST(SnapshotExportFormats, the_cell_is_the_sheared_parallelepiped) {
  const oobleck::VtkPolyData cell = oobleck::cell_polydata(sheared_snapshot(false));
  ASSERT_EQ(cell.points.size(), 8u);
  ASSERT_EQ(cell.lines.size(), 12u);
  EXPECT_NEAR((cell.points[4] - Vec3(3, 0, 10)).norm(), 0, 1e-12);    // c
  EXPECT_NEAR((cell.points[7] - Vec3(13, 10, 10)).norm(), 0, 1e-12);  // a + b + c
  for (const auto& edge : cell.lines) {
    const double length = (cell.points[edge[1]] - cell.points[edge[0]]).norm();
    EXPECT_TRUE(std::abs(length - 10) < 1e-12 || std::abs(length - std::sqrt(109.0)) < 1e-12) << length;
  }
  const fs::path dir = oobleck::testing::temp_dir("snapshot_export_cell");
  oobleck::write_vtk_legacy(dir / "cell.vtk", cell);
  const std::string text = oobleck::testing::read_text(dir / "cell.vtk");
  EXPECT_NE(text.find("\nLINES 12 36\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\ncell_vectors 9 1 double\n10 0 0 0 10 0 3 0 10\n"), std::string::npos) << text;
}

TEST(SnapshotExportFormats, the_collections_list_every_snapshot_with_its_strain) {
  const fs::path dir = oobleck::testing::temp_dir("snapshot_export_collections");
  oobleck::RunRecord record;
  record.case_toml = "# test";
  record.initial = sheared_snapshot(true).configuration;
  record.initial.strain = 0;
  for (double strain : {0.0, 0.25, 0.5}) {
    Snapshot s = sheared_snapshot(true);
    s.strain = s.configuration.strain = strain;
    record.snapshots.push_back(s);
  }
  const fs::path run_file = dir / "run.h5";
  oobleck::write_run_file(run_file, record);
  const oobleck::RunRecord back = oobleck::read_run_file(run_file);
  ASSERT_EQ(back.snapshots.size(), 3u);
  EXPECT_EQ(back.snapshots[2].velocities, record.snapshots[2].velocities);  // round trip, exact
  EXPECT_EQ(back.snapshots[2].angular_velocities, record.snapshots[2].angular_velocities);
  EXPECT_EQ(back.snapshots[2].particle_stress, record.snapshots[2].particle_stress);

  ::testing::internal::CaptureStdout();
  ASSERT_EQ(oobleck::command_export({run_file, dir / "x", "all", std::nullopt}), 0);
  ::testing::internal::GetCapturedStdout();
  for (const char* part : {"particles", "contacts", "cell"}) {
    const std::string pvd = oobleck::testing::read_text(dir / "x" / (std::string(part) + ".pvd"));
    const std::regex dataset(R"re(<DataSet timestep="([^"]+)" part="0" file="([^"]+)"/>)re");
    std::vector<std::pair<double, std::string>> listed;
    for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), dataset); it != std::sregex_iterator(); ++it)
      listed.emplace_back(std::stod((*it)[1]), (*it)[2]);
    ASSERT_EQ(listed.size(), 3u) << pvd;
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(listed[k].first, record.snapshots[k].strain);
      EXPECT_EQ(listed[k].second, "snapshot_" + std::to_string(k) + "_" + part + ".vtp");
      EXPECT_TRUE(fs::exists(dir / "x" / listed[k].second));
    }
  }
  EXPECT_FALSE(fs::exists(dir / "x" / "particles.vtk.series"));

  // Legacy files: the same list as ParaView's JSON file series.
  ::testing::internal::CaptureStdout();
  ASSERT_EQ(oobleck::command_export({run_file, dir / "v", "vtk", std::nullopt}), 0);
  ::testing::internal::GetCapturedStdout();
  const std::string series = oobleck::testing::read_text(dir / "v" / "contacts.vtk.series");
  EXPECT_NE(series.find("\"file-series-version\": \"1.0\""), std::string::npos) << series;
  for (int k = 0; k < 3; ++k)
    EXPECT_NE(series.find(fmt::format("{{\"name\": \"snapshot_{}_contacts.vtk\", \"time\": {}}}", k,
                                      record.snapshots[k].strain)),
              std::string::npos)
        << series;
}
