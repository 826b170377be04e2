#include "oobleck/io/provenance.hpp"

#include <unistd.h>

#include <cmath>
#include <ctime>
#include <cctype>

#include <fmt/format.h>

#include "oobleck/io/hdf5.hpp"
#include "oobleck/util/utf8.hpp"

namespace oobleck {

namespace {

constexpr std::size_t kMaxText = kMaxProvenanceText;
constexpr std::size_t kMaxSegments = 1 << 16;

std::string& stored_command_line() {
  static std::string line;
  return line;
}

// bash's $'...' with \xNN for each byte that is not UTF-8: the text stays UTF-8 (info --json
// of a run in a non-UTF-8 folder failed with exit 3) and the shell still reads the same bytes.
std::string ansi_c_quoted(const std::string& word) {
  std::string out = "$'";
  for (std::size_t k = 0; k < word.size();) {
    const std::size_t length = utf8_character_length(word, k);
    if (length == 0) {
      out += fmt::format("\\x{:02X}", static_cast<unsigned char>(word[k++]));
      continue;
    }
    if (word[k] == '\\' || word[k] == '\'') out += '\\';
    out.append(word, k, length);
    k += length;
  }
  return out + "'";
}

std::string shell_quoted(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=.,/:@%") ==
                           std::string::npos)
    return word;
  if (!valid_utf8(word)) return ansi_c_quoted(word);
  std::string out = "'";
  for (const char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

[[noreturn]] void corrupt(const hdf5::Object& where, const std::string& what) {
  throw hdf5::Error(where.file_path(), where.path(), what);
}

std::string text_attribute(const hdf5::Group& g, const std::string& name) {
  if (!g.has_attribute(name)) corrupt(g, fmt::format("attribute '{}' is missing", name));
  // Provenance came after fixed-length strings: a variable-length one was never written.
  if (!g.has_fixed_length_string_attribute(name))
    corrupt(g, fmt::format("attribute '{}' is not a fixed-length string, as provenance is always written", name));
  std::string v = g.read_attribute_string(name);
  if (v.size() > kMaxText)
    corrupt(g, fmt::format("attribute '{}' holds {} characters, more than the {} it can", name, v.size(), kMaxText));
  if (v.find('\0') != std::string::npos) corrupt(g, fmt::format("attribute '{}' holds a NUL character", name));
  return v;
}

// A UTC ISO 8601 timestamp as utc_timestamp() writes it; empty allowed where `optional`.
std::string timestamp_attribute(const hdf5::Group& g, const std::string& name, bool optional) {
  std::string v = text_attribute(g, name);
  const std::string shape = "dddd-dd-ddTdd:dd:ddZ";
  bool well_formed = v.size() == shape.size();
  for (std::size_t k = 0; well_formed && k < v.size(); ++k)
    well_formed = shape[k] == 'd' ? std::isdigit(static_cast<unsigned char>(v[k])) != 0 : v[k] == shape[k];
  if ((v.empty() && !optional) || (!v.empty() && !well_formed))
    corrupt(g, fmt::format("attribute '{}' is '{}', not a UTC time YYYY-MM-DDTHH:MM:SSZ", name, v));
  return v;
}

double number_attribute(const hdf5::Group& g, const std::string& name, double lo, double hi) {
  if (!g.has_attribute(name)) corrupt(g, fmt::format("attribute '{}' is missing", name));
  const double v = g.read_attribute_double(name);
  if (!std::isfinite(v) || v < lo || v > hi) corrupt(g, fmt::format("attribute '{}' is {}, outside {}..{}", name, v, lo, hi));
  return v;
}

void write_segment(hdf5::Group& g, const RunSegment& s) {
  g.write_attribute("command", storable_provenance_text(s.command));
  g.write_attribute("host", storable_provenance_text(s.host));
  g.write_attribute("commit", storable_provenance_text(s.commit));
  g.write_attribute("start_strain", s.start_strain);
  g.write_attribute("end_strain", s.end_strain);
  g.write_attribute("started", s.started);
  g.write_attribute("ended", s.ended);
  g.write_attribute("wall_seconds", s.wall_seconds);
  g.write_attribute("status", s.status);
}

RunSegment read_segment(const hdf5::Group& g) {
  RunSegment s;
  s.command = text_attribute(g, "command");
  s.host = text_attribute(g, "host");
  s.commit = text_attribute(g, "commit");
  // No upper bound: a restart with a smaller --strain leaves earlier segments beyond the run's end.
  s.start_strain = number_attribute(g, "start_strain", 0, HUGE_VAL);
  s.end_strain = number_attribute(g, "end_strain", s.start_strain, HUGE_VAL);
  s.started = timestamp_attribute(g, "started", false);
  s.ended = timestamp_attribute(g, "ended", true);
  s.wall_seconds = number_attribute(g, "wall_seconds", 0, HUGE_VAL);
  s.status = text_attribute(g, "status");
  const bool known = s.status == "running" || s.status == "finished" || s.status == "jammed" ||
                     s.status == "interrupted" || s.status == "failed";
  if (!known)
    corrupt(g, fmt::format("attribute 'status' is '{}', not running, finished, jammed, interrupted or failed",
                           s.status));
  return s;
}

}  // namespace

std::string storable_provenance_text(const std::string& text) {
  if (text.size() <= kMaxText && text.find('\0') == std::string::npos) return text;
  std::string kept = text.substr(0, text.find('\0'));
  if (kept.size() <= kMaxText) return kept;
  const std::string note = fmt::format(" ... [{} more bytes not stored]", kept.size());
  std::size_t end = kMaxText - note.size();  // the note's count is an upper bound: it fits
  while (end > 0 && (static_cast<unsigned char>(kept[end]) >> 6) == 0x2) --end;  // not inside a character
  return kept.substr(0, end) + fmt::format(" ... [{} more bytes not stored]", kept.size() - end);
}

void set_command_line(int argc, const char* const* argv) {
  std::string line;
  for (int k = 0; k < argc; ++k) {
    if (k > 0) line += ' ';
    line += shell_quoted(argv[k]);
  }
  stored_command_line() = line;
}

const std::string& command_line() { return stored_command_line(); }

std::string host_name() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0 || name[0] == '\0') return "unknown";
  return name;
}

std::string utc_timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

RunSegment begin_segment(double start_strain) {
  RunSegment s;
  s.command = command_line();
  s.host = host_name();
  s.commit = build_info().commit;
  s.start_strain = s.end_strain = start_strain;
  s.started = utc_timestamp();
  return s;
}

void write_provenance(hdf5::Group& g, const Provenance& p) {
  g.write_attribute("commit", p.build.commit);
  g.write_attribute("build_type", p.build.build_type);
  g.write_attribute("compiler", p.build.compiler);
  g.write_attribute("sundials", p.build.sundials);
  g.write_attribute("suitesparse", p.build.suitesparse);
  g.write_attribute("hdf5", p.build.hdf5);
  g.write_attribute("eigen", p.build.eigen);
  // The run as a whole, for readers of the file that do not walk the segments.
  g.write_attribute("command", p.segments.empty() ? std::string() : storable_provenance_text(p.first().command));
  g.write_attribute("host", p.segments.empty() ? std::string() : storable_provenance_text(p.first().host));
  g.write_attribute("started", p.segments.empty() ? std::string() : p.first().started);
  g.write_attribute("ended", p.segments.empty() ? std::string() : p.last().ended);
  g.write_attribute("segment_count", static_cast<std::int64_t>(p.segments.size()));
  hdf5::Group segments = g.group("segments");
  for (std::size_t k = 0; k < p.segments.size(); ++k) {
    hdf5::Group s = segments.group(std::to_string(k));
    write_segment(s, p.segments[k]);
  }
}

Provenance read_provenance(const hdf5::Group& g) {
  Provenance p;
  p.build.commit = text_attribute(g, "commit");
  p.build.build_type = text_attribute(g, "build_type");
  p.build.compiler = text_attribute(g, "compiler");
  p.build.sundials = text_attribute(g, "sundials");
  p.build.suitesparse = text_attribute(g, "suitesparse");
  p.build.hdf5 = text_attribute(g, "hdf5");
  p.build.eigen = text_attribute(g, "eigen");
  const std::int64_t count = g.read_attribute_int64("segment_count");
  if (count < 1 || static_cast<std::uint64_t>(count) > kMaxSegments)
    corrupt(g, fmt::format("attribute 'segment_count' is {}, outside 1..{}", count, kMaxSegments));
  const hdf5::Group segments = g.open_group("segments");
  const std::vector<std::string> names = segments.child_names();
  if (names.size() != static_cast<std::size_t>(count))
    corrupt(segments, fmt::format("holds {} segments, but segment_count gives {}", names.size(), count));
  for (std::size_t k = 0; k < names.size(); ++k) {
    const std::string name = std::to_string(k);
    if (!segments.exists(name)) corrupt(segments, fmt::format("segment {} of 0..{} is missing", k, names.size() - 1));
    p.segments.push_back(read_segment(segments.open_group(name)));
  }
  // The run's attributes repeat its first and last segment: a disagreement is corruption.
  const auto agree = [&](const char* name, const std::string& expected) {
    const std::string stored = text_attribute(g, name);
    if (stored != expected) corrupt(g, fmt::format("attribute '{}' is '{}', but the segments give '{}'", name, stored, expected));
  };
  agree("command", p.first().command);
  agree("host", p.first().host);
  agree("started", p.first().started);
  agree("ended", p.last().ended);
  return p;
}

nlohmann::json provenance_json(const std::optional<Provenance>& p) {
  nlohmann::json j;
  j["recorded"] = p.has_value();
  if (!p) return j;
  j["commit"] = p->build.commit;
  j["build_type"] = p->build.build_type;
  j["compiler"] = p->build.compiler;
  j["libraries"] = {{"sundials", p->build.sundials},
                    {"suitesparse", p->build.suitesparse},
                    {"hdf5", p->build.hdf5},
                    {"eigen", p->build.eigen}};
  j["command"] = p->first().command;
  j["host"] = p->first().host;
  j["started"] = p->first().started;
  j["ended"] = p->last().ended.empty() ? nlohmann::json() : nlohmann::json(p->last().ended);
  nlohmann::json segments = nlohmann::json::array();
  for (const RunSegment& s : p->segments)
    segments.push_back({{"command", s.command},
                        {"host", s.host},
                        {"commit", s.commit},
                        {"start_strain", s.start_strain},
                        {"end_strain", s.end_strain},
                        {"started", s.started},
                        {"ended", s.ended.empty() ? nlohmann::json() : nlohmann::json(s.ended)},
                        {"wall_seconds", s.wall_seconds},
                        {"status", s.status}});
  j["segments"] = segments;
  return j;
}

std::string provenance_text(const std::optional<Provenance>& p) {
  if (!p) return "  provenance: not recorded (a file from a version before provenance)\n";
  const auto or_none = [](const std::string& s, const char* none) { return s.empty() ? std::string(none) : s; };
  std::string out = fmt::format("  built from {} ({}, {}); SUNDIALS {}, SuiteSparse {}, HDF5 {}, Eigen {}\n",
                                p->build.commit, p->build.build_type, p->build.compiler, p->build.sundials,
                                p->build.suitesparse, p->build.hdf5, p->build.eigen);
  out += fmt::format("  started {} on {}, ended {}\n", p->first().started, p->first().host,
                     or_none(p->last().ended, "(not ended)"));
  for (std::size_t k = 0; k < p->segments.size(); ++k) {
    const RunSegment& s = p->segments[k];
    out += fmt::format("  segment {}: strain {:.6g} to {:.6g}, {} .. {}, {:.1f} s wall, {} on {} ({}): {}\n", k,
                       s.start_strain, s.end_strain, s.started, or_none(s.ended, "(not ended)"), s.wall_seconds,
                       s.status, s.host, s.commit, or_none(s.command, "(no command line: not run from the CLI)"));
  }
  return out;
}

}  // namespace oobleck
