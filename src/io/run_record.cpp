#include "oobleck/io/run_record.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <variant>

#include <fmt/format.h>

#include "oobleck/io/configuration_io.hpp"
#include "oobleck/io/hdf5.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

namespace fs = std::filesystem;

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

double TimeSeries::mean_since(QuantityName name, double from) const {
  const auto& strain = column("strain");
  const auto& v = column(name);
  double sum = 0;
  long count = 0;
  for (std::size_t k = 0; k < rows_; ++k)
    if (strain[k] >= from - 1e-12 && std::isfinite(v[k])) sum += v[k], ++count;
  return count ? sum / count : std::nan("");
}

namespace {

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
  {
    // Built in memory, then written all or nothing (<file>.tmp<pid>, fsync, rename): readers
    // see the old or the new file, never half, and a full disk leaves the old one intact.
    hdf5::File f = hdf5::File::create_in_memory(file);
    f.write_attribute("format", "oobleck-run-1");
    f.write_attribute("version", r.version);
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
    f.save_atomically();
  }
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
    r.series = read_series(f.open_group("timeseries"));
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
