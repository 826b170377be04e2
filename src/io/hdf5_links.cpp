// External links of hdf5::Group (run.h5 → its snapshot files): apart from hdf5.cpp, which
// holds the objects every file has.
#include <string>
#include <vector>

#include "oobleck/io/hdf5.hpp"

namespace oobleck::hdf5 {

void Group::link_external(const std::string& name, const std::string& file, const std::string& object) {
  remove_if_exists(name);
  const Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  if (!lcpl.valid() || H5Pset_create_intermediate_group(lcpl.id(), 1) < 0) fail("cannot create link properties");
  if (H5Lcreate_external(file.c_str(), object.c_str(), id(), name.c_str(), lcpl.id(), H5P_DEFAULT) < 0)
    fail("cannot link '" + name + "' to " + file);
}

std::string Group::external_link_file(const std::string& name) const {
  H5L_info_t info{};
  if (H5Lget_info(id(), name.c_str(), &info, H5P_DEFAULT) < 0) fail("cannot look up '" + name + "'");
  if (info.type != H5L_TYPE_EXTERNAL) return {};
  // The stored value: a flags byte, then the file name and the object path, each NUL-terminated.
  std::string value(info.u.val_size, '\0');
  if (H5Lget_val(id(), name.c_str(), value.data(), value.size(), H5P_DEFAULT) < 0)
    fail("cannot read the link '" + name + "'");
  const bool two_strings = value.size() > 2 && value.back() == '\0' && value.find('\0', 1) < value.size() - 1;
  unsigned flags = 0;
  const char* file = nullptr;
  const char* object = nullptr;
  if (!two_strings || H5Lunpack_elink_val(value.data(), value.size(), &flags, &file, &object) < 0 || file == nullptr)
    fail("the external link '" + name + "' is malformed");
  return file;
}

std::vector<std::string> Group::external_links() const {
  std::vector<std::string> links;
  const auto visit = [](hid_t, const char* name, const H5L_info_t* info, void* data) -> herr_t {
    if (info->type == H5L_TYPE_EXTERNAL) static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return 0;
  };
  if (H5Lvisit(id(), H5_INDEX_NAME, H5_ITER_INC, visit, &links) < 0) fail("cannot list the links");
  return links;
}

}  // namespace oobleck::hdf5
