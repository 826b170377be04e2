// `oobleck export`: the snapshots of a run file as OVITO / ParaView files (the writers are
// io/snapshot_export.hpp).
#include <iostream>

#include <fmt/format.h>

#include "oobleck/app/commands.hpp"
#include "oobleck/io/run_record.hpp"
#include "oobleck/io/snapshot_export.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

namespace fs = std::filesystem;

int command_export(const ExportOptions& o) {
  if (o.format != "xyz" && o.format != "vtk" && o.format != "both")
    throw InputError(fmt::format("--format = '{}' is not supported (accepted: xyz, vtk, both)", o.format));
  const RunRecord record = read_run_file(o.run_file);
  const int count = static_cast<int>(record.snapshots.size());
  if (count == 0)
    throw InputError(o.run_file, 0,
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

  if (o.format == "xyz" || o.format == "both") {
    const fs::path file = out_dir / (o.snapshot ? fmt::format("snapshot_{}.xyz", *o.snapshot) : "trajectory.xyz");
    std::vector<std::pair<const Snapshot*, std::string>> frames;
    for (int k : indices)
      frames.emplace_back(&record.snapshots[static_cast<std::size_t>(k)],
                          fmt::format("oobleck run {}, snapshot {} of 0..{}", run_name, k, count - 1));
    write_extended_xyz_file(file, frames);
    const Snapshot& first = record.snapshots[static_cast<std::size_t>(indices.front())];
    const Snapshot& last = record.snapshots[static_cast<std::size_t>(indices.back())];
    if (indices.size() == 1)
      std::cout << fmt::format("{}: extended XYZ (OVITO), snapshot {} at strain {:.6g}, {} particles\n",
                               file.string(), indices.front(), first.strain, first.configuration.size());
    else
      std::cout << fmt::format("{}: extended XYZ (OVITO), {} frames, strain {:.6g} to {:.6g}\n", file.string(),
                               indices.size(), first.strain, last.strain);
  }
  if (o.format == "vtk" || o.format == "both") {
    for (int k : indices) {
      const Snapshot& s = record.snapshots[static_cast<std::size_t>(k)];
      const fs::path particles = out_dir / fmt::format("snapshot_{}_particles.vtk", k);
      const fs::path contacts = out_dir / fmt::format("snapshot_{}_contacts.vtk", k);
      write_vtk_particles(particles, s);
      std::cout << fmt::format("{}: VTK polydata (ParaView), {} particles at strain {:.6g}\n", particles.string(),
                               s.configuration.size(), s.strain);
      write_vtk_contacts(contacts, s);
      std::cout << fmt::format("{}: VTK polydata (ParaView), {} contact bonds at strain {:.6g}\n", contacts.string(),
                               s.contacts.size(), s.strain);
    }
  }
  std::cout << std::flush;
  return 0;
}

}  // namespace oobleck
