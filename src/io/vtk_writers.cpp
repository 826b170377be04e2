// The VTK writers of io/snapshot_export.hpp: legacy ASCII, XML binary (.vtp) and the time
// collections (.pvd, .vtk.series).
#include <fmt/format.h>

#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "oobleck/io/snapshot_export.hpp"
#include "oobleck/util/errors.hpp"
#include "print_to.hpp"

namespace oobleck {

namespace fs = std::filesystem;

namespace {

std::ofstream open_output(const fs::path& file) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(file, 0, "cannot open the file for writing");
  return out;
}

void finish_output(std::ofstream& out, const fs::path& file) {
  out.flush();
  if (!out) throw InputError(file, 0, "writing the file failed");
}

std::size_t tuples(const VtkArray& a) {
  return (a.integer ? a.integers.size() : a.reals.size()) / static_cast<std::size_t>(a.components);
}

// A legacy FIELD block: "name components tuples type", then one line per tuple.
void write_legacy_field(std::ostream& out, const std::vector<VtkArray>& arrays) {
  print_to(out, "FIELD FieldData {}\n", arrays.size());
  for (const VtkArray& a : arrays) {
    const std::size_t n = tuples(a), m = static_cast<std::size_t>(a.components);
    print_to(out, "{} {} {} {}\n", a.name, a.components, n, a.integer ? "int" : "double");
    for (std::size_t t = 0; t < n; ++t)
      for (std::size_t k = 0; k < m; ++k) {
        if (a.integer)
          print_to(out, "{}", a.integers[t * m + k]);
        else
          print_to(out, "{}", a.reals[t * m + k]);
        out << (k + 1 < m ? " " : "\n");
      }
  }
}

void write_legacy_cells(std::ostream& out, const char* keyword, const std::vector<std::vector<std::int64_t>>& cells) {
  if (cells.empty()) return;
  std::size_t size = 0;
  for (const auto& c : cells) size += 1 + c.size();
  print_to(out, "{} {} {}\n", keyword, cells.size(), size);
  for (const auto& c : cells) {
    print_to(out, "{}", c.size());
    for (std::int64_t p : c) print_to(out, " {}", p);
    print_to(out, "\n");
  }
}

// The appended block of a .vtp: arrays one after another, each a UInt64 byte count and its bytes.
class AppendedData {
 public:
  template <class T>
  std::size_t add(const std::vector<T>& values) {
    const std::size_t offset = bytes_.size();
    const std::uint64_t count = values.size() * sizeof(T);
    append(&count, sizeof count);
    if (count) append(values.data(), count);
    return offset;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  void append(const void* p, std::size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  std::string bytes_;
};

void xml_data_array(std::ostream& out, AppendedData& block, const VtkArray& a, bool field) {
  const std::size_t offset = a.integer ? block.add(a.integers) : block.add(a.reals);
  print_to(out, "<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\"{} format=\"appended\" offset=\"{}\"/>\n",
           a.integer ? "Int32" : "Float64", a.name, a.components,
           field ? fmt::format(" NumberOfTuples=\"{}\"", tuples(a)) : "", offset);
}

void xml_cells(std::ostream& out, AppendedData& block, const char* tag,
               const std::vector<std::vector<std::int64_t>>& cells) {
  std::vector<std::int64_t> connectivity, offsets;
  for (const auto& c : cells) {
    connectivity.insert(connectivity.end(), c.begin(), c.end());
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
  }
  print_to(out, "<{}>\n", tag);
  print_to(out, "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"appended\" offset=\"{}\"/>\n",
           block.add(connectivity));
  print_to(out, "<DataArray type=\"Int64\" Name=\"offsets\" format=\"appended\" offset=\"{}\"/>\n", block.add(offsets));
  print_to(out, "</{}>\n", tag);
}

void write_collection_file(const fs::path& file, const std::string& text) {
  std::ofstream out = open_output(file);
  out << text;
  finish_output(out, file);
}

}  // namespace

void write_vtk_legacy(const fs::path& file, const VtkPolyData& d) {
  std::ofstream out = open_output(file);
  print_to(out, "# vtk DataFile Version 3.0\n{}\nASCII\nDATASET POLYDATA\n", d.title.substr(0, 255));
  if (!d.field_data.empty()) write_legacy_field(out, d.field_data);
  print_to(out, "POINTS {} double\n", d.points.size());
  for (const Vec3& x : d.points) print_to(out, "{} {} {}\n", x.x(), x.y(), x.z());
  write_legacy_cells(out, "VERTICES", d.vertices);
  write_legacy_cells(out, "LINES", d.lines);
  // Attribute arrays as FIELD arrays: every VTK legacy reader loads all of them (several
  // SCALARS sections would be read only up to the first by readers without ReadAllScalars).
  if (!d.point_data.empty() && !d.points.empty()) {
    print_to(out, "POINT_DATA {}\n", d.points.size());
    write_legacy_field(out, d.point_data);
  }
  const std::size_t cells = d.vertices.size() + d.lines.size();
  if (!d.cell_data.empty() && cells > 0) {
    print_to(out, "CELL_DATA {}\n", cells);
    write_legacy_field(out, d.cell_data);
  }
  finish_output(out, file);
}

void write_vtp(const fs::path& file, const VtkPolyData& d) {
  AppendedData block;
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\"?>\n";  // (the title is for legacy files: VTK's XML has no place for one)
  print_to(xml, "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"{}\" header_type=\"UInt64\">\n<PolyData>\n",
           std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian");
  xml << "<FieldData>\n";
  for (const VtkArray& a : d.field_data) xml_data_array(xml, block, a, true);
  xml << "</FieldData>\n";
  print_to(xml,
           "<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" "
           "NumberOfPolys=\"0\">\n",
           d.points.size(), d.vertices.size(), d.lines.size());
  xml << "<PointData>\n";
  for (const VtkArray& a : d.point_data) xml_data_array(xml, block, a, false);
  xml << "</PointData>\n<CellData>\n";
  // VTK orders polydata cells verts, lines, strips, polys: so do the cell arrays.
  for (const VtkArray& a : d.cell_data) xml_data_array(xml, block, a, false);
  xml << "</CellData>\n<Points>\n";
  std::vector<double> points;
  for (const Vec3& x : d.points) points.insert(points.end(), {x.x(), x.y(), x.z()});
  print_to(xml, "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"appended\" offset=\"{}\"/>\n",
           block.add(points));
  xml << "</Points>\n";
  xml_cells(xml, block, "Verts", d.vertices);
  xml_cells(xml, block, "Lines", d.lines);
  xml << "</Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">\n_";
  std::ofstream out = open_output(file);
  out << xml.str() << block.bytes() << "\n</AppendedData>\n</VTKFile>\n";
  finish_output(out, file);
}

void write_pvd(const fs::path& file, const TimeCollection& entries) {
  std::string text = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n<Collection>\n";
  for (const auto& [strain, name] : entries)
    text += fmt::format("<DataSet timestep=\"{}\" part=\"0\" file=\"{}\"/>\n", strain, name);
  text += "</Collection>\n</VTKFile>\n";
  write_collection_file(file, text);
}

void write_vtk_series(const fs::path& file, const TimeCollection& entries) {
  std::string text = "{\n  \"file-series-version\": \"1.0\",\n  \"files\": [\n";
  for (std::size_t k = 0; k < entries.size(); ++k)
    text += fmt::format("    {{\"name\": \"{}\", \"time\": {}}}{}\n", entries[k].second, entries[k].first,
                        k + 1 < entries.size() ? "," : "");
  text += "  ]\n}\n";
  write_collection_file(file, text);
}

}  // namespace oobleck
