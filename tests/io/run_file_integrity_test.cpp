// What protects run.h5 against damage on disk: fixed-length strings (libhdf5 loops forever
// on a corrupted variable-length one), Fletcher32 checksums on every dataset, checksummed
// metadata; older files with variable-length strings still read. Every zeroed 4 KiB block
// of a real run file is an input error or leaves the content intact, within seconds.
#include <array>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <string>
#include <vector>

#include "oobleck/io/hdf5.hpp"
#include "run_file_corruption.hpp"

namespace fs = std::filesystem;
using oobleck::testing::outcome_name;
using oobleck::testing::ReadOutcome;

namespace {

// Rewrites every string attribute of the file as a variable-length one, as files were written
// before fixed-length strings.
void make_strings_variable_length(const fs::path& file) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  auto convert_object = [](hid_t object, const char* name, const H5O_info_t*, void*) -> herr_t {
    const hid_t o = H5Oopen(object, name, H5P_DEFAULT);
    std::vector<std::pair<std::string, std::string>> strings;
    auto collect = [](hid_t o, const char* attribute, const H5A_info_t*, void* data) -> herr_t {
      const hid_t a = H5Aopen(o, attribute, H5P_DEFAULT);
      const hid_t t = H5Aget_type(a);
      if (H5Tget_class(t) == H5T_STRING && H5Tis_variable_str(t) == 0) {
        std::string value(H5Tget_size(t), '\0');
        H5Aread(a, t, value.data());
        value.resize(value.find('\0'));
        static_cast<std::vector<std::pair<std::string, std::string>>*>(data)->emplace_back(attribute, value);
      }
      H5Tclose(t);
      H5Aclose(a);
      return 0;
    };
    hsize_t index = 0;
    H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_INC, &index, collect, &strings);
    const hid_t vlen = H5Tcopy(H5T_C_S1);
    H5Tset_size(vlen, H5T_VARIABLE);
    H5Tset_cset(vlen, H5T_CSET_UTF8);
    const hid_t scalar = H5Screate(H5S_SCALAR);
    for (const auto& [attribute, value] : strings) {
      H5Adelete(o, attribute.c_str());
      const hid_t a = H5Acreate2(o, attribute.c_str(), vlen, scalar, H5P_DEFAULT, H5P_DEFAULT);
      const char* text = value.c_str();
      H5Awrite(a, vlen, &text);
      H5Aclose(a);
    }
    H5Sclose(scalar);
    H5Tclose(vlen);
    H5Oclose(o);
    return 0;
  };
  // Files of that age had no /provenance (it came after fixed-length strings, and is refused
  // with variable-length ones).
  if (H5Lexists(f, "provenance", H5P_DEFAULT) > 0) H5Ldelete(f, "provenance", H5P_DEFAULT);
  ASSERT_GE(H5Ovisit(f, H5_INDEX_NAME, H5_ITER_INC, convert_object, nullptr), 0);
  H5Fclose(f);
}

class RunFileIntegrity : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = oobleck::testing::temp_dir("run_file_integrity");
    file_ = oobleck::testing::write_tiny_run(dir_);
    oobleck::RunRecord r = oobleck::read_run_file(file_);
    expected_ = oobleck::testing::fingerprint(r);
    r.provenance.reset();
    expected_older_ = oobleck::testing::fingerprint(r);
  }
  fs::path dir_, file_;
  std::string expected_, expected_older_;  // the file's content, and without the provenance older files lack
};

TEST_F(RunFileIntegrity, strings_are_written_fixed_length) {
  const auto f = oobleck::hdf5::File::open_read_only(file_);
  for (const char* name : {"format", "version", "status"})
    EXPECT_TRUE(f.has_fixed_length_string_attribute(name)) << name;
  EXPECT_TRUE(f.open_group("parameters").has_fixed_length_string_attribute("case_toml"));
  EXPECT_TRUE(f.open_group("timeseries").dataset("strain").has_fixed_length_string_attribute("units"));
  EXPECT_TRUE(f.open_group("checkpoint").has_fixed_length_string_attribute("format"));
}

TEST_F(RunFileIntegrity, older_files_with_variable_length_strings_still_read) {
  make_strings_variable_length(file_);
  EXPECT_FALSE(oobleck::hdf5::File::open_read_only(file_).has_fixed_length_string_attribute("format"));
  EXPECT_EQ(oobleck::testing::read_in_child(file_, expected_older_), ReadOutcome::same);
  EXPECT_EQ(oobleck::testing::run_binary({"info", file_.string()}), 0);
}

TEST_F(RunFileIntegrity, corrupted_global_heap_of_an_older_file_is_an_error_not_a_hang) {
  make_strings_variable_length(file_);
  std::string bytes = oobleck::testing::file_bytes(file_);
  const std::size_t at = bytes.find("GCOL");
  ASSERT_NE(at, std::string::npos);
  // A zeroed free-space object: libhdf5 1.10 walks it with a step of 0 bytes, forever.
  const std::size_t end = std::min(bytes.size(), at + 4096);
  std::fill(bytes.begin() + static_cast<std::ptrdiff_t>(at + 16), bytes.begin() + static_cast<std::ptrdiff_t>(end),
            '\0');
  oobleck::testing::write_bytes(file_, bytes);
  EXPECT_EQ(oobleck::testing::read_in_child(file_, expected_, 10), ReadOutcome::input_error);
  oobleck::testing::expect_unreadable(file_, {"global heap", "corrupted"});
}

TEST_F(RunFileIntegrity, a_variable_length_string_in_a_new_file_is_corruption) {
  {
    auto f = oobleck::hdf5::File::open_read_write(file_);
    const hid_t vlen = H5Tcopy(H5T_C_S1);
    H5Tset_size(vlen, H5T_VARIABLE);
    const hid_t scalar = H5Screate(H5S_SCALAR);
    ASSERT_GE(H5Adelete(f.id(), "status"), 0);
    const hid_t a = H5Acreate2(f.id(), "status", vlen, scalar, H5P_DEFAULT, H5P_DEFAULT);
    const char* text = "finished";
    H5Awrite(a, vlen, &text);
    H5Aclose(a), H5Sclose(scalar), H5Tclose(vlen);
  }
  oobleck::testing::expect_unreadable(file_, {"'status'", "variable-length", "corrupted"});
}

TEST_F(RunFileIntegrity, a_flipped_bit_in_a_dataset_fails_its_checksum) {
  // Each dataset by its path in run.h5, and the file holding it (a snapshot's is its own file).
  const fs::path snapshot = file_.parent_path() / "run_snapshots" / "2.h5";
  const std::vector<std::array<std::string, 3>> cases{
      {"/checkpoint/positions", file_.string(), "/checkpoint/positions"},
      {"/checkpoint/history", file_.string(), "/checkpoint/history"},
      {"/timeseries/viscosity", file_.string(), "/timeseries/viscosity"},
      {"/snapshots/2/contacts/normal_force", snapshot.string(), "/snapshot/contacts/normal_force"}};
  for (const auto& [dataset, holder, inside] : cases) {
    haddr_t address = HADDR_UNDEF;
    {
      const hid_t f = H5Fopen(holder.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      const hid_t d = H5Dopen2(f, inside.c_str(), H5P_DEFAULT);
      const hid_t space = H5Dget_space(d);
      hsize_t offset[2] = {0, 0}, size = 0;
      unsigned filter_mask = 0;
      ASSERT_GE(H5Dget_chunk_info(d, space, 0, offset, &filter_mask, &address, &size), 0)
          << dataset << " is not chunked";
      H5Sclose(space), H5Dclose(d), H5Fclose(f);
    }
    const std::string pristine = oobleck::testing::file_bytes(holder);
    std::string bytes = pristine;
    bytes[address + 3] ^= 0x10;
    oobleck::testing::write_bytes(holder, bytes);
    oobleck::testing::expect_unreadable(file_, {dataset, "checksum"});
    EXPECT_EQ(oobleck::testing::run_binary({"info", file_.string()}), 2) << dataset;
    oobleck::testing::write_bytes(holder, pristine);
  }
}

TEST_F(RunFileIntegrity, every_zeroed_block_is_an_error_or_harmless_never_a_hang_or_a_crash) {
  for (const bool older : {false, true}) {
    fs::path source = file_;
    if (older) {
      source = file_.parent_path() / "older.h5";
      fs::copy_file(file_, source, fs::copy_options::overwrite_existing);
      make_strings_variable_length(source);
    }
    const std::string bytes = oobleck::testing::file_bytes(source);
    int refused = 0;
    for (std::size_t at = 0; at < bytes.size(); at += 4096) {
      std::string damaged = bytes;
      std::fill(damaged.begin() + static_cast<std::ptrdiff_t>(at),
                damaged.begin() + static_cast<std::ptrdiff_t>(std::min(bytes.size(), at + 4096)), '\0');
      const fs::path file = file_.parent_path() / "zeroed.h5";
      oobleck::testing::write_bytes(file, damaged);
      const ReadOutcome o = oobleck::testing::read_in_child(file, older ? expected_older_ : expected_, 10);
      // Older files carry no checksums and keep their strings in an unchecked global heap: a
      // zeroed block there can change what they read (never a crash or a hang). Files of this
      // version read the same or are refused.
      const bool misread_allowed = older && o == ReadOutcome::different;
      EXPECT_TRUE(o == ReadOutcome::input_error || o == ReadOutcome::same || misread_allowed)
          << (older ? "older file" : "file") << ", block at " << at << ": " << outcome_name(o);
      refused += o == ReadOutcome::input_error;
    }
    EXPECT_GT(refused, 0);
  }
}

}  // namespace
