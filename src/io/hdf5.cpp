#include "oobleck/io/hdf5.hpp"

#include "hdf5_integrity.hpp"

#include <algorithm>
#include <charconv>
#include <limits>
#include <system_error>
#include <utility>

#include <fmt/format.h>

#include "oobleck/io/output_directory.hpp"

namespace oobleck::hdf5 {

namespace fs = std::filesystem;

namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 rows must be contiguous for n × 3 datasets");

// Errors become exceptions; HDF5 must not also print its stack to stderr.
void silence_hdf5_error_printing() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

// The most specific message on HDF5's error stack (empty if none); clears the stack.
std::string hdf5_reason() {
  std::string innermost;
  auto take_first = [](unsigned n, const H5E_error2_t* entry, void* data) -> herr_t {
    if (n == 0 && entry->desc) *static_cast<std::string*>(data) = entry->desc;
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, take_first, &innermost);
  H5Eclear2(H5E_DEFAULT);
  return innermost;
}

[[noreturn]] void raise(const fs::path& file, const std::string& object, const std::string& what) {
  const std::string reason = hdf5_reason();
  throw Error(file, object, reason.empty() ? what : what + " (" + reason + ")");
}

Handle owned(hid_t id, Handle::Closer close, const Object& where, const std::string& what) {
  if (id < 0) raise(where.file_path(), where.path(), what);
  return Handle(id, close);
}

void check(herr_t status, const Object& where, const std::string& what) {
  if (status < 0) raise(where.file_path(), where.path(), what);
}

// Link-creation properties that make missing parent groups on the way ("snapshots/3").
Handle intermediate_groups(const Object& where) {
  Handle lcpl = owned(H5Pcreate(H5P_LINK_CREATE), H5Pclose, where, "cannot create link properties");
  check(H5Pset_create_intermediate_group(lcpl.id(), 1), where, "cannot set link properties");
  return lcpl;
}

// size = H5T_VARIABLE, or the bytes of a fixed-length string including its terminating NUL.
// Links and attributes of a group kept in its object header (checksummed) rather than in a
// fractal heap (not checksummed: libhdf5 1.10 frees garbage after reading a corrupted one).
constexpr unsigned kMaxCompact = 65535;  // the most the format allows

void keep_compact(hid_t group_creation, const Object& where, const std::string& what) {
  check(H5Pset_link_phase_change(group_creation, kMaxCompact, kMaxCompact), where, what);
  check(H5Pset_attr_phase_change(group_creation, kMaxCompact, kMaxCompact), where, what);
}

Handle string_type(const Object& where, std::size_t size, H5T_cset_t cset = H5T_CSET_UTF8) {
  Handle type = owned(H5Tcopy(H5T_C_S1), H5Tclose, where, "cannot create string type");
  check(H5Tset_size(type.id(), size), where, "cannot create string type");
  check(H5Tset_cset(type.id(), cset), where, "cannot create string type");
  if (size != H5T_VARIABLE) check(H5Tset_strpad(type.id(), H5T_STR_NULLTERM), where, "cannot create string type");
  return type;
}

// Data is cut into chunks of at most this many bytes (the default chunk cache holds one whole).
constexpr std::size_t kChunkBytes = std::size_t{1} << 20;

const char* class_name(H5T_class_t c) {
  switch (c) {
    case H5T_INTEGER: return "integer";
    case H5T_FLOAT: return "float";
    case H5T_STRING: return "string";
    case H5T_COMPOUND: return "compound";
    case H5T_ENUM: return "enum";
    case H5T_ARRAY: return "array";
    default: return "other";
  }
}

// The whole string as a number, or nothing.
bool parse_double(const std::string& text, double& value) {
  const char* first = text.data();
  const char* last = first + text.size();
  while (first < last && (*first == ' ' || *first == '\t')) ++first;
  while (last > first && (last[-1] == ' ' || last[-1] == '\t')) --last;
  if (first == last) return false;
  if (*first == '+') ++first;  // from_chars rejects a leading '+'
  const auto [end, ec] = std::from_chars(first, last, value);
  return ec == std::errc{} && end == last;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

Error::Error(const fs::path& file, const std::string& object, const std::string& description)
    : std::runtime_error("HDF5 file '" + file.string() + "', object '" + object + "': " + description),
      file_(file),
      object_(object),
      description_(description) {}

Handle::Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)), close_(other.close_) {}

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    close();
    id_ = std::exchange(other.id_, H5I_INVALID_HID);
    close_ = other.close_;
  }
  return *this;
}

Handle::~Handle() { close(); }

void Handle::close() noexcept {
  if (id_ >= 0 && close_) close_(id_);
  id_ = H5I_INVALID_HID;
}

// ---------------------------------------------------------------------------------------------

Object::Object(Handle handle, std::shared_ptr<FileState> file, std::string path)
    : handle_(std::move(handle)), file_(std::move(file)), path_(std::move(path)) {}

void Object::fail(const std::string& what) const { raise(file_->path, path_, what); }

std::string Object::child_path(const std::string& name) const {
  if (!name.empty() && name.front() == '/') return name;
  return path_ == "/" ? "/" + name : path_ + "/" + name;
}

bool Object::has_attribute(const std::string& name) const {
  const htri_t found = H5Aexists(id(), name.c_str());
  if (found < 0) fail("cannot look up attribute '" + name + "'");
  return found > 0;
}

Handle Object::open_attribute(const std::string& name) const {
  if (!has_attribute(name)) fail("no attribute '" + name + "'");
  return owned(H5Aopen(id(), name.c_str(), H5P_DEFAULT), H5Aclose, *this, "cannot open attribute '" + name + "'");
}

namespace {

// Creates (replacing) a scalar attribute of the given file type and writes one value.
void write_scalar_attribute(const Object& where, const std::string& name, hid_t file_type, hid_t mem_type,
                            const void* value) {
  const htri_t found = H5Aexists(where.id(), name.c_str());
  if (found < 0) raise(where.file_path(), where.path(), "cannot look up attribute '" + name + "'");
  if (found > 0) check(H5Adelete(where.id(), name.c_str()), where, "cannot replace attribute '" + name + "'");
  Handle space = owned(H5Screate(H5S_SCALAR), H5Sclose, where, "cannot create dataspace");
  Handle attribute = owned(H5Acreate2(where.id(), name.c_str(), file_type, space.id(), H5P_DEFAULT, H5P_DEFAULT),
                           H5Aclose, where, "cannot create attribute '" + name + "'");
  check(H5Awrite(attribute.id(), mem_type, value), where, "cannot write attribute '" + name + "'");
}

struct AttributeType {
  Handle type;
  H5T_class_t type_class;
};

// The attribute's type, after checking it holds exactly one value.
AttributeType single_value_type(const Object& where, const Handle& attribute, const std::string& name) {
  Handle space = owned(H5Aget_space(attribute.id()), H5Sclose, where, "cannot read attribute '" + name + "'");
  const hssize_t count = H5Sget_simple_extent_npoints(space.id());
  if (count != 1)
    raise(where.file_path(), where.path(), fmt::format("attribute '{}' holds {} values, expected one", name, count));
  Handle type = owned(H5Aget_type(attribute.id()), H5Tclose, where, "cannot read attribute '" + name + "'");
  const H5T_class_t type_class = H5Tget_class(type.id());
  return {std::move(type), type_class};
}

}  // namespace

void Object::write_attribute(const std::string& name, double value) {
  write_scalar_attribute(*this, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}

void Object::write_attribute(const std::string& name, std::int64_t value) {
  write_scalar_attribute(*this, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value);
}

void Object::write_attribute(const std::string& name, const std::string& value) {
  const Handle type = string_type(*this, value.size() + 1);
  write_scalar_attribute(*this, name, type.id(), type.id(), value.c_str());
}

std::vector<std::string> Object::attribute_names() const {
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return 0;
  };
  hsize_t index = 0;
  check(H5Aiterate2(id(), H5_INDEX_NAME, H5_ITER_INC, &index, collect, &names), *this, "cannot list attributes");
  return names;
}

double Object::read_attribute_double(const std::string& name) const {
  const Handle attribute = open_attribute(name);
  const AttributeType t = single_value_type(*this, attribute, name);
  if (t.type_class != H5T_FLOAT && t.type_class != H5T_INTEGER)
    fail(fmt::format("attribute '{}' is a {}, expected a number", name, class_name(t.type_class)));
  double value = 0;
  check(H5Aread(attribute.id(), H5T_NATIVE_DOUBLE, &value), *this, "cannot read attribute '" + name + "'");
  return value;
}

std::int64_t Object::read_attribute_int64(const std::string& name) const {
  const Handle attribute = open_attribute(name);
  const AttributeType t = single_value_type(*this, attribute, name);
  if (t.type_class != H5T_INTEGER)
    fail(fmt::format("attribute '{}' is a {}, expected an integer", name, class_name(t.type_class)));
  std::int64_t value = 0;
  check(H5Aread(attribute.id(), H5T_NATIVE_INT64, &value), *this, "cannot read attribute '" + name + "'");
  return value;
}

std::string Object::read_attribute_string(const std::string& name) const {
  const Handle attribute = open_attribute(name);
  const AttributeType t = single_value_type(*this, attribute, name);
  if (t.type_class != H5T_STRING)
    fail(fmt::format("attribute '{}' is a {}, expected a string", name, class_name(t.type_class)));
  const std::string what = "cannot read attribute '" + name + "'";
  const H5T_cset_t cset = H5Tget_cset(t.type.id());
  const htri_t variable = H5Tis_variable_str(t.type.id());
  if (variable < 0) fail(what);
  if (variable > 0) {
    if (file_->variable_length_strings_refused)
      fail(fmt::format("attribute '{}' is a variable-length string, which this file's format never writes "
                       "(the file is corrupted)", name));
    if (file_->global_heaps_checked == 0)
      file_->global_heaps_checked = global_heaps_well_formed(file_->path, file_length_size(id())) ? 1 : -1;
    if (file_->global_heaps_checked < 0)
      fail(fmt::format("attribute '{}' is a variable-length string and the file's global heap, where such strings "
                       "live, is corrupted", name));
    const Handle mem_type = string_type(*this, H5T_VARIABLE, cset);
    char* text = nullptr;
    check(H5Aread(attribute.id(), mem_type.id(), &text), *this, what);
    std::string value = text ? text : "";
    H5free_memory(text);
    return value;
  }
  // Fixed length (e.g. written by h5py from bytes): read into size + 1 so nothing is cut.
  const std::size_t size = H5Tget_size(t.type.id());
  if (size == 0 || size > H5Aget_storage_size(attribute.id()))
    fail(fmt::format("attribute '{}' claims a {}-byte string in {} bytes of storage", name, size,
                     H5Aget_storage_size(attribute.id())));
  Handle mem_type = owned(H5Tcopy(H5T_C_S1), H5Tclose, *this, what);
  check(H5Tset_size(mem_type.id(), size + 1), *this, what);
  check(H5Tset_cset(mem_type.id(), cset), *this, what);
  check(H5Tset_strpad(mem_type.id(), H5T_STR_NULLTERM), *this, what);
  std::string buffer(size + 1, '\0');
  check(H5Aread(attribute.id(), mem_type.id(), buffer.data()), *this, what);
  buffer.resize(buffer.find('\0'));
  if (H5Tget_strpad(t.type.id()) == H5T_STR_SPACEPAD) buffer.erase(buffer.find_last_not_of(' ') + 1);
  return buffer;
}

std::string Object::read_attribute_as_string(const std::string& name) const {
  H5T_class_t type_class;
  {
    const Handle attribute = open_attribute(name);
    type_class = single_value_type(*this, attribute, name).type_class;
  }
  switch (type_class) {
    case H5T_STRING: return read_attribute_string(name);
    case H5T_INTEGER: return std::to_string(read_attribute_int64(name));
    case H5T_FLOAT: return fmt::format("{}", read_attribute_double(name));
    default: fail(fmt::format("attribute '{}' is a {}, expected a number or a string", name, class_name(type_class)));
  }
}

bool Object::has_fixed_length_string_attribute(const std::string& name) const {
  if (!has_attribute(name)) return false;
  const Handle attribute = open_attribute(name);
  const AttributeType t = single_value_type(*this, attribute, name);
  return t.type_class == H5T_STRING && H5Tis_variable_str(t.type.id()) == 0;
}

double Object::read_attribute_as_double(const std::string& name) const {
  H5T_class_t type_class;
  {
    const Handle attribute = open_attribute(name);
    type_class = single_value_type(*this, attribute, name).type_class;
  }
  if (type_class != H5T_STRING) return read_attribute_double(name);
  const std::string text = read_attribute_string(name);
  double value = 0;
  if (!parse_double(text, value)) fail(fmt::format("attribute '{}' is the string '{}', not a number", name, text));
  return value;
}

// ---------------------------------------------------------------------------------------------

std::vector<hsize_t> Dataset::shape() const {
  Handle space = owned(H5Dget_space(id()), H5Sclose, *this, "cannot read dataspace");
  const int rank = H5Sget_simple_extent_ndims(space.id());
  if (rank < 0) fail("cannot read dataspace");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) check(H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr), *this, "cannot read dataspace");
  return dims;
}

std::size_t Dataset::rows() const {
  const auto dims = shape();
  return dims.empty() ? 1 : static_cast<std::size_t>(dims.front());
}

hsize_t Dataset::check_layout(int rank, hsize_t columns, bool integer_only) const {
  const auto dims = shape();
  if (static_cast<int>(dims.size()) != rank) fail(fmt::format("is {}-D, expected {}-D", dims.size(), rank));
  if (rank == 2 && dims[1] != columns) fail(fmt::format("is {} × {}, expected n × {}", dims[0], dims[1], columns));
  Handle type = owned(H5Dget_type(id()), H5Tclose, *this, "cannot read datatype");
  const H5T_class_t type_class = H5Tget_class(type.id());
  const bool numeric = type_class == H5T_INTEGER || (!integer_only && type_class == H5T_FLOAT);
  if (!numeric)
    fail(fmt::format("holds {} data, expected {}", class_name(type_class), integer_only ? "integers" : "numbers"));
  return dims[0];
}

void Dataset::read_all(void* buffer, hid_t mem_type) const {
  if (H5Dread(id(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer) >= 0) return;
  const std::string reason = hdf5_reason();
  if (reason.find("Fletcher32") != std::string::npos || reason.find("checksum") != std::string::npos)
    fail("the stored data does not match its checksum (the file is corrupted)");
  throw Error(file_->path, path_, reason.empty() ? "cannot read dataset" : "cannot read dataset (" + reason + ")");
}

std::vector<double> Dataset::read_doubles() const {
  std::vector<double> values(check_layout(1, 1, false));
  if (!values.empty()) read_all(values.data(), H5T_NATIVE_DOUBLE);
  return values;
}

std::vector<Vec3> Dataset::read_vec3s() const {
  std::vector<Vec3> rows(check_layout(2, 3, false));
  if (!rows.empty()) read_all(rows.data()->data(), H5T_NATIVE_DOUBLE);
  return rows;
}

std::vector<std::int64_t> Dataset::read_int64s() const {
  std::vector<std::int64_t> values(check_layout(1, 1, true));
  if (!values.empty()) read_all(values.data(), H5T_NATIVE_INT64);
  return values;
}

std::vector<std::int32_t> Dataset::read_int32s() const {
  // Through int64 so an out-of-range value is an error, not HDF5's silent clipping.
  const std::vector<std::int64_t> wide = read_int64s();
  std::vector<std::int32_t> values;
  values.reserve(wide.size());
  for (std::int64_t v : wide) {
    if (v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max())
      fail(fmt::format("holds {}, which does not fit in 32 bits", v));
    values.push_back(static_cast<std::int32_t>(v));
  }
  return values;
}

// ---------------------------------------------------------------------------------------------

bool Group::exists(const std::string& path) const {
  // H5Lexists needs every parent to exist, so walk the path one component at a time.
  std::string prefix = (!path.empty() && path.front() == '/') ? "/" : "";
  std::size_t begin = 0;
  while (begin <= path.size()) {
    std::size_t end = path.find('/', begin);
    if (end == std::string::npos) end = path.size();
    if (end > begin) {
      if (!prefix.empty() && prefix.back() != '/') prefix += '/';
      prefix += path.substr(begin, end - begin);
      const htri_t found = H5Lexists(id(), prefix.c_str(), H5P_DEFAULT);
      if (found < 0) fail("cannot look up '" + prefix + "'");
      if (found == 0) return false;
    }
    begin = end + 1;
  }
  return true;
}

Group Group::open_group(const std::string& path) const {
  if (!exists(path)) fail("no group '" + path + "'");
  Handle group = owned(H5Gopen2(id(), path.c_str(), H5P_DEFAULT), H5Gclose, *this, "cannot open group '" + path + "'");
  return Group(std::move(group), file_, child_path(path));
}

Group Group::group(const std::string& path) {
  if (exists(path)) return open_group(path);
  const Handle lcpl = intermediate_groups(*this);
  const Handle gcpl = owned(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, *this, "cannot create group properties");
  keep_compact(gcpl.id(), *this, "cannot set group properties");
  Handle group = owned(H5Gcreate2(id(), path.c_str(), lcpl.id(), gcpl.id(), H5P_DEFAULT), H5Gclose, *this,
                       "cannot create group '" + path + "'");
  return Group(std::move(group), file_, child_path(path));
}

std::vector<std::string> Group::child_names() const {
  std::vector<std::string> names;
  // Generic parameter: the link-info struct is H5L_info_t in 1.10 and H5L_info2_t in 1.12.
  auto collect = [](hid_t, const char* name, const auto*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return 0;
  };
  hsize_t index = 0;
  check(H5Literate(id(), H5_INDEX_NAME, H5_ITER_INC, &index, collect, &names), *this, "cannot list group");
  return names;
}

void Group::remove_if_exists(const std::string& name) {
  if (exists(name)) check(H5Ldelete(id(), name.c_str(), H5P_DEFAULT), *this, "cannot replace '" + name + "'");
}

Dataset Group::write_array(const std::string& name, const void* data, hid_t file_type, hid_t mem_type,
                           const std::vector<hsize_t>& dims) {
  remove_if_exists(name);
  const std::string what = "cannot write dataset '" + name + "'";
  Handle space = owned(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose, *this, what);
  hsize_t count = 1;
  for (hsize_t d : dims) count *= d;
  // Chunked with Fletcher32 so a flipped bit is an error on read; an empty dataset has no chunk.
  Handle dcpl = owned(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, *this, what);
  if (count > 0) {
    const std::size_t row_bytes = H5Tget_size(file_type) * static_cast<std::size_t>(count / dims[0]);
    std::vector<hsize_t> chunk = dims;
    chunk[0] = std::clamp<hsize_t>(kChunkBytes / std::max<std::size_t>(row_bytes, 1), 1, dims[0]);
    check(H5Pset_chunk(dcpl.id(), static_cast<int>(chunk.size()), chunk.data()), *this, what);
    check(H5Pset_fletcher32(dcpl.id()), *this, what);
  }
  const Handle lcpl = intermediate_groups(*this);
  Handle dataset = owned(H5Dcreate2(id(), name.c_str(), file_type, space.id(), lcpl.id(), dcpl.id(), H5P_DEFAULT),
                         H5Dclose, *this, "cannot create dataset '" + name + "'");
  if (count > 0) check(H5Dwrite(dataset.id(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), *this, what);
  return Dataset(std::move(dataset), file_, child_path(name));
}

Dataset Group::write(const std::string& name, const std::vector<double>& values) {
  return write_array(name, values.data(), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {values.size()});
}

Dataset Group::write(const std::string& name, const std::vector<Vec3>& rows) {
  return write_array(name, rows.empty() ? nullptr : rows.data()->data(), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                     {rows.size(), 3});
}

Dataset Group::write(const std::string& name, const std::vector<std::int64_t>& values) {
  return write_array(name, values.data(), H5T_STD_I64LE, H5T_NATIVE_INT64, {values.size()});
}

Dataset Group::write(const std::string& name, const std::vector<std::int32_t>& values) {
  return write_array(name, values.data(), H5T_STD_I32LE, H5T_NATIVE_INT32, {values.size()});
}

Dataset Group::dataset(const std::string& name) const {
  if (!exists(name)) fail("no dataset '" + name + "'");
  Handle dataset =
      owned(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose, *this, "cannot open dataset '" + name + "'");
  return Dataset(std::move(dataset), file_, child_path(name));
}

// ---------------------------------------------------------------------------------------------

namespace {

// What every created file shares: the 1.10 format (checksummed superblock, object headers and
// chunk indexes; readers older than HDF5 1.10 cannot open it) and a compact root group.
void set_created_file_format(const fs::path& path, hid_t fapl, hid_t fcpl) {
  if (H5Pset_libver_bounds(fapl, H5F_LIBVER_V110, H5F_LIBVER_V110) < 0) raise(path, "/", "cannot set the file format");
  if (H5Pset_link_phase_change(fcpl, kMaxCompact, kMaxCompact) < 0 ||
      H5Pset_attr_phase_change(fcpl, kMaxCompact, kMaxCompact) < 0)
    raise(path, "/", "cannot set the root group's properties");
}

void require_folder(const fs::path& path) {
  std::error_code ec;
  const fs::path folder = path.parent_path();
  if (!folder.empty() && !fs::is_directory(folder, ec))
    throw Error(path, "/", "cannot create file: folder '" + folder.string() + "' does not exist");
}

}  // namespace

namespace {
// A new file in the created-file format, in memory (core driver, 1 MiB steps, no backing
// store: only save_atomically() writes it).
hid_t create_file(const fs::path& path) {
  silence_hdf5_error_printing();
  require_folder(path);
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose), fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  if (!fapl.valid() || !fcpl.valid()) raise(path, "/", "cannot create file properties");
  if (H5Pset_fapl_core(fapl.id(), std::size_t{1} << 20, 0) < 0)
    raise(path, "/", "cannot select the in-memory driver");
  set_created_file_format(path, fapl.id(), fcpl.id());
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.id(), fapl.id());
  if (id < 0) raise(path, "/", "cannot create file in memory");
  return id;
}
}  // namespace

File File::create_in_memory(const fs::path& path) {
  return File(Handle(create_file(path), H5Fclose), std::make_shared<FileState>(FileState{path}), "/");
}

void File::save_atomically() {
  check(H5Fflush(id(), H5F_SCOPE_GLOBAL), *this, "cannot flush file");
  const ssize_t size = H5Fget_file_image(id(), nullptr, 0);
  if (size < 0) fail("cannot read the file image");
  std::string image(static_cast<std::size_t>(size), '\0');
  if (H5Fget_file_image(id(), image.data(), image.size()) != size) fail("cannot read the file image");
  repair_superblock_checksum(image);  // libhdf5 1.10.8 leaves it stale in the image
  try {
    write_file_atomically(file_->path, image);
  } catch (const std::system_error& e) {
    throw Error(file_->path, "/", e.what());
  }
}

namespace {
hid_t open_file(const fs::path& path, unsigned flags) {
  silence_hdf5_error_printing();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path, "/", "file does not exist");
  const hid_t id = H5Fopen(path.c_str(), flags, H5P_DEFAULT);
  if (id < 0) raise(path, "/", flags == H5F_ACC_RDONLY ? "cannot open file for reading" : "cannot open file for writing");
  return id;
}
}  // namespace

File File::open_read_only(const fs::path& path) {
  return File(Handle(open_file(path, H5F_ACC_RDONLY), H5Fclose), std::make_shared<FileState>(FileState{path}), "/");
}

File File::open_read_write(const fs::path& path) {
  return File(Handle(open_file(path, H5F_ACC_RDWR), H5Fclose), std::make_shared<FileState>(FileState{path}), "/");
}

}  // namespace oobleck::hdf5
