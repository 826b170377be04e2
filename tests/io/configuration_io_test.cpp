// Configuration files (LF_DEM text, oobleck HDF5) and the HDF5 wrapper underneath them.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "oobleck/io/configuration_io.hpp"
#include "oobleck/io/hdf5.hpp"
#include "oobleck/util/errors.hpp"
#include "test_support.hpp"

using namespace oobleck;
namespace fs = std::filesystem;
namespace support = oobleck::testing;

namespace {

struct LfdemFile {
  const char* name;
  std::size_t np1, np2;
  double side, vf;
};

const LfdemFile lfdem_files[] = {
    {"D3N200VF0.45Bidi1.4_0.5Cubic_1.dat", 147, 53, 13.9626, 0.45},
    {"D3N256VF0.56Bidi1.4_0.5Cubic_7_.dat", 188, 68, 14.0978545900672, 0.56},
    {"D3N512VF0.56Bidi1.4_0.5Cubic_1_.dat", 375, 137, 17.7759557369854, 0.56},
};

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

void expect_identical(const Configuration& a, const Configuration& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.radii.size(), b.radii.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(a.positions[i][k], b.positions[i][k]) << "particle " << i;
    EXPECT_EQ(a.radii[i], b.radii[i]) << "particle " << i;
  }
  EXPECT_EQ(a.box.lx(), b.box.lx());
  EXPECT_EQ(a.box.ly(), b.box.ly());
  EXPECT_EQ(a.box.lz(), b.box.lz());
}

// Runs read, expects an InputError whose message contains every fragment.
template <class Read>
void expect_input_error(Read read, const std::vector<std::string>& fragments) {
  try {
    read();
    ADD_FAILURE() << "no InputError; expected one containing '" << fragments.front() << "'";
  } catch (const InputError& e) {
    for (const auto& fragment : fragments)
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
          << "message: " << e.what() << "\nmissing: " << fragment;
  }
}

Configuration sheared_random_configuration(unsigned seed) {
  const Configuration placed = support::random_configuration(60, 0.3, seed);
  Configuration c;
  c.box = placed.box;
  c.strain = 0.37;  // not exactly representable: exercises full-precision writing
  // Placed without overlaps at strain 0: keep those that do not overlap across the sheared
  // Lees-Edwards boundary either (a reader refuses a deep overlap).
  for (std::size_t i = 0; i < placed.size(); ++i) {
    bool apart = true;
    for (std::size_t j = 0; j < c.size() && apart; ++j)
      apart = c.box.minimum_image(c.positions[j] - placed.positions[i], c.strain).norm() > placed.radii[i] + c.radii[j];
    if (!apart) continue;
    c.positions.push_back(placed.positions[i]);
    c.radii.push_back(placed.radii[i]);
  }
  return c;
}

const std::string lfdem_header = "# np1 np2 vf lx ly lz vf1 vf2 disp\n";

}  // namespace

// ---------------------------------------------------------------------------------------------
// LF_DEM text

TEST(ConfigurationIo, reads_each_lfdem_file_with_the_header_counts_and_box) {
  for (const auto& expected : lfdem_files) {
    const fs::path file = support::lfdem_file(expected.name);
    if (file.empty()) GTEST_SKIP() << "../shared/data/lfdem is absent: LF_DEM files not checked";
    SCOPED_TRACE(expected.name);
    const Configuration c = read_configuration(file);
    ASSERT_EQ(c.size(), expected.np1 + expected.np2);
    std::size_t small = 0, large = 0;
    for (double a : c.radii) (a == 1.0 ? small : large) += 1;
    EXPECT_EQ(small, expected.np1);
    EXPECT_EQ(large, expected.np2);
    EXPECT_EQ(c.box.lx(), expected.side);
    EXPECT_EQ(c.box.ly(), expected.side);
    EXPECT_EQ(c.box.lz(), expected.side);
    EXPECT_EQ(c.strain, 0.0);
    EXPECT_NEAR(c.volume_fraction(), expected.vf, 1e-3);
    for (const Vec3& x : c.positions)
      for (int k = 0; k < 3; ++k) {
        EXPECT_GE(x[k], 0.0);
        EXPECT_LT(x[k], expected.side);
      }
  }
}

TEST(ConfigurationIo, lfdem_round_trip_is_exact) {
  const fs::path dir = support::temp_dir("lfdem_round_trip");
  const Configuration original = sheared_random_configuration(3);
  write_lfdem(dir / "conf.dat", original);
  const Configuration copy = read_lfdem(dir / "conf.dat");
  expect_identical(original, copy);
  // LF_DEM stores disp = strain · lz, so strain comes back up to that product's rounding.
  EXPECT_DOUBLE_EQ(copy.strain, original.strain);
}

TEST(ConfigurationIo, lfdem_writer_output_reads_back_as_the_same_file) {
  const fs::path file = support::lfdem_file(lfdem_files[1].name);
  if (file.empty()) GTEST_SKIP() << "../shared/data/lfdem is absent";
  const fs::path dir = support::temp_dir("lfdem_rewrite");
  const Configuration original = read_lfdem(file);
  write_lfdem(dir / "a.dat", original);
  write_lfdem(dir / "b.dat", read_lfdem(dir / "a.dat"));
  expect_identical(original, read_lfdem(dir / "a.dat"));
  std::ifstream a(dir / "a.dat"), b(dir / "b.dat");
  const std::string text_a((std::istreambuf_iterator<char>(a)), {}), text_b((std::istreambuf_iterator<char>(b)), {});
  EXPECT_EQ(text_a, text_b);
  EXPECT_EQ(text_a.rfind("# np1 np2 vf lx ly lz vf1 vf2 disp dispx\n# 188 68 ", 0), 0u) << text_a.substr(0, 120);
}

// LF_DEM's reader (Configuration.h, setMetadataBase) maps the names of line 1 to the values of
// line 2 and takes the Lees-Edwards shift from dispx (0 when absent): the written shift must be there.
TEST(ConfigurationIo, lfdem_writer_puts_the_shift_where_lfdem_reads_it) {
  const fs::path dir = support::temp_dir("lfdem_dispx");
  const Configuration original = sheared_random_configuration(4);
  write_lfdem(dir / "conf.dat", original);
  std::ifstream in(dir / "conf.dat");
  std::string names_line, values_line;
  std::getline(in, names_line);
  std::getline(in, values_line);
  const auto fields = [](const std::string& line) {
    std::istringstream in_line(line);
    return std::vector<std::string>(std::istream_iterator<std::string>(in_line), {});
  };
  const auto names = fields(names_line), values = fields(values_line);
  ASSERT_EQ(names.size(), values.size()) << "LF_DEM refuses a header whose two lines differ in length";
  std::map<std::string, std::string> header;
  for (std::size_t k = 1; k < names.size(); ++k) header[names[k]] = values[k];  // [0] is '#'
  ASSERT_TRUE(header.count("dispx")) << names_line;
  EXPECT_EQ(std::stod(header["dispx"]), original.strain * original.box.lz());
  EXPECT_EQ(header["disp"], header["dispx"]);
  EXPECT_EQ(std::stod(header["lx"]), original.box.lx());
}

TEST(ConfigurationIo, lfdem_shift_is_read_from_dispx_or_disp_in_any_order) {
  const fs::path dir = support::temp_dir("lfdem_shift_keys");
  const std::string particle = "1 2 3 1\n";
  const struct {
    const char* name;
    std::string header;
    double strain;
  } cases[] = {
      {"dispx_only", "# np1 np2 vf lx ly lz vf1 vf2 dispx\n# 1 0 0.1 10 10 8 0.1 0 2\n", 0.25},
      {"disp_only", "# np1 np2 vf lx ly lz vf1 vf2 disp\n# 1 0 0.1 10 10 8 0.1 0 4\n", 0.5},
      {"both_equal", "# np1 np2 vf lx ly lz vf1 vf2 disp dispx\n# 1 0 0.1 10 10 8 0.1 0 -2 -2\n", -0.25},
      {"reordered_with_dispy", "# lz dispx dispy np2 np1 vf vf1 vf2 lx ly\n# 8 6 0 0 1 0.1 0.1 0 10 10\n", 0.75},
      {"no_shift", "# np1 np2 vf lx ly lz vf1 vf2\n# 1 0 0.1 10 10 8 0.1 0\n", 0.0},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    write_text(dir / (std::string(c.name) + ".dat"), c.header + particle);
    const Configuration read = read_lfdem(dir / (std::string(c.name) + ".dat"));
    EXPECT_EQ(read.strain, c.strain);
    EXPECT_EQ(read.box.lx(), 10.0);
    EXPECT_EQ(read.box.lz(), 8.0);
    ASSERT_EQ(read.size(), 1u);
  }
}

TEST(ConfigurationIo, lfdem_header_with_conflicting_or_unknown_names_is_an_input_error) {
  const fs::path dir = support::temp_dir("lfdem_header_names");
  const std::string particle = "1 2 3 1\n";
  const struct {
    const char* name;
    std::string header;
    std::string line;
    std::vector<std::string> says;
  } cases[] = {
      {"shifts_differ", "# np1 np2 vf lx ly lz vf1 vf2 disp dispx\n# 1 0 0.1 10 10 8 0.1 0 2 3\n", ":2: ",
       {"disp = 2 and dispx = 3 differ"}},
      {"dispy", "# np1 np2 vf lx ly lz vf1 vf2 dispx dispy\n# 1 0 0.1 10 10 8 0.1 0 2 1\n", ":2: ", {"dispy = 1"}},
      {"unknown", "# np1 np2 vf lx ly lz vf1 vf2 radius_in\n# 1 0 0.1 10 10 8 0.1 0 2\n", ":1: ",
       {"unknown name 'radius_in'", "dispx"}},
      {"twice", "# np1 np2 vf lx ly lz vf1 vf2 dispx dispx\n# 1 0 0.1 10 10 8 0.1 0 2 2\n", ":1: ",
       {"name 'dispx' appears twice"}},
      {"missing", "# np1 np2 vf lx ly vf1 vf2 dispx\n# 1 0 0.1 10 10 0.1 0 2\n", ":1: ", {"missing name 'lz'"}},
      {"infinite_shift", "# np1 np2 vf lx ly lz vf1 vf2 dispx\n# 1 0 0.1 10 10 8 0.1 0 inf\n", ":2: ",
       {"dispx = 'inf' is not a finite number"}},
      {"infinite_volume", "# np1 np2 vf lx ly lz vf1 vf2 dispx\n# 1 0 0.1 1e200 10 1e200 0.1 0 0\n", ":2: ",
       {"lx · ly · lz = 1e+200 · 10 · 1e+200 is not a finite volume"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path file = dir / (std::string(c.name) + ".dat");
    write_text(file, c.header + particle);
    std::vector<std::string> fragments{file.string() + c.line};
    fragments.insert(fragments.end(), c.says.begin(), c.says.end());
    expect_input_error([&] { read_configuration(file); }, fragments);
  }
}

TEST(ConfigurationIo, lfdem_accepts_trailing_spaces_crlf_and_blank_lines) {
  const fs::path dir = support::temp_dir("lfdem_lenient");
  write_text(dir / "c.dat", "# np1 np2 vf lx ly lz vf1 vf2 disp \r\n# 1 1 0.1 10 10 10 0.05 0.05 2.5 \r\n"
                            "1 2 3 1 \r\n\r\n4.5e0 +5 6 1.4\t\r\n\n");
  const Configuration c = read_lfdem(dir / "c.dat");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.positions[1], Vec3(4.5, 5, 6));
  EXPECT_EQ(c.radii[1], 1.4);
  EXPECT_EQ(c.strain, 0.25);
}

TEST(ConfigurationIo, malformed_lfdem_files_name_the_line) {
  const fs::path dir = support::temp_dir("lfdem_malformed");
  struct Case {
    const char* name;
    std::string text;
    std::string line;
    std::string says;
  };
  const std::string counts = "# 1 2 0.1 10 10 10 0.05 0.05 0\n";
  const std::vector<Case> cases = {
      {"three_numbers", lfdem_header + counts + "1 2 3 1\n1 2 3\n1 2 3 1\n", ":4: ", "expected 4 numbers 'x y z a', found 3"},
      {"not_a_number", lfdem_header + counts + "1 2 3 1\n1 2 3 1\n1 two 3 1\n", ":5: ", "'two' is not a number"},
      {"trailing_junk", lfdem_header + counts + "1 2 3 1x\n", ":3: ", "'1x' is not a number"},
      {"too_few", lfdem_header + counts + "1 2 3 1\n1 2 3 1\n", ":2: ", "np1 + np2 = 3 particles, but the file has 2"},
      {"too_many", lfdem_header + counts + "1 2 3 1\n1 2 3 1\n1 2 3 1\n1 2 3 1\n", ":6: ", "more particle lines"},
      {"negative_radius", lfdem_header + counts + "1 2 3 1\n1 2 3 -1.4\n1 2 3 1\n", ":4: ", "radius a = -1.4"},
      {"zero_radius", lfdem_header + counts + "1 2 3 0\n", ":3: ", "radius a = 0"},
      {"nan_position", lfdem_header + counts + "nan 2 3 1\n", ":3: ", "not finite"},
      {"header_names", "# np1 np2 phi lx ly lz\n" + counts, ":1: ", "expected the LF_DEM header"},
      {"no_header", "1 2 3 1\n", ":1: ", "expected the LF_DEM header"},
      {"eight_values", lfdem_header + "# 1 2 0.1 10 10 10 0.05 0.05\n", ":2: ", "9 numbers"},
      {"fractional_count", lfdem_header + "# 1.5 2 0.1 10 10 10 0.05 0.05 0\n", ":2: ", "np1 = 1.5"},
      {"zero_box", lfdem_header + "# 1 0 0.1 10 10 0 0.05 0.05 0\n1 2 3 1\n", ":2: ", "lz = 0 is out of range"},
      {"empty", "", ":1: ", "file is empty"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path file = dir / (std::string(c.name) + ".dat");
    write_text(file, c.text);
    expect_input_error([&] { read_configuration(file); }, {file.string() + c.line, c.says});
  }
}

// Found by tests/fuzz/lfdem_fuzz: the header's count was reserved before any line was read,
// so "# 188 616622628600 ..." asked for ~100 GB and died of bad_alloc (ASan: out of memory).
TEST(ConfigurationIo, a_header_claiming_more_particles_than_the_file_holds_is_an_input_error) {
  const fs::path dir = support::temp_dir("huge_count");
  const fs::path file = dir / "huge.dat";
  write_text(file, lfdem_header + "# 188 616622628600 0.2 16 16 16 0.1 0.1 0\n1 2 3 1\n");
  expect_input_error([&] { read_configuration(file); }, {file.string() + ":2", "header says np1 + np2 = 616622628788"});
}

TEST(ConfigurationIo, missing_file_is_an_input_error_naming_it) {
  const fs::path dir = support::temp_dir("missing");
  for (const char* name : {"absent.dat", "absent.h5"})
    expect_input_error([&] { read_configuration(dir / name); }, {(dir / name).string(), "does not exist"});
}

TEST(ConfigurationIo, unknown_extension_is_an_input_error) {
  const fs::path dir = support::temp_dir("extension");
  write_text(dir / "conf.xyz", lfdem_header + "# 1 0 0.1 10 10 10 0.1 0 0\n1 2 3 1\n");
  for (const char* name : {"conf.xyz", "conf"}) {
    expect_input_error([&] { read_configuration(dir / name); }, {(dir / name).string(), ".dat", ".txt", ".h5", ".hdf5"});
    expect_input_error([&] { write_configuration(dir / name, support::random_configuration(4, 0.1, 1)); },
                       {(dir / name).string(), ".dat"});
  }
}

// ---------------------------------------------------------------------------------------------
// oobleck HDF5

TEST(ConfigurationIo, hdf5_round_trip_is_exact) {
  const fs::path dir = support::temp_dir("hdf5_round_trip");
  const Configuration original = sheared_random_configuration(5);
  write_configuration(dir / "conf.h5", original);
  const Configuration copy = read_configuration(dir / "conf.h5");
  expect_identical(original, copy);
  EXPECT_EQ(copy.strain, original.strain);

  const hdf5::File file = hdf5::File::open_read_only(dir / "conf.h5");
  const hdf5::Group group = file.open_group("configuration");
  EXPECT_EQ(group.read_attribute_string("format"), "oobleck-configuration-1");
  const hsize_t n = original.size();
  EXPECT_EQ(group.dataset("positions").shape(), (std::vector<hsize_t>{n, 3}));
  EXPECT_EQ(group.dataset("radii").shape(), (std::vector<hsize_t>{n}));
}

TEST(ConfigurationIo, lfdem_and_hdf5_copies_are_identical) {
  const fs::path source = support::lfdem_file(lfdem_files[2].name);
  if (source.empty()) GTEST_SKIP() << "../shared/data/lfdem is absent";
  const fs::path dir = support::temp_dir("copies");
  const Configuration original = read_configuration(source);
  write_configuration(dir / "copy.hdf5", original);
  const Configuration from_hdf5 = read_configuration(dir / "copy.hdf5");
  expect_identical(original, from_hdf5);
  EXPECT_EQ(from_hdf5.strain, original.strain);
  write_configuration(dir / "copy.TXT", from_hdf5);
  expect_identical(original, read_configuration(dir / "copy.TXT"));
}

TEST(ConfigurationIo, configuration_in_a_run_file_subgroup_round_trips) {
  const fs::path dir = support::temp_dir("subgroup");
  const Configuration first = sheared_random_configuration(7), second = sheared_random_configuration(8);
  {
    hdf5::File run = hdf5::File::create_in_memory(dir / "run.h5");
    hdf5::Group initial = run.group("initial_configuration");
    write_configuration(initial, first);
    hdf5::Group snapshot = run.group("snapshots/3");
    write_configuration(snapshot, second);
    write_configuration(snapshot, second);  // rewriting a snapshot replaces it
    run.save_atomically();
  }
  const hdf5::File run = hdf5::File::open_read_only(dir / "run.h5");
  expect_identical(read_configuration(run.open_group("initial_configuration")), first);
  expect_identical(read_configuration(run.open_group("snapshots/3")), second);
}

TEST(ConfigurationIo, hdf5_file_with_a_bad_layout_is_an_input_error_naming_it) {
  const fs::path dir = support::temp_dir("bad_layout");
  const Configuration c = support::random_configuration(8, 0.1, 2);
  {
    hdf5::File file = hdf5::File::create_in_memory(dir / "no_group.h5");
    file.group("other");
    file.save_atomically();
  }
  expect_input_error([&] { read_configuration(dir / "no_group.h5"); },
                     {(dir / "no_group.h5").string() + ": ", "no group 'configuration'"});
  {
    hdf5::File file = hdf5::File::create_in_memory(dir / "wrong_format.h5");
    hdf5::Group g = file.group("configuration");
    write_configuration(g, c);
    g.write_attribute("format", "something-else-2");
    file.save_atomically();
  }
  expect_input_error([&] { read_configuration(dir / "wrong_format.h5"); },
                     {"wrong_format.h5: /configuration: format = 'something-else-2'", "oobleck-configuration-1"});
  {
    hdf5::File file = hdf5::File::create_in_memory(dir / "short_radii.h5");
    hdf5::Group g = file.group("configuration");
    write_configuration(g, c);
    g.write("radii", std::vector<double>{1.0, 1.4});
    file.save_atomically();
  }
  expect_input_error([&] { read_configuration(dir / "short_radii.h5"); }, {"short_radii.h5: ", "8 positions but 2 radii"});
  {
    hdf5::File file = hdf5::File::create_in_memory(dir / "flat_positions.h5");
    hdf5::Group g = file.group("configuration");
    write_configuration(g, c);
    g.write("positions", std::vector<double>(24, 1.0));
    file.save_atomically();
  }
  expect_input_error([&] { read_configuration(dir / "flat_positions.h5"); },
                     {"flat_positions.h5: ", "/configuration/positions", "1-D, expected 2-D"});
  {
    hdf5::File file = hdf5::File::create_in_memory(dir / "bad_box.h5");
    hdf5::Group g = file.group("configuration");
    write_configuration(g, c);
    g.write_attribute("ly", -2.0);
    file.save_atomically();
  }
  expect_input_error([&] { read_configuration(dir / "bad_box.h5"); }, {"bad_box.h5: /configuration: ly = -2 is out of range (accepted: > 0)"});
  write_text(dir / "text.h5", "not an HDF5 file\n");
  expect_input_error([&] { read_configuration(dir / "text.h5"); }, {"text.h5: ", "cannot open file for reading"});
}

// ---------------------------------------------------------------------------------------------
// HDF5 wrapper

TEST(Hdf5, handles_are_movable_and_not_copyable) {
  static_assert(!std::is_copy_constructible_v<hdf5::File> && !std::is_copy_assignable_v<hdf5::File>);
  static_assert(!std::is_copy_constructible_v<hdf5::Group> && !std::is_copy_constructible_v<hdf5::Dataset>);
  static_assert(std::is_nothrow_move_constructible_v<hdf5::Handle>);
  const fs::path dir = support::temp_dir("hdf5_move");
  hdf5::File file = hdf5::File::create_in_memory(dir / "m.h5");
  hdf5::Group a = file.group("a");
  hdf5::Group moved = std::move(a);
  moved.write_attribute("x", 1.5);
  hdf5::File other = std::move(file);
  EXPECT_EQ(other.open_group("a").read_attribute_double("x"), 1.5);
}

TEST(Hdf5, datasets_round_trip) {
  const fs::path dir = support::temp_dir("hdf5_datasets");
  const std::vector<double> doubles{1.0, -2.5, 1e-300, 0.1};
  const std::vector<Vec3> rows{{1, 2, 3}, {4, 5, 6.25}};
  const std::vector<std::int64_t> wide{1, -2, std::int64_t{1} << 50};
  const std::vector<std::int32_t> narrow{7, -8, 9};
  {
    hdf5::File file = hdf5::File::create_in_memory(dir / "d.h5");
    hdf5::Group g = file.group("data");
    g.write("doubles", doubles);
    g.write("rows", rows);
    g.write("wide", wide);
    g.write("narrow", narrow);
    g.write("empty", std::vector<double>{});
    g.write("doubles", doubles);  // rewriting replaces
    file.save_atomically();
  }
  const hdf5::File file = hdf5::File::open_read_only(dir / "d.h5");
  const hdf5::Group g = file.open_group("data");
  EXPECT_EQ(g.read_doubles("doubles"), doubles);
  EXPECT_EQ(g.read_vec3s("rows"), rows);
  EXPECT_EQ(g.read_int64s("wide"), wide);
  EXPECT_EQ(g.read_int32s("narrow"), narrow);
  EXPECT_EQ(g.read_doubles("narrow"), (std::vector<double>{7, -8, 9}));  // integers read as numbers
  EXPECT_TRUE(g.read_doubles("empty").empty());
  EXPECT_THROW(g.read_int32s("wide"), hdf5::Error);    // 2^50 does not fit
  EXPECT_THROW(g.read_int64s("doubles"), hdf5::Error);  // no silent truncation of floats
  EXPECT_THROW(g.read_vec3s("doubles"), hdf5::Error);
}

TEST(Hdf5, nested_groups_are_created_found_and_listed) {
  const fs::path dir = support::temp_dir("hdf5_groups");
  hdf5::File file = hdf5::File::create_in_memory(dir / "g.h5");
  hdf5::Group snapshot = file.group("snapshots/3");
  EXPECT_EQ(snapshot.path(), "/snapshots/3");
  file.group("snapshots/10");
  file.group("timeseries");
  EXPECT_TRUE(file.exists("snapshots"));
  EXPECT_TRUE(file.exists("snapshots/3"));
  EXPECT_TRUE(file.exists("/snapshots/3"));
  EXPECT_TRUE(file.open_group("snapshots").exists("3"));
  EXPECT_FALSE(file.exists("snapshots/4"));
  EXPECT_FALSE(file.exists("absent/child/grandchild"));
  EXPECT_EQ(file.child_names(), (std::vector<std::string>{"snapshots", "timeseries"}));
  EXPECT_EQ(file.open_group("snapshots").child_names(), (std::vector<std::string>{"10", "3"}));
  EXPECT_EQ(file.group("snapshots/3").path(), "/snapshots/3");  // opens the existing one
}

TEST(Hdf5, attributes_round_trip) {
  const fs::path dir = support::temp_dir("hdf5_attributes");
  {
    hdf5::File file = hdf5::File::create_in_memory(dir / "a.h5");
    hdf5::Group parameters = file.group("parameters");
    parameters.write_attribute("flow.shear_rate", 0.1);
    parameters.write_attribute("system.n", std::int64_t{512});
    parameters.write_attribute("system.seed", 7);   // int → int64
    parameters.write_attribute("hydrodynamics.stokes_drag", true);  // bool → 0/1
    parameters.write_attribute("hydrodynamics.lubrication", "tangential");
    parameters.write_attribute("output.file", std::string("run ü.h5"));
    parameters.write_attribute("numeric_text", " 2.5e-3 ");
    parameters.write_attribute("flow.shear_rate", 0.2);  // rewriting replaces
    file.write_attribute("oobleck_version", "0.1.0");    // on the root group
    // A fixed-length string, as h5py writes from bytes: read like any other string.
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, 5);
    H5Tset_strpad(type, H5T_STR_NULLPAD);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t attribute = H5Acreate2(parameters.id(), "fixed", type, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(attribute, type, "abcde");
    H5Aclose(attribute);
    H5Sclose(space);
    H5Tclose(type);
    file.save_atomically();
  }
  const hdf5::File file = hdf5::File::open_read_only(dir / "a.h5");
  const hdf5::Group p = file.open_group("parameters");
  EXPECT_EQ(p.attribute_names(), (std::vector<std::string>{"fixed", "flow.shear_rate", "hydrodynamics.lubrication",
                                                            "hydrodynamics.stokes_drag", "numeric_text", "output.file",
                                                            "system.n", "system.seed"}));
  EXPECT_EQ(p.read_attribute_double("flow.shear_rate"), 0.2);
  EXPECT_EQ(p.read_attribute_int64("system.n"), 512);
  EXPECT_EQ(p.read_attribute_int64("system.seed"), 7);
  EXPECT_EQ(p.read_attribute_int64("hydrodynamics.stokes_drag"), 1);
  EXPECT_EQ(p.read_attribute_string("hydrodynamics.lubrication"), "tangential");
  EXPECT_EQ(p.read_attribute_string("output.file"), "run ü.h5");
  EXPECT_EQ(p.read_attribute_string("fixed"), "abcde");
  EXPECT_EQ(file.read_attribute_string("oobleck_version"), "0.1.0");
  EXPECT_TRUE(p.has_attribute("system.n"));
  EXPECT_FALSE(p.has_attribute("system.phi"));

  // Type not known in advance.
  EXPECT_EQ(p.read_attribute_as_string("flow.shear_rate"), "0.2");
  EXPECT_EQ(p.read_attribute_as_string("system.n"), "512");
  EXPECT_EQ(p.read_attribute_as_string("hydrodynamics.lubrication"), "tangential");
  EXPECT_EQ(p.read_attribute_as_double("system.n"), 512.0);
  EXPECT_EQ(p.read_attribute_as_double("flow.shear_rate"), 0.2);
  EXPECT_EQ(p.read_attribute_as_double("numeric_text"), 2.5e-3);
  EXPECT_EQ(p.read_attribute_double("system.n"), 512.0);  // integers read as numbers

  EXPECT_THROW(p.read_attribute_as_double("hydrodynamics.lubrication"), hdf5::Error);
  EXPECT_THROW(p.read_attribute_int64("flow.shear_rate"), hdf5::Error);
  EXPECT_THROW(p.read_attribute_string("system.n"), hdf5::Error);
  EXPECT_THROW(p.read_attribute_double("system.phi"), hdf5::Error);
}

TEST(Hdf5, failures_name_the_file_and_the_object) {
  const fs::path dir = support::temp_dir("hdf5_errors");
  const fs::path path = dir / "e.h5";
  {
    hdf5::File file = hdf5::File::create_in_memory(path);
    file.group("timeseries").write("strain", std::vector<double>{1, 2});
    file.save_atomically();
  }
  auto expect_error = [&](auto action, const std::vector<std::string>& fragments) {
    try {
      action();
      ADD_FAILURE() << "no hdf5::Error";
    } catch (const hdf5::Error& e) {
      EXPECT_EQ(e.file(), path);
      for (const auto& fragment : fragments)
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what() << "\nmissing: " << fragment;
    }
  };
  const hdf5::File file = hdf5::File::open_read_only(path);
  expect_error([&] { file.open_group("timeseries").dataset("viscosity"); },
               {path.string(), "'/timeseries'", "no dataset 'viscosity'"});
  expect_error([&] { file.open_group("snapshots/1"); }, {path.string(), "no group 'snapshots/1'"});
  expect_error([&] { file.open_group("timeseries").read_attribute_double("units"); },
               {"'/timeseries'", "no attribute 'units'"});
  expect_error([&] { file.open_group("timeseries").dataset("strain").read_vec3s(); },
               {"'/timeseries/strain'", "is 1-D, expected 2-D"});
  expect_error([&] {
    hdf5::File again = hdf5::File::open_read_only(path);
    again.group("timeseries").write("time", std::vector<double>{0.0});  // read-only file
  },
               {path.string(), "cannot create dataset 'time'"});
  EXPECT_THROW(hdf5::File::open_read_only(dir / "absent.h5"), hdf5::Error);
  EXPECT_THROW(hdf5::File::create_in_memory(dir / "no_such_dir" / "x.h5"), hdf5::Error);
}
