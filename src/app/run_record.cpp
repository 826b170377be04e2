#include "oobleck/app/run_record.hpp"

#include <unistd.h>

#include <cmath>
#include <variant>

#include <fmt/format.h>

#include "oobleck/io/configuration_io.hpp"
#include "oobleck/io/hdf5.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

namespace fs = std::filesystem;

void TimeSeries::add_column(const std::string& name, const std::string& units) {
  if (columns_.count(name)) return;
  names_.push_back(name);
  columns_[name].assign(rows_, std::nan(""));
  units_[name] = units;
}

void TimeSeries::append(const std::map<std::string, double>& row) {
  for (const auto& n : names_) {
    auto it = row.find(n);
    columns_[n].push_back(it == row.end() ? std::nan("") : it->second);
  }
  ++rows_;
}

void TimeSeries::truncate(std::size_t rows) {
  if (rows >= rows_) return;
  for (auto& [n, c] : columns_) c.resize(rows);
  rows_ = rows;
}

double TimeSeries::mean_since(const std::string& name, double from) const {
  const auto& strain = column("strain");
  const auto& v = column(name);
  double sum = 0;
  long count = 0;
  for (std::size_t k = 0; k < rows_; ++k)
    if (strain[k] >= from - 1e-12 && std::isfinite(v[k])) sum += v[k], ++count;
  return count ? sum / count : std::nan("");
}

namespace {

void write_stats(hdf5::Group& g, const IntegratorStats& s) {
  g.write_attribute("steps", s.steps);
  g.write_attribute("rhs_evals", s.rhs_evals);
  g.write_attribute("newton_iters", s.newton_iters);
  g.write_attribute("nonlinear_fails", s.nonlinear_fails);
  g.write_attribute("error_test_fails", s.error_test_fails);
  g.write_attribute("linear_setups", s.linear_setups);
  g.write_attribute("newton_refreshes", s.newton_refreshes);
  g.write_attribute("events", s.root_events);
  g.write_attribute("reinits", s.reinits);
  g.write_attribute("rebuilds", s.rebuilds);
  g.write_attribute("wall_seconds", s.wall_seconds);
  g.write_attribute("assembly_seconds", s.assembly_seconds);
  g.write_attribute("factorization_seconds", s.factorization_seconds);
  g.write_attribute("solve_seconds", s.solve_seconds);
  g.write_attribute("factorizations", s.factorizations);
  g.write_attribute("pcg_iterations", s.pcg_iterations);
  g.write_attribute("newton_setup_seconds", s.newton_setup_seconds);
  g.write_attribute("newton_factorization_seconds", s.newton_factorization_seconds);
  g.write_attribute("newton_solve_seconds", s.newton_solve_seconds);
  g.write_attribute("newton_factorizations", s.newton_factorizations);
  g.write_attribute("gmres_iterations", s.gmres_iterations);
}

IntegratorStats read_stats(const hdf5::Group& g) {
  IntegratorStats s;
  auto get = [&](const char* n) { return g.has_attribute(n) ? g.read_attribute_int64(n) : 0; };
  s.steps = get("steps");
  s.rhs_evals = get("rhs_evals");
  s.newton_iters = get("newton_iters");
  s.nonlinear_fails = get("nonlinear_fails");
  s.error_test_fails = get("error_test_fails");
  s.linear_setups = get("linear_setups");
  s.newton_refreshes = get("newton_refreshes");
  s.root_events = get("events");
  s.reinits = get("reinits");
  s.rebuilds = get("rebuilds");
  auto real = [&](const char* n) { return g.has_attribute(n) ? g.read_attribute_double(n) : 0.0; };
  s.wall_seconds = real("wall_seconds");
  s.assembly_seconds = real("assembly_seconds");
  s.factorization_seconds = real("factorization_seconds");
  s.solve_seconds = real("solve_seconds");
  s.factorizations = get("factorizations");
  s.pcg_iterations = get("pcg_iterations");
  s.newton_setup_seconds = real("newton_setup_seconds");
  s.newton_factorization_seconds = real("newton_factorization_seconds");
  s.newton_solve_seconds = real("newton_solve_seconds");
  s.newton_factorizations = get("newton_factorizations");
  s.gmres_iterations = get("gmres_iterations");
  return s;
}

// H values per pair (attribute history_size); files before contact laws had "stretches"
// (n × 3, H = 3) under "stretch_pair_ids".
void write_history(hdf5::Group& g, const ContactHistory& h) {
  std::vector<std::int64_t> ids;
  for (const PairId id : h.ids) ids.push_back(static_cast<std::int64_t>(id));
  g.write_attribute("history_size", static_cast<std::int64_t>(h.size));
  g.write("history_pair_ids", ids);
  g.write("history", h.values).write_attribute("units", "a1");
}

ContactHistory read_history(const hdf5::Group& g) {
  ContactHistory h;
  if (!g.has_attribute("history_size")) {
    const auto ids = g.read_int64s("stretch_pair_ids");
    const auto xs = g.read_vec3s("stretches");
    for (std::size_t k = 0; k < ids.size(); ++k) h.add(static_cast<PairId>(ids[k]), xs[k].data());
    return h;
  }
  h.size = static_cast<std::size_t>(g.read_attribute_int64("history_size"));
  const auto ids = g.read_int64s("history_pair_ids");
  h.values = g.read_doubles("history");
  if (h.values.size() != h.size * ids.size())
    throw hdf5::Error({}, "checkpoint/history",
                      fmt::format("{} values, not {} per pair id", h.values.size(), h.size));
  for (const auto id : ids) h.ids.push_back(static_cast<PairId>(id));
  return h;
}

}  // namespace

void write_run_file(const fs::path& file, const RunRecord& r) {
  const fs::path tmp = file.string() + fmt::format(".tmp{}", ::getpid());
  {
    hdf5::File f = hdf5::File::create(tmp);
    f.write_attribute("format", "oobleck-run-1");
    f.write_attribute("version", r.version);
    f.write_attribute("status", r.status);
    f.write_attribute("start_strain", r.start_strain);
    f.write_attribute("end_strain", r.end_strain);
    if (!r.diagnosis.empty()) f.write_attribute("diagnosis", r.diagnosis);
    hdf5::Group params = f.group("parameters");
    for (const auto& [key, value] : flatten(r.parameters))
      std::visit([&](const auto& v) { params.write_attribute(key, v); }, value);
    params.write_attribute("case_toml", r.case_toml);
    hdf5::Group initial = f.group("initial");
    write_configuration(initial, r.initial);
    hdf5::Group ts = f.group("timeseries");
    for (const auto& name : r.series.names()) {
      hdf5::Dataset d = ts.write(name, r.series.column(name));
      d.write_attribute("units", r.series.units(name));
    }
    hdf5::Group snaps = f.group("snapshots");
    for (std::size_t k = 0; k < r.snapshots.size(); ++k) {
      const Snapshot& s = r.snapshots[k];
      hdf5::Group g = snaps.group(std::to_string(k));
      g.write_attribute("strain", s.strain);
      g.write_attribute("time", s.time);
      write_configuration(g, s.configuration);
      g.write("positions", s.configuration.positions);
      g.write("radii", s.configuration.radii);
      std::vector<std::int32_t> pi, pj, sliding;
      std::vector<double> fn;
      std::vector<Vec3> ft, xi;
      for (const auto& c : s.contacts) {
        pi.push_back(c.i), pj.push_back(c.j), fn.push_back(c.normal_force), ft.push_back(c.tangential_force);
        xi.push_back(c.stretch), sliding.push_back(c.sliding ? 1 : 0);
      }
      hdf5::Group cg = g.group("contacts");
      cg.write("i", pi);
      cg.write("j", pj);
      cg.write("normal_force", fn).write_attribute("units", "F_R*");
      cg.write("tangential_force", ft).write_attribute("units", "F_R*");
      cg.write("stretch", xi).write_attribute("units", "a1");
      cg.write("sliding", sliding);
    }
    if (r.checkpoint) {
      const Checkpoint& c = *r.checkpoint;
      hdf5::Group g = f.group("checkpoint");
      g.write_attribute("strain", c.strain);
      g.write_attribute("time", c.time);
      g.write_attribute("rows", static_cast<std::int64_t>(c.rows));
      g.write_attribute("snapshots", static_cast<std::int64_t>(c.snapshots));
      g.write_attribute("next_output", c.next_output);
      g.write_attribute("next_snapshot", c.next_snapshot);
      g.write_attribute("next_checkpoint", c.next_checkpoint);
      write_configuration(g, c.configuration);
      write_history(g, c.history);
      std::vector<std::int64_t> mid;
      std::vector<std::int32_t> mode;
      for (const auto& [id, m] : c.modes) mid.push_back(static_cast<std::int64_t>(id)), mode.push_back(static_cast<int>(m));
      g.write("mode_pair_ids", mid);
      g.write("modes", mode);
      hdf5::Group sg = g.group("stats");
      write_stats(sg, c.stats);
    }
    hdf5::Group st = f.group("stats");
    write_stats(st, r.stats);
    f.flush();
  }
  fs::rename(tmp, file);  // atomic on POSIX: readers see the old or the new file, never half
}

RunRecord read_run_file(const fs::path& file) {
  if (!fs::exists(file)) throw InputError(file, 0, "run file not found");
  RunRecord r;
  try {
    hdf5::File f = hdf5::File::open_read_only(file);
    if (!f.has_attribute("format") || f.read_attribute_string("format") != "oobleck-run-1")
      throw InputError(file, 0, "not an oobleck run file (format attribute 'oobleck-run-1' missing)");
    r.version = f.read_attribute_string("version");
    r.status = f.read_attribute_string("status");
    r.start_strain = f.read_attribute_double("start_strain");
    r.end_strain = f.read_attribute_double("end_strain");
    if (f.has_attribute("diagnosis")) r.diagnosis = f.read_attribute_string("diagnosis");
    const hdf5::Group params = f.open_group("parameters");
    r.case_toml = params.read_attribute_string("case_toml");
    r.initial = read_configuration(f.open_group("initial"));
    const hdf5::Group ts = f.open_group("timeseries");
    std::map<std::string, std::vector<double>> cols;
    std::vector<std::string> order;
    for (const auto& name : ts.child_names()) {
      const hdf5::Dataset d = ts.dataset(name);
      r.series.add_column(name, d.has_attribute("units") ? d.read_attribute_string("units") : "");
      cols[name] = d.read_doubles();
    }
    const std::size_t rows = cols.count("strain") ? cols["strain"].size() : 0;
    for (std::size_t k = 0; k < rows; ++k) {
      std::map<std::string, double> row;
      for (auto& [n, c] : cols) row[n] = k < c.size() ? c[k] : std::nan("");
      r.series.append(row);
    }
    const hdf5::Group snaps = f.open_group("snapshots");
    const auto names = snaps.child_names();
    r.snapshots.resize(names.size());
    for (const auto& name : names) {
      const std::size_t k = std::stoul(name);
      if (k >= r.snapshots.size()) continue;
      const hdf5::Group g = snaps.open_group(name);
      Snapshot& s = r.snapshots[k];
      s.strain = g.read_attribute_double("strain");
      s.time = g.read_attribute_double("time");
      s.configuration = read_configuration(g);
      const hdf5::Group cg = g.open_group("contacts");
      const auto pi = cg.read_int32s("i"), pj = cg.read_int32s("j"), sl = cg.read_int32s("sliding");
      const auto fn = cg.read_doubles("normal_force");
      const auto ft = cg.read_vec3s("tangential_force"), xi = cg.read_vec3s("stretch");
      for (std::size_t c = 0; c < pi.size(); ++c) s.contacts.push_back({pi[c], pj[c], fn[c], ft[c], xi[c], sl[c] != 0});
    }
    if (f.exists("checkpoint")) {
      const hdf5::Group g = f.open_group("checkpoint");
      Checkpoint c;
      c.strain = g.read_attribute_double("strain");
      c.time = g.read_attribute_double("time");
      c.rows = static_cast<std::size_t>(g.read_attribute_int64("rows"));
      c.snapshots = static_cast<std::size_t>(g.read_attribute_int64("snapshots"));
      c.next_output = g.read_attribute_int64("next_output");
      c.next_snapshot = g.read_attribute_int64("next_snapshot");
      c.next_checkpoint = g.read_attribute_int64("next_checkpoint");
      c.configuration = read_configuration(g);
      c.history = read_history(g);
      const auto mids = g.read_int64s("mode_pair_ids");
      const auto modes = g.read_int32s("modes");
      for (std::size_t k = 0; k < mids.size(); ++k)
        c.modes.emplace_back(static_cast<PairId>(mids[k]), static_cast<ContactMode>(modes[k]));
      c.stats = read_stats(g.open_group("stats"));
      r.checkpoint = c;
    }
    r.stats = read_stats(f.open_group("stats"));
  } catch (const hdf5::Error& e) {
    throw InputError(file, 0, fmt::format("unreadable run file: {}", e.description()));
  }
  return r;
}

}  // namespace oobleck
