// What the run-file corruption tests share: a real run.h5 from a tiny run of the oobleck
// binary, byte-level edits, and a reader run in a child process with a time limit (so a hang
// or a crash in libhdf5 fails one test instead of stopping the suite). Not test cases.
#pragma once

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "oobleck/io/run_record.hpp"
#include "oobleck/util/errors.hpp"
#include "test_support.hpp"

namespace oobleck::testing {

// 64 particles at φ = 0.5, touching: the checkpoint has contact history; three snapshots.
inline std::filesystem::path write_tiny_run(const std::filesystem::path& dir) {
  const auto case_file = dir / "tiny.toml";
  std::ofstream(case_file) << R"(name = "tiny"
[system]
n = 64
phi = 0.5
seed = 4
[flow]
shear_rate = 0.5
[contact]
kn = 5000
[integrator]
method = "predictor-corrector"
dt = 2e-4
[run]
strain = 0.02
output_interval = 0.005
snapshot_interval = 0.01
checkpoint_interval = 0.01
)";
  const auto out = dir / "tiny";
  EXPECT_EQ(run_binary({"run", case_file.string(), "--out", out.string(), "--force"}), 0);
  return out / "run.h5";
}

inline std::string file_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_bytes(const std::filesystem::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Everything a reader could get wrong silently, as text: compare two reads.
inline std::string fingerprint(const RunRecord& r) {
  std::string s = r.case_toml + r.status + r.version + r.diagnosis + fmt::format("{} {}", r.start_strain, r.end_strain);
  for (const auto& name : r.series.names())
    for (double v : r.series.stored_column(name)) s += fmt::format(" {}", v);
  for (const auto& snap : r.snapshots) {
    for (const auto& x : snap.configuration.positions) s += fmt::format(" {} {} {}", x.x(), x.y(), x.z());
    for (const auto& c : snap.contacts) s += fmt::format(" {}-{}:{}", c.i, c.j, c.normal_force);
  }
  if (r.checkpoint) {
    const Checkpoint& c = *r.checkpoint;
    s += fmt::format(" {} {} {} {} {} {} {}", c.strain, c.time, c.rows, c.snapshots, c.next_output, c.next_snapshot,
                     c.next_checkpoint);
    for (const auto& x : c.configuration.positions) s += fmt::format(" {} {} {}", x.x(), x.y(), x.z());
    for (double v : c.history.values) s += fmt::format(" {}", v);
    for (auto id : c.history.ids) s += fmt::format(" {}", id);
  }
  if (r.provenance) {
    const BuildInfo& b = r.provenance->build;
    s += " " + b.commit + b.build_type + b.compiler + b.sundials + b.suitesparse + b.hdf5 + b.eigen;
    for (const RunSegment& g : r.provenance->segments)
      s += fmt::format(" {}|{}|{}|{}|{}|{}|{}|{}|{}", g.command, g.host, g.commit, g.start_strain, g.end_strain,
                       g.started, g.ended, g.wall_seconds, g.status);
  }
  return s;
}

// How read_run_file ended, run in a child process for at most `seconds`.
enum class ReadOutcome { same, input_error, other_exception, different, crashed, hung };

inline const char* outcome_name(ReadOutcome o) {
  switch (o) {
    case ReadOutcome::same:
      return "read, same content";
    case ReadOutcome::input_error:
      return "InputError";
    case ReadOutcome::other_exception:
      return "another exception";
    case ReadOutcome::different:
      return "read, DIFFERENT content (silent wrong result)";
    case ReadOutcome::crashed:
      return "crashed";
    case ReadOutcome::hung:
      return "hung";
  }
  return "?";
}

inline ReadOutcome read_in_child(const std::filesystem::path& file, const std::string& expected_fingerprint,
                                 double seconds = 20) {
  const pid_t pid = fork();
  if (pid == 0) {
    int code = 0;
    try {
      code = fingerprint(read_run_file(file)) == expected_fingerprint ? 0 : 4;
    } catch (const InputError&) {
      code = 2;
    } catch (...) {
      code = 3;
    }
    _exit(code);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return ReadOutcome::hung;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!WIFEXITED(status)) return ReadOutcome::crashed;
  switch (WEXITSTATUS(status)) {
    case 0:
      return ReadOutcome::same;
    case 2:
      return ReadOutcome::input_error;
    case 4:
      return ReadOutcome::different;
    default:
      return ReadOutcome::other_exception;
  }
}

// read_run_file throws InputError whose message holds every one of `words`.
inline void expect_unreadable(const std::filesystem::path& file, std::initializer_list<std::string> words) {
  try {
    (void)read_run_file(file);
    ADD_FAILURE() << file << " was read without an error";
  } catch (const InputError& e) {
    for (const auto& w : words)
      EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what() << "\n  lacks: " << w;
  }
}

}  // namespace oobleck::testing
