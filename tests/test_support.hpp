// Shared helpers for the tests: paths, random configurations, skip-if-absent data.
// Not test cases.
#pragma once

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "oobleck/geometry/configuration.hpp"

namespace oobleck::testing {

std::filesystem::path source_dir();
std::filesystem::path shared_data_dir();      // ../shared/data (may be absent)
std::filesystem::path lfdem_file(const std::string& name);  // empty if ../shared is absent
std::filesystem::path temp_dir(const std::string& name);   // fresh per call
std::string read_text(const std::filesystem::path& file);  // the whole file (empty if unreadable)

// Exit code of the oobleck binary run with `args`, its output discarded (-1: killed by a
// signal). With wait_for_it false it returns 0 at once and the child's pid goes to *child.
int run_binary(const std::vector<std::string>& args, bool wait_for_it = true, int* child = nullptr);

// n spheres (bidisperse 1 / 1.4 alternating) at random positions with no overlap deeper
// than min_gap (simple random sequential addition; for small dense-ish test systems).
Configuration random_configuration(int n, double phi, unsigned seed, double min_gap = 0.0);

}  // namespace oobleck::testing
