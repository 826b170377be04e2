// Thin RAII wrappers over the HDF5 C API: files, groups, datasets, attributes, every id owned.
// Not a layout: what goes where in run.h5 or a configuration file is decided by its writer.
#pragma once

#include <hdf5.h>

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "oobleck/geometry/vec3.hpp"

namespace oobleck::hdf5 {

// Any HDF5 failure. what() = "HDF5 file '<file>', object '<object>': <description>", where
// the description says what was attempted and, when HDF5 knows, why it failed.
class Error : public std::runtime_error {
 public:
  Error(const std::filesystem::path& file, const std::string& object, const std::string& description);
  const std::filesystem::path& file() const { return file_; }
  const std::string& object() const { return object_; }           // path inside the file
  const std::string& description() const { return description_; }  // without the file name

 private:
  std::filesystem::path file_;
  std::string object_;
  std::string description_;
};

// Owns one hid_t and closes it with the matching H5*close. Movable, not copyable.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer close) : id_(id), close_(close) {}
  Handle(Handle&& other) noexcept;
  Handle& operator=(Handle&& other) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle();

  hid_t id() const { return id_; }  // borrowed: the Handle still owns it
  bool valid() const { return id_ >= 0; }

 private:
  void close() noexcept;
  hid_t id_ = H5I_INVALID_HID;
  Closer close_ = nullptr;
};

// What every object opened from one file shares: its path and how far its variable-length
// strings are trusted (libhdf5 can loop forever reading one from a corrupted global heap).
struct FileState {
  std::filesystem::path path;
  bool variable_length_strings_refused = false;
  int global_heaps_checked = 0;  // 0 not yet, 1 every collection well formed, -1 one is not
};

// A group or dataset inside a file: its id, where it lives (for messages) and its attributes.
// Attributes are scalars: double, int64, or UTF-8 string. Strings are written fixed-length
// (nothing to follow on read); variable-length ones (older files, h5py) are still read, after
// checking the file's global heap collections are well formed. Writing an existing attribute
// replaces it.
class Object {
 public:
  const std::filesystem::path& file_path() const { return file_->path; }
  const std::string& path() const { return path_; }  // absolute path inside the file, e.g. "/timeseries"
  hid_t id() const { return handle_.id(); }           // borrowed, for calls this wrapper lacks

  void write_attribute(const std::string& name, double value);
  void write_attribute(const std::string& name, std::int64_t value);
  template <std::integral Integer>  // any other integer (and bool, as 0/1) is stored as int64
  void write_attribute(const std::string& name, Integer value) {
    write_attribute(name, static_cast<std::int64_t>(value));
  }
  void write_attribute(const std::string& name, const std::string& value);
  void write_attribute(const std::string& name, const char* value) { write_attribute(name, std::string(value)); }

  bool has_attribute(const std::string& name) const;
  std::vector<std::string> attribute_names() const;  // in name order
  double read_attribute_double(const std::string& name) const;  // float or integer attribute
  std::int64_t read_attribute_int64(const std::string& name) const;  // integer attribute only
  std::string read_attribute_string(const std::string& name) const;  // string attribute only
  // For attributes whose type is not known in advance (e.g. every case key in /parameters):
  // a number is formatted in its shortest round-trip form; a string is parsed as a number
  // (the whole string, else Error).
  std::string read_attribute_as_string(const std::string& name) const;
  double read_attribute_as_double(const std::string& name) const;
  // True for a fixed-length string attribute (what this wrapper writes), false for any other.
  bool has_fixed_length_string_attribute(const std::string& name) const;

 protected:
  Object(Handle handle, std::shared_ptr<FileState> file, std::string path);
  [[noreturn]] void fail(const std::string& what) const;  // throws Error naming this object
  std::string child_path(const std::string& name) const;
  Handle open_attribute(const std::string& name) const;

  Handle handle_;
  std::shared_ptr<FileState> file_;
  std::string path_;
};

// An existing dataset: its shape, its contents, its attributes (units, descriptions). Data
// written by Group::write carries HDF5's Fletcher32 checksum; a read that does not match it
// throws Error naming the dataset (older files without checksums read as before).
class Dataset : public Object {
 public:
  std::vector<hsize_t> shape() const;
  std::size_t rows() const;  // extent along the first dimension

  std::vector<double> read_doubles() const;  // 1-D, float or integer data
  std::vector<Vec3> read_vec3s() const;      // 2-D, n × 3
  std::vector<std::int64_t> read_int64s() const;  // 1-D, integer data
  std::vector<std::int32_t> read_int32s() const;  // 1-D, integer data that fits in 32 bits

 protected:
  friend class Group;
  using Object::Object;

 private:
  // Rows after checking rank, the second extent (rank 2) and the type class; then the read.
  hsize_t check_layout(int rank, hsize_t columns, bool integer_only) const;
  void read_all(void* buffer, hid_t mem_type) const;
};

// A group: creates or opens child groups (nested paths like "snapshots/3" work) and writes
// or reads datasets by name. Writing a dataset that exists replaces it.
class Group : public Object {
 public:
  Group group(const std::string& path);             // open, or create with any missing parents
  Group open_group(const std::string& path) const;  // must exist
  bool exists(const std::string& path) const;       // a link at this (relative or absolute) path
  std::vector<std::string> child_names() const;     // links directly in this group, in name order
  // An external link `name` to `object` in `file` (relative to this file's folder): h5py and
  // h5dump follow it; oobleck's own reader opens the target itself, with its checks.
  void link_external(const std::string& name, const std::string& file, const std::string& object);
  // The target file of the external link `name` as stored; empty for any other kind of link.
  std::string external_link_file(const std::string& name) const;
  // The paths (relative to this group) of every external link at or below it, in name order;
  // hard links are followed, no link is (HDF5's H5Lvisit).
  std::vector<std::string> external_links() const;

  Dataset write(const std::string& name, const std::vector<double>& values);
  Dataset write(const std::string& name, const std::vector<Vec3>& rows);  // n × 3
  Dataset write(const std::string& name, const std::vector<std::int64_t>& values);
  Dataset write(const std::string& name, const std::vector<std::int32_t>& values);

  Dataset dataset(const std::string& name) const;  // must exist
  std::vector<double> read_doubles(const std::string& name) const { return dataset(name).read_doubles(); }
  std::vector<Vec3> read_vec3s(const std::string& name) const { return dataset(name).read_vec3s(); }
  std::vector<std::int64_t> read_int64s(const std::string& name) const { return dataset(name).read_int64s(); }
  std::vector<std::int32_t> read_int32s(const std::string& name) const { return dataset(name).read_int32s(); }

 protected:
  using Object::Object;

 private:
  void remove_if_exists(const std::string& name);
  Dataset write_array(const std::string& name, const void* data, hid_t file_type, hid_t mem_type,
                      const std::vector<hsize_t>& dims);
};

// An HDF5 file, also its root group "/". Closing the last object of a file closes it.
// Created files use the HDF5 1.10 format: superblock, object headers (with their attributes)
// and chunk indexes carry checksums, so corrupted metadata is an Error rather than a misread.
class File : public Group {
 public:
  // A new file kept in memory (HDF5's core driver, nothing on disk) until save_atomically()
  // writes it to `path`. What every writer of run and configuration files uses: HDF5 then
  // never meets a failed disk write, which in 1.10 leaves a half-closed file in its id table
  // that H5close crashes on at exit (SIGSEGV after "disk full").
  static File create_in_memory(const std::filesystem::path& path);
  static File open_read_only(const std::filesystem::path& path);
  // Edits in place, as libhdf5 goes (tests that craft damaged files): a failed disk write
  // meets the 1.10 crash above. Nothing oobleck writes goes this way.
  static File open_read_write(const std::filesystem::path& path);

  // A format that never writes variable-length strings calls this after recognizing its file:
  // any found later (in this object or what is opened from it) is corruption, an Error.
  void refuse_variable_length_strings() { file_->variable_length_strings_refused = true; }
  // A create_in_memory() file's bytes written to its path all or nothing (write_file_atomically
  // in io/output_directory.hpp): a full disk is an Error naming the bytes needed and free, and
  // the file on disk is left as it was. The file stays open.
  void save_atomically();

 private:
  using Group::Group;
};

}  // namespace oobleck::hdf5
