// The HDF5 lock, handles and path helpers of the artifact layer (see
// hdf5_support.h).
#include "io/hdf5_support.h"

#include <sstream>

namespace aeroid::hdf5 {

std::unique_lock<std::recursive_mutex> Lock() {
  static std::recursive_mutex mutex;
  std::unique_lock<std::recursive_mutex> lock(mutex);
  static const bool quiet = [] {
    H5open();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)quiet;
  return lock;
}

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    Reset();
    id_ = other.id_;
    other.id_ = H5I_INVALID_HID;
  }
  return *this;
}

void Handle::Reset() {
  if (id_ >= 0) {
    auto lock = Lock();
    H5Idec_ref(id_);
  }
  id_ = H5I_INVALID_HID;
}

namespace {
herr_t KeepInnermost(unsigned, const H5E_error2_t* error, void* data) {
  auto* text = static_cast<std::string*>(data);
  if (error->desc && *error->desc) *text = error->desc;
  return 0;
}
}  // namespace

std::string LastErrorText() {
  auto lock = Lock();
  std::string text;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, KeepInnermost, &text);
  return text;
}

std::string ReasonSuffix() {
  const std::string text = LastErrorText();
  return text.empty() ? "" : " (" + text + ")";
}

bool IsValidObjectPath(const std::string& path) {
  if (path.empty() || path[0] != '/') return false;
  if (path == "/") return true;
  if (path.back() == '/') return false;
  if (path.find("//") != std::string::npos) return false;
  for (const std::string& part : SplitObjectPath(path))
    if (part == "." || part == "..") return false;
  return true;
}

std::vector<std::string> SplitObjectPath(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '/'))
    if (!part.empty()) parts.push_back(part);
  return parts;
}

std::string ParentPath(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos || slash == 0) return "/";
  return path.substr(0, slash);
}

std::string JoinObjectPath(const std::string& parent, const std::string& name) {
  return parent == "/" ? "/" + name : parent + "/" + name;
}

bool ObjectExists(hid_t file, const std::string& path) {
  auto lock = Lock();
  std::string prefix;
  for (const std::string& part : SplitObjectPath(path)) {
    prefix += "/" + part;
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return true;
}

ObjectKind KindOf(hid_t file, const std::string& path) {
  auto lock = Lock();
  Handle object(H5Oopen(file, path.c_str(), H5P_DEFAULT));
  if (!object.valid()) return ObjectKind::kOther;
  switch (H5Iget_type(object.get())) {
    case H5I_GROUP:
      return ObjectKind::kGroup;
    case H5I_DATASET:
      return ObjectKind::kDataset;
    default:
      return ObjectKind::kOther;
  }
}

namespace {
herr_t CollectLink(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}
herr_t CollectAttribute(hid_t, const char* name, const H5A_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}
}  // namespace

std::vector<std::string> ChildNames(hid_t group) {
  auto lock = Lock();
  std::vector<std::string> names;
  hsize_t index = 0;
  H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &index, CollectLink, &names);
  return names;
}

std::vector<std::string> AttributeNames(hid_t object) {
  auto lock = Lock();
  std::vector<std::string> names;
  hsize_t index = 0;
  H5Aiterate2(object, H5_INDEX_NAME, H5_ITER_INC, &index, CollectAttribute, &names);
  return names;
}

Handle FileAccess() {
  auto lock = Lock();
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18);
  H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
  H5Pset_file_locking(fapl.get(), false, true);
  return fapl;
}

Handle FixedStringType(size_t size) {
  auto lock = Lock();
  Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), size == 0 ? 1 : size);
  H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  return type;
}

}  // namespace aeroid::hdf5
