// What a configuration file must be to start a run from (issue 11, "meaningless input"): the
// limits of geometry/starting_configuration.hpp through the readers, each refusal naming the
// file, the line and the accepted range; shallow overlaps accepted with a warning.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <string>
#include <vector>

#include "oobleck/geometry/starting_configuration.hpp"
#include "oobleck/io/configuration_io.hpp"
#include "oobleck/util/errors.hpp"
#include "test_support.hpp"

using namespace oobleck;
namespace fs = std::filesystem;
namespace support = oobleck::testing;

namespace {

// An LF_DEM file of unit spheres in a cube of side `side` with Lees-Edwards shift `disp`.
fs::path write_dat(const fs::path& file, const std::vector<std::string>& particles, double side = 8,
                   const std::string& disp = "0") {
  std::ofstream out(file);
  out << "# np1 np2 vf lx ly lz vf1 vf2 disp\n# " << particles.size() << " 0 0.1 " << side << " " << side << " "
      << side << " 0.1 0 " << disp << "\n";
  for (const std::string& p : particles) out << p << "\n";
  return file;
}

// The message of the InputError read() throws ("" and a failure if none).
template <class Read>
std::string input_error_of(Read read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

bool contains(const std::string& text, const std::string& fragment) { return text.find(fragment) != std::string::npos; }

}  // namespace

// Measured on main: two unit spheres 1 apart started a run whose eta_r was −3.6.
TEST(StartingConfiguration, an_overlap_deeper_than_the_limit_is_refused_naming_both_lines) {
  const fs::path file = write_dat(support::temp_dir("deep_overlap") / "c.dat", {"2 2 2 1", "3 2 2 1", "6 6 6 1"});
  const std::string e = input_error_of([&] { read_configuration(file); });
  EXPECT_TRUE(contains(e, file.string() + ":4")) << e;
  EXPECT_TRUE(contains(e, "lines 3 and 4 overlap by 1")) << e;
  EXPECT_TRUE(contains(e, "accepted: up to 0.1")) << e;
}

// Found on main: coincident particles (and a radius 1e-300) died of SIGABRT (an uncaught RecoverableFailure).
TEST(StartingConfiguration, coincident_particles_and_a_vanishing_radius_are_refused_at_their_line) {
  const fs::path dir = support::temp_dir("coincident");
  const fs::path same = write_dat(dir / "same.dat", {"2 2 2 1", "6 6 6 1", "2 2 2 1"});
  const std::string e = input_error_of([&] { read_configuration(same); });
  EXPECT_TRUE(contains(e, same.string() + ":5") && contains(e, "overlap by 2 = 2 of their mean radius")) << e;
  const fs::path tiny = write_dat(dir / "tiny.dat", {"2 2 2 1", "4 4 4 1e-300", "6 6 6 1"});
  const std::string t = input_error_of([&] { read_configuration(tiny); });
  EXPECT_TRUE(contains(t, tiny.string() + ":4") && contains(t, "accepted: 0.001 to 1000")) << t;
}

TEST(StartingConfiguration, a_shallow_overlap_is_read_with_a_warning_saying_how_deep) {
  const fs::path file = write_dat(support::temp_dir("shallow_overlap") / "c.dat", {"2 2 2 1", "3.95 2 2 1", "6 6 6 1"});
  ::testing::internal::CaptureStderr();
  const Configuration c = read_configuration(file);
  const std::string warning = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(c.size(), 3u);
  EXPECT_TRUE(contains(warning, "warning") && contains(warning, "1 pairs overlap") &&
              contains(warning, "(lines 3 and 4) by 0.05 = 0.05 of their mean radius"))
      << warning;
}

// The LF_DEM packings in ../shared/data overlap nowhere (measured: deepest 0): read silently.
TEST(StartingConfiguration, the_lfdem_packings_read_without_a_warning) {
  for (const char* name : {"D3N200VF0.45Bidi1.4_0.5Cubic_1.dat", "D3N256VF0.56Bidi1.4_0.5Cubic_7_.dat",
                           "D3N512VF0.56Bidi1.4_0.5Cubic_1_.dat"}) {
    const fs::path file = support::lfdem_file(name);
    if (file.empty()) GTEST_SKIP() << "../shared/data/lfdem is absent";
    ::testing::internal::CaptureStderr();
    read_configuration(file);
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << name;
  }
}

// Found on main: 1e17 in a 14-wide box ran (its wrapped position had lost every digit).
TEST(StartingConfiguration, a_position_beyond_one_box_length_outside_is_refused_and_one_within_is_read) {
  const fs::path dir = support::temp_dir("outside");
  const fs::path far = write_dat(dir / "far.dat", {"2 2 2 1", "1e17 4 4 1", "8 8 8 1"}, 14);
  const std::string e = input_error_of([&] { read_configuration(far); });
  EXPECT_TRUE(contains(e, far.string() + ":4") && contains(e, "position x = 1e+17") && contains(e, "-14 ≤ x < 28"))
      << e;
  const fs::path near = write_dat(dir / "near.dat", {"2 2 2 1", "-3 4 4 1", "8 8 27 1"}, 14);
  EXPECT_EQ(read_configuration(near).positions[1].x(), -3.0);  // kept as written; the run wraps it
}

// Found on main: disp = 1e20 "finished" with none of the strain done (lost in the clock's rounding).
TEST(StartingConfiguration, a_lees_edwards_shift_beyond_the_strain_limit_is_refused_at_the_header) {
  const fs::path dir = support::temp_dir("shift");
  const fs::path file = write_dat(dir / "c.dat", {"2 2 2 1", "4.5 4 4 1", "6 6 6 1"}, 8, "1e20");
  const std::string e = input_error_of([&] { read_configuration(file); });
  EXPECT_TRUE(contains(e, file.string() + ":2") && contains(e, "accepted: |strain| ≤ 1e+06")) << e;
  const fs::path fine = write_dat(dir / "fine.dat", {"2 2 2 1", "4.5 4 4 1", "6 6 6 1"}, 8, "400");
  EXPECT_EQ(read_configuration(fine).strain, 50.0);
}

// Found on main: /dev/zero as a configuration read forever; a FIFO blocked in open().
TEST(StartingConfiguration, a_fifo_or_a_device_is_refused_before_it_is_opened) {
  const fs::path dir = support::temp_dir("not_regular");
  const fs::path fifo = dir / "fifo.dat";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const fs::path zero = dir / "zero.dat";
  fs::create_symlink("/dev/zero", zero);
  for (const fs::path& file : {fifo, zero, fs::path("/dev/zero")}) {
    const std::string e = input_error_of([&] { read_lfdem(file); });
    EXPECT_TRUE(contains(e, file.string()) && contains(e, "not a regular file")) << e;
  }
  const fs::path zero_h5 = dir / "zero.h5";
  fs::create_symlink("/dev/zero", zero_h5);
  EXPECT_TRUE(contains(input_error_of([&] { read_configuration(zero_h5); }), "not a regular file"));
}

TEST(StartingConfiguration, an_hdf5_configuration_meets_the_same_limits_naming_the_particles) {
  const fs::path dir = support::temp_dir("hdf5_limits");
  Configuration c;
  c.box = Box(8, 8, 8);
  c.positions = {{2, 2, 2}, {6, 6, 6}, {2.5, 2, 2}};
  c.radii = {1, 1, 1};
  write_configuration(dir / "c.h5", c);
  const std::string e = input_error_of([&] { read_configuration(dir / "c.h5"); });
  EXPECT_TRUE(contains(e, "/configuration: particles 0 and 2 overlap by 1.5")) << e;
  c.positions[2] = {2, 2, -9};
  write_configuration(dir / "c.h5", c);
  const std::string far = input_error_of([&] { read_configuration(dir / "c.h5"); });
  EXPECT_TRUE(contains(far, "/configuration: particle 2: position z = -9")) << far;
}
