// `oobleck export`: the snapshots of a run file as OVITO / ParaView files (the writers are
// io/snapshot_export.hpp).
#include <fmt/format.h>

#include <iostream>

#include "oobleck/cli/commands.hpp"
#include "oobleck/io/run_record.hpp"
#include "oobleck/io/snapshot_export.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

namespace fs = std::filesystem;

namespace {

void export_xyz(const RunRecord& record, const std::vector<int>& indices, bool one, const fs::path& out_dir,
                const std::string& run_name) {
  const int count = static_cast<int>(record.snapshots.size());
  const fs::path file = out_dir / (one ? fmt::format("snapshot_{}.xyz", indices.front()) : "trajectory.xyz");
  std::vector<std::pair<const Snapshot*, std::string>> frames;
  for (int k : indices)
    frames.emplace_back(&record.snapshots[static_cast<std::size_t>(k)],
                        fmt::format("oobleck run {}, snapshot {} of 0..{}", run_name, k, count - 1));
  write_extended_xyz_file(file, frames);
  const Snapshot& first = record.snapshots[static_cast<std::size_t>(indices.front())];
  const Snapshot& last = record.snapshots[static_cast<std::size_t>(indices.back())];
  if (indices.size() == 1)
    std::cout << fmt::format("{}: extended XYZ (OVITO, ASE), snapshot {} at strain {:.6g}, {} particles\n",
                             file.string(), indices.front(), first.strain, first.configuration.size());
  else
    std::cout << fmt::format("{}: extended XYZ (OVITO, ASE), {} frames, strain {:.6g} to {:.6g}\n", file.string(),
                             indices.size(), first.strain, last.strain);
}

// Particles, contacts and cell of each snapshot in legacy (.vtk) or XML binary (.vtp) VTK, and
// with several snapshots one time collection per part (.vtk.series or .pvd, strain as time).
void export_vtk(const RunRecord& record, const std::vector<int>& indices, bool one, const fs::path& out_dir, bool xml) {
  const char* ext = xml ? "vtp" : "vtk";
  const char* kind = xml ? "XML VTK polydata, binary" : "VTK polydata";
  struct Part {
    const char* name;
    VtkPolyData (*build)(const Snapshot&);
    TimeCollection collection;
  };
  Part parts[] = {
      {"particles", particles_polydata, {}}, {"contacts", contacts_polydata, {}}, {"cell", cell_polydata, {}}};
  for (int k : indices) {
    const Snapshot& s = record.snapshots[static_cast<std::size_t>(k)];
    for (Part& part : parts) {
      const std::string name = fmt::format("snapshot_{}_{}.{}", k, part.name, ext);
      const VtkPolyData data = part.build(s);
      if (xml)
        write_vtp(out_dir / name, data);
      else
        write_vtk_legacy(out_dir / name, data);
      part.collection.emplace_back(s.strain, name);
      const std::string what = part.name == std::string("particles") ? fmt::format("{} particles", data.points.size())
                               : part.name == std::string("contacts")
                                   ? fmt::format("{} contact bonds", data.lines.size())
                                   : std::string("the Lees-Edwards cell");
      std::cout << fmt::format("{}: {} (ParaView), {} at strain {:.6g}\n", (out_dir / name).string(), kind, what,
                               s.strain);
    }
  }
  if (one) return;
  for (const Part& part : parts) {
    const fs::path file = out_dir / fmt::format("{}.{}", part.name, xml ? "pvd" : "vtk.series");
    if (xml)
      write_pvd(file, part.collection);
    else
      write_vtk_series(file, part.collection);
    std::cout << fmt::format("{}: ParaView time collection of the {} files, {} snapshots, strain as time\n",
                             file.string(), part.name, part.collection.size());
  }
}

}  // namespace

int command_export(const ExportOptions& o) {
  const bool xyz = o.format == "xyz" || o.format == "both" || o.format == "all";
  const bool vtk = o.format == "vtk" || o.format == "both", vtp = o.format == "vtp" || o.format == "all";
  if (!xyz && !vtk && !vtp)
    throw InputError(
        fmt::format("--format = '{}' is not supported (accepted: xyz, vtk, vtp, both = xyz and vtk, "
                    "all = xyz and vtp)",
                    o.format));
  const RunRecord record = read_run_file(o.run_file);
  const int count = static_cast<int>(record.snapshots.size());
  if (count == 0)
    throw InputError(
        o.run_file, 0,
        "the run file has no snapshots to export (they are recorded every run.snapshot_interval of strain)");
  if (o.snapshot && (*o.snapshot < 0 || *o.snapshot >= count))
    throw InputError(o.run_file, 0,
                     fmt::format("--snapshot = {} is out of range (accepted: 0..{})", *o.snapshot, count - 1));

  const fs::path out_dir = o.out_dir.empty() ? o.run_file.parent_path() / "export" : o.out_dir;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir))
    throw InputError(out_dir, 0, "cannot create the output directory" + (ec ? ": " + ec.message() : std::string()));

  std::vector<int> indices;
  if (o.snapshot)
    indices.push_back(*o.snapshot);
  else
    for (int k = 0; k < count; ++k) indices.push_back(k);
  const std::string run_name = record.parameters.name.empty() ? o.run_file.filename().string() : record.parameters.name;
  const bool one = o.snapshot.has_value();
  if (xyz) export_xyz(record, indices, one, out_dir, run_name);
  if (vtk) export_vtk(record, indices, one, out_dir, false);
  if (vtp) export_vtk(record, indices, one, out_dir, true);
  std::cout << std::flush;
  return 0;
}

}  // namespace oobleck
