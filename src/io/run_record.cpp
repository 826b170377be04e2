#include "oobleck/io/run_record.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <variant>

#include "oobleck/geometry/starting_configuration.hpp"
#include "oobleck/io/configuration_io.hpp"
#include "oobleck/io/hdf5.hpp"
#include "oobleck/io/input_file.hpp"
#include "oobleck/util/errors.hpp"
#include "snapshot_files.hpp"
#include "summary_group.hpp"

namespace oobleck {

namespace fs = std::filesystem;

std::uint64_t new_run_id() {
  std::random_device device;
  std::uint64_t id = 0;
  while (id == 0) id = (static_cast<std::uint64_t>(device()) << 32) ^ device();
  return id;
}

fs::path snapshot_folder(const fs::path& run_file) {
  return run_file.parent_path() / (run_file.stem().string() + "_snapshots");
}

void TimeSeries::add_column(const std::string& name, const std::string& units, const std::string& description) {
  if (columns_.count(name)) return;
  names_.push_back(name);
  columns_[name].assign(rows_, std::nan(""));
  units_[name] = units;
  descriptions_[name] = description;
}

void TimeSeries::add_column(const OutputQuantity& q) {
  add_column(std::string(q.name), std::string(q.units), std::string(q.description));
}

void TimeSeries::append(const std::map<std::string, double>& row) {
  for (const auto& [name, value] : row)
    if (!columns_.count(name)) throw std::invalid_argument(fmt::format("time-series row: no column '{}'", name));
  for (const auto& n : names_)
    if (!row.count(n)) throw std::invalid_argument(fmt::format("time-series row: column '{}' missing", n));
  for (const auto& n : names_) columns_[n].push_back(row.at(n));
  ++rows_;
}

void TimeSeries::truncate(std::size_t rows) {
  if (rows >= rows_) return;
  for (auto& [n, c] : columns_) c.resize(rows);
  rows_ = rows;
}

const std::vector<double>& TimeSeries::column(QuantityName name) const { return stored_column(name.str()); }

const std::vector<double>& TimeSeries::stored_column(const std::string& name) const {
  const auto it = columns_.find(name);
  if (it == columns_.end()) throw std::out_of_range(fmt::format("the time series has no column '{}'", name));
  return it->second;
}

namespace {

// A run file that disagrees with itself: an Error naming the object (dataset or group).
[[noreturn]] void corrupt(const hdf5::Object& where, const std::string& name, const std::string& what) {
  const std::string object = name.empty() ? where.path() : (where.path() == "/" ? "" : where.path()) + "/" + name;
  throw hdf5::Error(where.file_path(), object, what);
}

// Positions within the box's reach, as every run writes them (wrapped): 1e300 exported as 0.
void require_near_box(const hdf5::Group& g, const Configuration& c) {
  if (const auto problem = position_problem(c))
    corrupt(g, "positions", fmt::format("particle {}: {}", problem->particle, problem->reason));
}

double finite_attribute(const hdf5::Object& g, const std::string& name) {
  const double v = g.read_attribute_double(name);
  if (!std::isfinite(v)) corrupt(g, "", fmt::format("attribute '{}' is {}, not a finite number", name, v));
  return v;
}

// A count or index attribute: an integer in [0, limit].
std::int64_t bounded_attribute(const hdf5::Object& g, const std::string& name, std::int64_t limit) {
  const std::int64_t v = g.read_attribute_int64(name);
  if (v < 0 || v > limit) corrupt(g, "", fmt::format("attribute '{}' is {}, outside 0..{}", name, v, limit));
  return v;
}

template <class T>
void require_length(const hdf5::Group& g, const std::string& name, const std::vector<T>& values, std::size_t expected,
                    const std::string& why) {
  if (values.size() != expected)
    corrupt(g, name, fmt::format("holds {} entries, but {} gives {}", values.size(), why, expected));
}

void require_finite(const hdf5::Group& g, const std::string& name, const std::vector<double>& values) {
  for (std::size_t k = 0; k < values.size(); ++k)
    if (!std::isfinite(values[k])) corrupt(g, name, fmt::format("entry {} is {}, not a finite number", k, values[k]));
}

void require_finite(const hdf5::Group& g, const std::string& name, const std::vector<Vec3>& rows) {
  for (std::size_t k = 0; k < rows.size(); ++k)
    if (!rows[k].allFinite()) corrupt(g, name, fmt::format("row {} is not finite", k));
}

// Pair ids i·n + j of distinct particles i, j < n, each once.
std::vector<PairId> pair_ids(const hdf5::Group& g, const std::string& name, std::size_t n) {
  const std::vector<std::int64_t> stored = g.read_int64s(name);
  std::vector<PairId> ids;
  ids.reserve(stored.size());
  for (std::size_t k = 0; k < stored.size(); ++k) {
    const std::int64_t id = stored[k];
    if (id < 0 || static_cast<std::uint64_t>(id) >= static_cast<std::uint64_t>(n) * n ||
        static_cast<std::uint64_t>(id) / n == static_cast<std::uint64_t>(id) % n)
      corrupt(g, name, fmt::format("entry {} is {}, not the id i·n + j of two particles of the {}", k, id, n));
    ids.push_back(static_cast<PairId>(id));
  }
  std::vector<PairId> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) corrupt(g, name, "names a pair twice");
  return ids;
}

const char* report_name(QuantityReport r) {
  switch (r) {
    case QuantityReport::series: return "series";
    case QuantityReport::observable: return "observable";
    case QuantityReport::summary: return "summary";
  }
  return "series";
}

// /timeseries: one dataset per column with units, description and (for a quantity of the
// table) how far it is reported and its --json key; the group's `columns` attribute lists
// them in table order.
void write_series(hdf5::Group& ts, const TimeSeries& series) {
  std::string order;
  for (const auto& name : series.names()) {
    hdf5::Dataset d = ts.write(name, series.stored_column(name));
    d.write_attribute("units", series.units(name));
    d.write_attribute("description", series.description(name));
    if (const OutputQuantity* q = find_quantity(name)) {
      d.write_attribute("report", report_name(q->report));
      if (q->reported_in(QuantityReport::summary)) d.write_attribute("summary_key", std::string(q->summary_key()));
    }
    order += (order.empty() ? "" : ",") + name;
  }
  ts.write_attribute("columns", order);
}

// The columns in the order the `columns` attribute gives (older files: name order).
std::vector<std::string> stored_order(const hdf5::Group& ts) {
  const std::vector<std::string> present = ts.child_names();
  std::vector<std::string> order;
  if (!present.empty() && std::find(present.begin(), present.end(), "strain") == present.end())
    corrupt(ts, "strain", "is missing (every other column is indexed by it)");
  if (ts.has_attribute("columns")) {
    std::stringstream listed(ts.read_attribute_string("columns"));
    for (std::string name; std::getline(listed, name, ',');)
      if (std::find(present.begin(), present.end(), name) != present.end()) order.push_back(name);
  }
  for (const auto& name : present)
    if (std::find(order.begin(), order.end(), name) == order.end()) order.push_back(name);
  return order;
}

TimeSeries read_series(const hdf5::Group& ts) {
  TimeSeries series;
  std::map<std::string, std::vector<double>> cols;
  for (const auto& name : stored_order(ts)) {
    const hdf5::Dataset d = ts.dataset(name);
    auto text = [&](const char* a) { return d.has_attribute(a) ? d.read_attribute_string(a) : std::string(); };
    series.add_column(name, text("units"), text("description"));
    cols[name] = d.read_doubles();
  }
  const std::size_t rows = cols.count("strain") ? cols["strain"].size() : 0;
  if (rows > 0) require_finite(ts, "strain", cols["strain"]);
  for (const auto& [name, c] : cols) require_length(ts, name, c, rows, "the strain column");
  for (std::size_t k = 0; k < rows; ++k) {
    std::map<std::string, double> row;
    for (auto& [n, c] : cols) row[n] = k < c.size() ? c[k] : std::nan("");
    series.append(row);
  }
  return series;
}

// /stats: one attribute per counter of kIntegratorCounters (integers and seconds).
void write_stats(hdf5::Group& g, const IntegratorStats& s) {
  for (const IntegratorCounter& c : kIntegratorCounters) {
    const std::string name(c.name);
    if (c.count) g.write_attribute(name, s.*c.count);
    else g.write_attribute(name, s.*c.seconds);
  }
}

IntegratorStats read_stats(const hdf5::Group& g) {
  IntegratorStats s;
  for (const IntegratorCounter& c : kIntegratorCounters) {
    const std::string name(c.name);
    if (!g.has_attribute(name)) continue;  // an older file: the counter stays 0
    if (c.count) s.*c.count = g.read_attribute_int64(name);
    else s.*c.seconds = g.read_attribute_double(name);
  }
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

// n: particles of the checkpoint's configuration (the pair ids are i·n + j).
ContactHistory read_history(const hdf5::Group& g, std::size_t n) {
  ContactHistory h;
  if (!g.has_attribute("history_size")) {
    const auto ids = pair_ids(g, "stretch_pair_ids", n);
    const auto xs = g.read_vec3s("stretches");
    require_length(g, "stretches", xs, ids.size(), "stretch_pair_ids");
    require_finite(g, "stretches", xs);
    for (std::size_t k = 0; k < ids.size(); ++k) h.add(ids[k], xs[k].data());
    return h;
  }
  h.size = static_cast<std::size_t>(bounded_attribute(g, "history_size", 64));  // laws keep a few values
  h.ids = pair_ids(g, "history_pair_ids", n);
  h.values = g.read_doubles("history");
  require_length(g, "history", h.values, h.size * h.ids.size(), "history_size × the pair ids");
  require_finite(g, "history", h.values);
  return h;
}

// Velocities, angular velocities (n × 3) and particle stresses (9n, row-major 3×3) of a
// snapshot: all three or none (files before they were recorded).
void write_particle_motion(hdf5::Group& g, const Snapshot& s) {
  if (s.velocities.empty()) return;
  g.write("velocities", s.velocities).write_attribute("units", "a1 gamma_dot_ref, relative to the imposed flow");
  g.write("angular_velocities", s.angular_velocities)
      .write_attribute("units", "gamma_dot_ref, relative to the imposed rotation");
  std::vector<double> flat;
  for (const Mat3& m : s.particle_stress)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) flat.push_back(m(r, c));
  g.write("particle_stress", flat).write_attribute("units", "eta0 gamma_dot, row-major 3x3 per particle");
}

void read_particle_motion(const hdf5::Group& g, Snapshot& s) {
  const bool any = g.exists("velocities") || g.exists("angular_velocities") || g.exists("particle_stress");
  if (!any) return;
  const std::size_t n = s.configuration.size();
  for (const char* name : {"velocities", "angular_velocities", "particle_stress"})
    if (!g.exists(name)) corrupt(g, name, "is missing (the snapshot has the other per-particle datasets)");
  s.velocities = g.read_vec3s("velocities");
  s.angular_velocities = g.read_vec3s("angular_velocities");
  const std::vector<double> flat = g.read_doubles("particle_stress");
  require_length(g, "velocities", s.velocities, n, "the particle count");
  require_length(g, "angular_velocities", s.angular_velocities, n, "the particle count");
  require_length(g, "particle_stress", flat, 9 * n, "9 × the particle count");
  require_finite(g, "velocities", s.velocities);
  require_finite(g, "angular_velocities", s.angular_velocities);
  require_finite(g, "particle_stress", flat);
  s.particle_stress.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    s.particle_stress[i] = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(flat.data() + 9 * i);
}

// /snapshots/<k> of a run file: strain, time, the configuration and its contacts.
void write_snapshot(hdf5::Group& g, const Snapshot& s) {
  g.write_attribute("strain", s.strain);
  g.write_attribute("time", s.time);
  write_configuration(g, s.configuration);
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
  write_particle_motion(g, s);
}

// Snapshot k in its own file, written once, all or nothing, before the run file links it.
void write_snapshot_file(const fs::path& run_file, std::uint64_t run_id, std::size_t k, const Snapshot& s) {
  hdf5::File f = new_snapshot_file(run_file, k);
  f.write_attribute("format", "oobleck-snapshot-1");
  f.write_attribute("run_id", static_cast<std::int64_t>(run_id));
  f.write_attribute("index", static_cast<std::int64_t>(k));
  hdf5::Group g = f.group("snapshot");
  write_snapshot(g, s);
  save_snapshot_file(run_file, f);
}

// /snapshots/<k>: strain, time, the configuration of the run's n particles and its contacts.
Snapshot read_snapshot(const hdf5::Group& g, std::size_t n) {
  Snapshot s;
  s.strain = finite_attribute(g, "strain");
  s.time = finite_attribute(g, "time");
  s.configuration = read_configuration(g);
  if (s.configuration.size() != n)
    corrupt(g, "positions", fmt::format("holds {} particles, the run has {}", s.configuration.size(), n));
  require_near_box(g, s.configuration);
  const hdf5::Group cg = g.open_group("contacts");
  const auto pi = cg.read_int32s("i"), pj = cg.read_int32s("j"), sl = cg.read_int32s("sliding");
  const auto fn = cg.read_doubles("normal_force");
  const auto ft = cg.read_vec3s("tangential_force"), xi = cg.read_vec3s("stretch");
  const std::size_t count = pi.size();
  require_length(cg, "j", pj, count, "i");
  require_length(cg, "sliding", sl, count, "i");
  require_length(cg, "normal_force", fn, count, "i");
  require_length(cg, "tangential_force", ft, count, "i");
  require_length(cg, "stretch", xi, count, "i");
  require_finite(cg, "normal_force", fn);
  require_finite(cg, "tangential_force", ft);
  require_finite(cg, "stretch", xi);
  for (std::size_t c = 0; c < count; ++c) {
    if (pi[c] < 0 || pj[c] < 0 || static_cast<std::size_t>(pi[c]) >= n || static_cast<std::size_t>(pj[c]) >= n ||
        pi[c] == pj[c])
      corrupt(cg, "i", fmt::format("contact {} joins particles {} and {}, not two of 0..{}", c, pi[c], pj[c], n - 1));
    if (sl[c] != 0 && sl[c] != 1) corrupt(cg, "sliding", fmt::format("entry {} is {}, not 0 or 1", c, sl[c]));
    s.contacts.push_back({pi[c], pj[c], fn[c], ft[c], xi[c], sl[c] != 0});
  }
  read_particle_motion(g, s);
  return s;
}

// <folder>/<k>.h5 beside the run file: format, the run it belongs to and its index checked.
Snapshot read_snapshot_file(const fs::path& run_file, const std::string& target, std::size_t k, std::uint64_t run_id,
                            std::size_t n) {
  hdf5::File f = open_snapshot_file(run_file, target);
  if (!f.has_attribute("format") || f.read_attribute_string("format") != "oobleck-snapshot-1")
    corrupt(f, "", "not an oobleck snapshot file (format attribute 'oobleck-snapshot-1' missing)");
  f.refuse_variable_length_strings();
  if (static_cast<std::uint64_t>(f.read_attribute_int64("run_id")) != run_id)
    corrupt(f, "", "belongs to another run (its run_id is not the run file's)");
  if (f.read_attribute_int64("index") != static_cast<std::int64_t>(k))
    corrupt(f, "", fmt::format("holds snapshot {}, but the run file links it as snapshot {}",
                               f.read_attribute_int64("index"), k));
  return read_snapshot(f.open_group("snapshot"), n);
}

// The same, its errors naming the object as run.h5 shows it (/snapshots/<k>/...) and the file.
Snapshot read_linked_snapshot(const hdf5::Group& snaps, const fs::path& run_file, const std::string& target,
                              std::size_t k, std::uint64_t run_id, std::size_t n) {
  try {
    return read_snapshot_file(run_file, target, k, run_id, n);
  } catch (const hdf5::Error& e) {
    const std::string inside = e.object().rfind("/snapshot", 0) == 0 ? e.object().substr(9) : "";
    corrupt(snaps, std::to_string(k) + inside, fmt::format("{} (in {})", e.description(), target));
  }
}

// /snapshots: links named 0, 1, …, count − 1, each to its own file (or, in files before
// snapshot files, a group in run.h5).
std::vector<Snapshot> read_snapshots(const hdf5::Group& snaps, std::size_t n, const fs::path& run_file,
                                     std::uint64_t run_id) {
  const auto names = snaps.child_names();
  std::vector<Snapshot> snapshots(names.size());
  std::vector<bool> seen(names.size(), false);
  for (const auto& name : names) {
    std::size_t k = 0;
    const auto [end, ec] = std::from_chars(name.data(), name.data() + name.size(), k);
    if (ec != std::errc{} || end != name.data() + name.size() || k >= names.size() || seen[k] ||
        std::to_string(k) != name)
      corrupt(snaps, name, fmt::format("is not one of the snapshots 0..{}", names.size() - 1));
    seen[k] = true;
    const std::string target = snaps.external_link_file(name);
    if (target.empty()) {
      snapshots[k] = read_snapshot(snaps.open_group(name), n);
      continue;
    }
    if (!is_snapshot_link(target, k))
      corrupt(snaps, name, fmt::format("links to '{}', not to a snapshot file <folder>/{}.h5 beside the run file",
                                       target, k));
    snapshots[k] = read_linked_snapshot(snaps, run_file, target, k, run_id, n);
  }
  return snapshots;
}

// Whether the run's resolved case imposes a stress: its strain is then an output, which may
// pass run.strain by a row's worth or go back below the start (recoil).
bool stress_controlled(const std::string& case_toml) {
  try {
    const toml::table parsed = toml::parse(case_toml);
    return static_cast<bool>(parsed["flow"]["stress"]);
  } catch (const toml::parse_error&) {
    return false;  // the case text is judged where it is parsed (exit 2 there)
  }
}

// /checkpoint, checked against the run it belongs to (its rows, snapshots, n and intervals).
Checkpoint read_checkpoint(const hdf5::Group& g, const RunRecord& r) {
  Checkpoint c;
  c.strain = finite_attribute(g, "strain");
  c.time = finite_attribute(g, "time");
  const double tol = 1e-9 * (1 + std::abs(r.end_strain));
  if (stress_controlled(r.case_toml)) {
    if (c.time < -tol) corrupt(g, "", fmt::format("attribute 'time' is {}, before the run's start", c.time));
  } else if (c.strain < r.start_strain - tol || c.strain > r.end_strain + tol)
    corrupt(g, "", fmt::format("attribute 'strain' is {}, outside the run's {}..{}", c.strain, r.start_strain,
                               r.end_strain));
  c.rows = static_cast<std::size_t>(bounded_attribute(g, "rows", static_cast<std::int64_t>(r.series.rows())));
  c.snapshots = static_cast<std::size_t>(bounded_attribute(g, "snapshots", static_cast<std::int64_t>(r.snapshots.size())));
  // Event indices k of t0 + kΔ: checked against the intervals by check_checkpoint_events.
  const std::int64_t most = std::numeric_limits<std::int32_t>::max();
  c.next_output = static_cast<long>(bounded_attribute(g, "next_output", most));
  c.next_snapshot = static_cast<long>(bounded_attribute(g, "next_snapshot", most));
  c.next_checkpoint = static_cast<long>(bounded_attribute(g, "next_checkpoint", most));
  c.configuration = read_configuration(g);
  const std::size_t n = c.configuration.size();
  if (n != r.initial.size()) corrupt(g, "positions", fmt::format("holds {} particles, the run has {}", n, r.initial.size()));
  require_near_box(g, c.configuration);
  c.history = read_history(g, n);
  const auto mids = pair_ids(g, "mode_pair_ids", n);
  const auto modes = g.read_int32s("modes");
  require_length(g, "modes", modes, mids.size(), "mode_pair_ids");
  for (std::size_t k = 0; k < mids.size(); ++k) {
    if (modes[k] < 0 || modes[k] > static_cast<int>(ContactMode::held_slip))
      corrupt(g, "modes", fmt::format("entry {} is {}, not a contact mode (0..{})", k, modes[k],
                                      static_cast<int>(ContactMode::held_slip)));
    c.modes.emplace_back(mids[k], static_cast<ContactMode>(modes[k]));
  }
  c.stats = read_stats(g.open_group("stats"));
  return c;
}

void write_index(const fs::path& file, const RunRecord& r) {
  {
    // Built in memory, then written all or nothing (<file>.tmp<pid>, fsync, rename): readers
    // see the old or the new file, never half, and a full disk leaves the old one intact.
    hdf5::File f = hdf5::File::create_in_memory(file);
    f.write_attribute("format", "oobleck-run-1");
    f.write_attribute("version", r.version);
    f.write_attribute("run_id", static_cast<std::int64_t>(r.run_id));
    f.write_attribute("status", r.status);
    f.write_attribute("start_strain", r.start_strain);
    f.write_attribute("end_strain", r.end_strain);
    if (!r.diagnosis.empty()) f.write_attribute("diagnosis", r.diagnosis);
    hdf5::Group params = f.group("parameters");
    for (const auto& entry : flatten(r.parameters))  // clang 14 cannot capture structured bindings
      std::visit([&](const auto& v) { params.write_attribute(entry.first, v); }, entry.second);
    params.write_attribute("case_toml", r.case_toml);
    hdf5::Group initial = f.group("initial");
    write_configuration(initial, r.initial);
    hdf5::Group ts = f.group("timeseries");
    write_series(ts, r.series);
    hdf5::Group snaps = f.group("snapshots");
    for (std::size_t k = 0; k < r.snapshots.size(); ++k)
      snaps.link_external(std::to_string(k), snapshot_link(file, k), "/snapshot");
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
    hdf5::Group summary = f.group("summary");  // analysis/ reads it instead of averaging again
    write_summary(summary, steady_summary(r.series, r.stats, r.summary_window));
    if (r.provenance) {
      hdf5::Group pg = f.group("provenance");
      write_provenance(pg, *r.provenance);
    }
    f.save_atomically();
  }
}

}  // namespace

void RunFileWriter::save(const RunRecord& r) {
  snapshots_on_disk_ = std::min(snapshots_on_disk_, r.snapshots.size());
  for (; snapshots_on_disk_ < r.snapshots.size(); ++snapshots_on_disk_)
    write_snapshot_file(file_, r.run_id, snapshots_on_disk_, r.snapshots[snapshots_on_disk_]);
  write_index(file_, r);
  if (!swept_) remove_unlinked_snapshot_files(file_, r.snapshots.size());
  swept_ = true;
}

void write_run_file(const fs::path& file, const RunRecord& r) { RunFileWriter(file).save(r); }

RunRecord read_run_file(const fs::path& path) {
  // A run's output folder names its run file (what `oobleck run --out` printed).
  const fs::path file = fs::is_directory(path) ? path / "run.h5" : path;
  require_regular_file(file, file == path ? "a run file (run.h5)" : "a run file (the folder is not a run's output)");
  RunRecord r;
  try {
    hdf5::File f = hdf5::File::open_read_only(file);
    if (!f.has_attribute("format") || f.read_attribute_string("format") != "oobleck-run-1")
      throw InputError(file, 0, "not an oobleck run file (format attribute 'oobleck-run-1' missing)");
    // Only /snapshots/<k> may link another file (read by read_snapshots' own checks): any other would be followed.
    for (const std::string& link : f.external_links())
      if (link.rfind("snapshots/", 0) != 0 || link.find('/', 10) != std::string::npos)
        corrupt(f, link, "is an external link to another file (only /snapshots/<k> link their snapshot files)");
    // Files since fixed-length strings have no variable-length one: one found is corruption.
    if (f.has_fixed_length_string_attribute("format")) f.refuse_variable_length_strings();
    r.version = f.read_attribute_string("version");
    r.status = f.read_attribute_string("status");
    r.start_strain = finite_attribute(f, "start_strain");
    r.end_strain = finite_attribute(f, "end_strain");
    if (r.end_strain < r.start_strain)
      corrupt(f, "", fmt::format("end_strain {} is before start_strain {}", r.end_strain, r.start_strain));
    if (f.has_attribute("diagnosis")) r.diagnosis = f.read_attribute_string("diagnosis");
    const hdf5::Group params = f.open_group("parameters");
    r.case_toml = params.read_attribute_string("case_toml");
    r.initial = read_configuration(f.open_group("initial"));
    r.series = read_series(f.open_group("timeseries"));
    if (f.has_attribute("run_id")) r.run_id = static_cast<std::uint64_t>(f.read_attribute_int64("run_id"));
    r.snapshots = read_snapshots(f.open_group("snapshots"), r.initial.size(), file, r.run_id);
    if (f.exists("checkpoint")) r.checkpoint = read_checkpoint(f.open_group("checkpoint"), r);
    r.stats = read_stats(f.open_group("stats"));
    if (f.exists("provenance")) r.provenance = read_provenance(f.open_group("provenance"));
    if (f.exists("summary")) r.summary = read_summary(f.open_group("summary")), r.summary_window = r.summary->window;
  } catch (const hdf5::Error& e) {
    const std::string where = e.object().empty() || e.object() == "/" ? "" : fmt::format("'{}': ", e.object());
    throw InputError(file, 0, fmt::format("unreadable run file: {}{}", where, e.description()));
  }
  return r;
}

void check_checkpoint_events(const fs::path& file, const RunRecord& r, const RunParameters& run) {
  if (!r.checkpoint) return;
  const Checkpoint& c = *r.checkpoint;
  auto check = [&](const char* name, long k, double interval) {
    // The first event after the checkpoint's strain (±1 for round-off at an event).
    // Stress control's events are of time (from 0), rate control's of strain.
    const double done = r.parameters.flow.control == FlowControl::stress ? c.time : c.strain - r.start_strain;
    const double expected = std::floor(done / interval + 1e-6) + 1;
    if (std::abs(static_cast<double>(k) - expected) > 1)
      throw InputError(file, 0, fmt::format("'/checkpoint': attribute '{}' is {}, but the checkpoint at strain {} with "
                                            "an interval of {} makes it {}", name, k, c.strain, interval, expected));
  };
  check("next_output", c.next_output, run.output_interval);
  check("next_snapshot", c.next_snapshot, run.snapshot_interval);
  check("next_checkpoint", c.next_checkpoint, run.checkpoint_interval);
}

}  // namespace oobleck
