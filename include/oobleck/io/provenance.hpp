// Where a run came from: the build that wrote its file, and one entry per segment (the run and
// each restart: command line, host, commit, strain range, UTC start/end, wall seconds, end
// status), stored in run.h5's /provenance with fixed-length strings and checked on read.
// Not the build description itself (util/build_info.hpp) nor the physics of the run (run_record.hpp).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "oobleck/util/build_info.hpp"

namespace oobleck {

namespace hdf5 {
class Group;
}

struct RunSegment {
  std::string command;   // the command line that ran it (shell-quoted words)
  std::string host;
  std::string commit;    // of the build that ran it
  double start_strain = 0, end_strain = 0;  // strain done (from the run's start) where it began, and at its last save
  std::string started, ended;  // UTC ISO 8601 ("2026-12-15T17:43:42Z"); ended empty while running
  double wall_seconds = 0;     // since it started, at its last save
  std::string status = "running";  // running | finished | interrupted | failed
};

struct Provenance {
  BuildInfo build;                  // of the build that wrote the file last
  std::vector<RunSegment> segments;  // in order: the run, then each restart
  // The run: its first segment's command, host and start, its last segment's end.
  const RunSegment& first() const { return segments.front(); }
  const RunSegment& last() const { return segments.back(); }
};

// The longest text a provenance attribute holds, for the writer and the reader alike (a command
// line of 73 000 characters of --set was written whole, then refused by read_provenance).
inline constexpr std::size_t kMaxProvenanceText = std::size_t{1} << 16;
// `text` as stored: up to its first NUL, and when longer than kMaxProvenanceText, its head (whole
// UTF-8 characters) and " ... [N more bytes not stored]" within the limit.
std::string storable_provenance_text(const std::string& text);

// This process's command line, set once by main (empty when none was set: a test, a library use).
void set_command_line(int argc, const char* const* argv);
const std::string& command_line();
std::string host_name();
std::string utc_timestamp();  // now, ISO 8601 to the second with "Z"

// A segment starting now at `start_strain`, run by this process and build.
RunSegment begin_segment(double start_strain);

// /provenance: the build as attributes, the command, host, start and end of the run, and
// segments/<k> with one segment's attributes each.
void write_provenance(hdf5::Group& provenance, const Provenance& p);
// Throws hdf5::Error naming the object on a missing attribute, a string longer than it can be,
// a malformed timestamp, an unknown status, a non-finite or negative number, a segment ending
// before it starts, or run attributes its segments contradict.
Provenance read_provenance(const hdf5::Group& provenance);

// `oobleck info`'s "provenance" object and lines; a file without provenance (older versions)
// gives {"recorded": false} and "provenance: not recorded".
nlohmann::json provenance_json(const std::optional<Provenance>& p);
std::string provenance_text(const std::optional<Provenance>& p);

}  // namespace oobleck
