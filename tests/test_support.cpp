#include "test_support.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>

namespace oobleck::testing {

std::filesystem::path source_dir() { return OOBLECK_SOURCE_DIR; }
std::filesystem::path shared_data_dir() { return OOBLECK_SHARED_DATA_DIR; }

std::filesystem::path lfdem_file(const std::string& name) {
  auto p = shared_data_dir() / "lfdem" / name;
  return std::filesystem::exists(p) ? p : std::filesystem::path{};
}

std::filesystem::path temp_dir(const std::string& name) {
  static int counter = 0;
  auto p = std::filesystem::temp_directory_path() /
           ("oobleck_test_" + name + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

int run_binary(const std::vector<std::string>& args, bool wait_for_it, int* child) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>(OOBLECK_BINARY)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stderr);
    freopen("/dev/null", "w", stdout);
    execv(OOBLECK_BINARY, argv.data());
    _exit(127);
  }
  if (child) *child = pid;
  if (!wait_for_it) return 0;
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

Configuration random_configuration(int n, double phi, unsigned seed, double min_gap) {
  Configuration c;
  std::vector<double> radii(n);
  double volume = 0;
  for (int i = 0; i < n; ++i) {
    radii[i] = (i % 2 == 0) ? 1.0 : 1.4;
    volume += 4.0 / 3.0 * std::numbers::pi * std::pow(radii[i], 3);
  }
  const double l = std::cbrt(volume / phi);
  c.box = Box(l, l, l);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, l);
  for (int i = 0; i < n; ++i) {
    for (int attempt = 0;; ++attempt) {
      if (attempt > 200000) throw std::runtime_error("random_configuration: too dense");
      Vec3 x(u(rng), u(rng), u(rng));
      bool ok = true;
      for (int j = 0; j < i && ok; ++j) {
        const Vec3 d = c.box.minimum_image(c.positions[j] - x, 0.0);
        ok = d.norm() > radii[i] + radii[j] + min_gap;
      }
      if (ok) {
        c.positions.push_back(x);
        break;
      }
    }
  }
  c.radii = radii;
  return c;
}

}  // namespace oobleck::testing
