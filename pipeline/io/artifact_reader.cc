// ArtifactReader (see artifact.h): opens an artifact, checks its schema name
// and version, and reads typed datasets and attributes, checking unit, type
// and shape; every problem is an InputError naming the file and object path.
#include <filesystem>
#include <sstream>
#include <utility>

#include "core/error.h"
#include "core/units.h"
#include "io/artifact.h"
#include "io/hdf5_support.h"

namespace aeroid {
namespace fs = std::filesystem;
using hdf5::Handle;

struct internal::ReaderState {
  std::string path;
  Handle file;
  int version = 0;
};
using State = internal::ReaderState;

namespace {

const char* kRerun =
    "The artifact is incomplete or has another layout; re-run the stage that wrote it";

[[noreturn]] void Problem(const State& s, const std::string& object, const std::string& problem,
                          const std::string& what_to_do = kRerun) {
  throw InputError(ArtifactWhere(s.path, object), problem, what_to_do);
}

// Opens an existing object or throws naming what is missing. Tries the open
// first and looks for the reason only when it fails (the common case is fast).
Handle OpenObject(const State& s, const std::string& object, const char* kind) {
  AEROID_CHECK_MSG(hdf5::IsValidObjectPath(object), "bad object path '" + object + "'");
  Handle o(H5Oopen(s.file.get(), object.c_str(), H5P_DEFAULT));
  if (o.valid()) return o;
  const std::string reason = hdf5::ReasonSuffix();
  if (!hdf5::ObjectExists(s.file.get(), object))
    Problem(s, object, std::string("missing ") + kind + " " + object);
  Problem(s, object, "cannot open " + object + reason);
}

Handle OpenDataset(const State& s, const std::string& dataset) {
  Handle d = OpenObject(s, dataset, "dataset");
  if (H5Iget_type(d.get()) != H5I_DATASET) Problem(s, dataset, dataset + " is not a dataset");
  return d;
}

Handle OpenAttribute(const State& s, const std::string& object, const std::string& name) {
  Handle o = OpenObject(s, object, "object");
  Handle a(H5Aopen(o.get(), name.c_str(), H5P_DEFAULT));
  if (!a.valid()) Problem(s, object, "missing attribute '" + name + "' of " + object);
  return a;
}

std::vector<hsize_t> Dims(hid_t space) {
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(rank > 0 ? rank : 0);
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return dims;
}

std::string ShapeText(const std::vector<hsize_t>& dims) {
  if (dims.empty()) return "a scalar";
  std::string t;
  for (hsize_t d : dims) t += (t.empty() ? "" : "x") + std::to_string(d);
  return "shape " + t;
}

const char* ClassName(H5T_class_t c) {
  switch (c) {
    case H5T_FLOAT:
      return "floating-point numbers";
    case H5T_INTEGER:
      return "integers";
    case H5T_STRING:
      return "text";
    default:
      return "values of an unsupported type";
  }
}

// The number of values of a dataset or attribute comes from the file, so a
// damaged or crafted header may declare far more than the file stores (a
// 7 KB file saying 10^12 doubles). Checked against the bytes HDF5 stores for
// the object before anything is allocated: uncompressed data is stored whole,
// and deflate packs at most ~1032:1 (kMaxPacking allows for chunk overhead).
constexpr double kMaxPacking = 1100.0;

void CheckStored(const State& s, const std::string& object, const std::string& what,
                 hsize_t count, size_t element_size, hsize_t stored_bytes, double max_packing) {
  hsize_t need = 0;
  if (count == 0) return;
  if (__builtin_mul_overflow(count, static_cast<hsize_t>(element_size), &need) ||
      static_cast<double>(need) > static_cast<double>(stored_bytes) * max_packing)
    Problem(s, object,
            what + " declares " + std::to_string(count) + " values of " +
                std::to_string(element_size) + " bytes but the file stores " +
                std::to_string(stored_bytes) + " bytes of it",
            "The artifact is damaged; re-run the stage that wrote it");
}

// Checks the stored type class of a dataset or attribute.
void CheckClass(const State& s, const std::string& where_object, const std::string& what,
                hid_t type, std::initializer_list<H5T_class_t> allowed, const char* expected) {
  const H5T_class_t c = H5Tget_class(type);
  for (H5T_class_t a : allowed)
    if (c == a) return;
  Problem(s, where_object, what + " holds " + ClassName(c) + " but " + expected + " were expected");
}

bool SameUnit(const std::string& a, const std::string& b) {
  if (a == b) return true;
  try {
    ParsedUnit pa = ParseUnit(a), pb = ParseUnit(b);
    return pa.dimension == pb.dimension && pa.scale == pb.scale && pa.offset == pb.offset;
  } catch (const InputError&) {
    return false;
  }
}

std::string ReadStringAttr(const State& s, hid_t attribute, const std::string& object,
                           const std::string& name) {
  Handle type(H5Aget_type(attribute));
  Handle space(H5Aget_space(attribute));
  const std::string what = "attribute '" + name + "' of " + object;
  CheckClass(s, object, what, type.get(), {H5T_STRING}, "text");
  if (H5Sget_simple_extent_npoints(space.get()) != 1)
    Problem(s, object, what + " is not a single text");
  if (H5Tis_variable_str(type.get()) == 0)
    CheckStored(s, object, what, 1, H5Tget_size(type.get()), H5Aget_storage_size(attribute), 1.0);
  std::vector<std::string> out;
  if (!hdf5::ReadFixedStrings(type.get(), 1, &out,
                              [&](hid_t mem, void* buf) { return H5Aread(attribute, mem, buf); }))
    Problem(s, object,
            H5Tis_variable_str(type.get()) > 0
                ? what + " is variable-length text, which aeroid does not read"
                : "cannot read " + what + hdf5::ReasonSuffix(),
            "Store it as a fixed-length string (h5py: numpy.bytes_ or a fixed-size "
            "string dtype), or re-run the stage that wrote it");
  return out[0];
}

// Reads a numeric dataset of rank `rank` into `out` (resized), checking unit.
template <typename T>
std::vector<hsize_t> ReadNumeric(const State& s, const std::string& dataset,
                                 const std::string& unit, int rank, hid_t mem_type,
                                 std::initializer_list<H5T_class_t> allowed, const char* expected,
                                 std::vector<T>* out) {
  Handle ds = OpenDataset(s, dataset);
  Handle unit_attr(H5Aopen(ds.get(), "unit", H5P_DEFAULT));
  if (!unit_attr.valid()) Problem(s, dataset, "dataset " + dataset + " has no 'unit' attribute");
  const std::string stored = ReadStringAttr(s, unit_attr.get(), dataset, "unit");
  if (!SameUnit(stored, unit))
    Problem(s, dataset,
            "dataset " + dataset + " has unit \"" + stored + "\" but \"" + unit + "\" expected",
            "The artifact was written with another convention; re-run the stage that wrote it");
  Handle type(H5Dget_type(ds.get()));
  CheckClass(s, dataset, "dataset " + dataset, type.get(), allowed, expected);
  Handle space(H5Dget_space(ds.get()));
  const std::vector<hsize_t> dims = Dims(space.get());
  if (static_cast<int>(dims.size()) != rank)
    Problem(s, dataset,
            "dataset " + dataset + " has " + ShapeText(dims) + " but rank " + std::to_string(rank) +
                " was expected");
  hsize_t count = 1;
  for (hsize_t d : dims)
    if (__builtin_mul_overflow(count, d, &count))
      Problem(s, dataset, "dataset " + dataset + " has an impossible " + ShapeText(dims));
  CheckStored(s, dataset, "dataset " + dataset, count, H5Tget_size(type.get()),
              H5Dget_storage_size(ds.get()), kMaxPacking);
  out->resize(count);
  if (count > 0 && H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out->data()) < 0)
    Problem(s, dataset, "cannot read " + dataset + hdf5::ReasonSuffix());
  return dims;
}

}  // namespace

ArtifactReader::ArtifactReader(std::string path, const std::string& schema, int newest_version,
                               int oldest_version)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.path = std::move(path);
  if (oldest_version < 0) oldest_version = newest_version;
  std::error_code ec;
  if (!fs::exists(s.path, ec))
    throw InputError(s.path, "no such file", "Check the path (expected a " + schema + " artifact)");
  if (fs::is_directory(s.path, ec))
    throw InputError(s.path, "is a folder, not an artifact file", "Give the path of an .h5 file");
  auto lock = hdf5::Lock();
  if (H5Fis_hdf5(s.path.c_str()) <= 0)
    throw InputError(s.path, "not an HDF5 file",
                     "Give an artifact written by aeroid (expected \"" + schema + "\")");
  const Handle fapl = hdf5::FileAccess();
  s.file = Handle(H5Fopen(s.path.c_str(), H5F_ACC_RDONLY, fapl.get()));
  if (!s.file.valid())
    throw InputError(s.path, "cannot open the HDF5 file" + hdf5::ReasonSuffix(),
                     "Check that it is complete and readable");
  if (!HasAttribute("/", "schema"))
    throw InputError(s.path, "not an aeroid artifact: the root has no 'schema' attribute",
                     "Give an artifact written by aeroid (expected \"" + schema + "\")");
  const std::string found = ReadStringAttribute("/", "schema");
  if (found != schema)
    throw InputError(s.path,
                     "file is an \"" + found + "\" artifact but an \"" + schema + "\" was expected",
                     "Give the " + schema + " artifact here (check the path)");
  s.version = ReadIntAttribute("/", "schema_version");
  if (s.version > newest_version)
    throw InputError(s.path,
                     "schema_version " + std::to_string(s.version) +
                         " is newer than this aeroid reads (" + std::to_string(newest_version) +
                         ")",
                     "Upgrade aeroid to read it");
  if (s.version < oldest_version) {
    const std::string range =
        oldest_version == newest_version
            ? std::to_string(newest_version)
            : std::to_string(oldest_version) + ".." + std::to_string(newest_version);
    throw InputError(s.path,
                     "schema_version " + std::to_string(s.version) +
                         " is older than this aeroid reads (" + range + ")",
                     "Re-run the stage that wrote it with this aeroid");
  }
}

ArtifactReader::~ArtifactReader() = default;
ArtifactReader::ArtifactReader(ArtifactReader&&) noexcept = default;

const std::string& ArtifactReader::path() const { return state_->path; }
int ArtifactReader::schema_version() const { return state_->version; }
std::string ArtifactReader::aeroid_version() const {
  return ReadStringAttribute("/", "aeroid_version");
}

bool ArtifactReader::Has(const std::string& object) const {
  auto lock = hdf5::Lock();
  return hdf5::IsValidObjectPath(object) && hdf5::ObjectExists(state_->file.get(), object);
}

bool ArtifactReader::IsGroup(const std::string& object) const {
  auto lock = hdf5::Lock();
  return Has(object) && hdf5::KindOf(state_->file.get(), object) == hdf5::ObjectKind::kGroup;
}

bool ArtifactReader::IsDataset(const std::string& object) const {
  auto lock = hdf5::Lock();
  return Has(object) && hdf5::KindOf(state_->file.get(), object) == hdf5::ObjectKind::kDataset;
}

std::vector<std::string> ArtifactReader::ListChildren(const std::string& group) const {
  auto lock = hdf5::Lock();
  Handle g = OpenObject(*state_, group, "group");
  if (H5Iget_type(g.get()) != H5I_GROUP) Problem(*state_, group, group + " is not a group");
  return hdf5::ChildNames(g.get());
}

bool ArtifactReader::HasAttribute(const std::string& object, const std::string& name) const {
  auto lock = hdf5::Lock();
  if (!Has(object)) return false;
  Handle o(H5Oopen(state_->file.get(), object.c_str(), H5P_DEFAULT));
  return o.valid() && H5Aexists(o.get(), name.c_str()) > 0;
}

std::vector<std::string> ArtifactReader::ListAttributes(const std::string& object) const {
  auto lock = hdf5::Lock();
  Handle o = OpenObject(*state_, object, "object");
  return hdf5::AttributeNames(o.get());
}

std::string ArtifactReader::ReadUnit(const std::string& dataset) const {
  return ReadStringAttribute(dataset, "unit");
}

Eigen::VectorXd ArtifactReader::ReadVector(const std::string& dataset,
                                           const std::string& unit) const {
  auto lock = hdf5::Lock();
  std::vector<double> v;
  ReadNumeric(*state_, dataset, unit, 1, H5T_NATIVE_DOUBLE, {H5T_FLOAT}, "floating-point numbers",
              &v);
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

Eigen::MatrixXd ArtifactReader::ReadMatrix(const std::string& dataset,
                                           const std::string& unit) const {
  auto lock = hdf5::Lock();
  std::vector<double> v;
  const auto dims = ReadNumeric(*state_, dataset, unit, 2, H5T_NATIVE_DOUBLE, {H5T_FLOAT},
                                "floating-point numbers", &v);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const RowMajor>(v.data(), static_cast<Eigen::Index>(dims[0]),
                                    static_cast<Eigen::Index>(dims[1]));
}

std::vector<int> ArtifactReader::ReadIntVector(const std::string& dataset,
                                               const std::string& unit) const {
  auto lock = hdf5::Lock();
  std::vector<int> v;
  ReadNumeric(*state_, dataset, unit, 1, H5T_NATIVE_INT, {H5T_INTEGER}, "integers", &v);
  return v;
}

namespace {
std::vector<std::string> ReadTextDataset(const State& s, const std::string& dataset, int rank) {
  Handle ds = OpenDataset(s, dataset);
  Handle type(H5Dget_type(ds.get()));
  CheckClass(s, dataset, "dataset " + dataset, type.get(), {H5T_STRING}, "text");
  Handle space(H5Dget_space(ds.get()));
  const std::vector<hsize_t> dims = Dims(space.get());
  if (static_cast<int>(dims.size()) != rank)
    Problem(
        s, dataset,
        "dataset " + dataset + " has " + ShapeText(dims) +
            (rank == 0 ? " but a single text was expected" : " but a list of texts was expected"));
  const size_t n = rank == 0 ? 1 : dims[0];
  if (H5Tis_variable_str(type.get()) == 0)
    CheckStored(s, dataset, "dataset " + dataset, n, H5Tget_size(type.get()),
                H5Dget_storage_size(ds.get()), kMaxPacking);
  std::vector<std::string> out;
  if (!hdf5::ReadFixedStrings(type.get(), n, &out, [&](hid_t mem, void* buf) {
        return H5Dread(ds.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
      }))
    Problem(s, dataset, "cannot read the text of " + dataset + hdf5::ReasonSuffix());
  return out;
}
}  // namespace

std::string ArtifactReader::ReadString(const std::string& dataset) const {
  auto lock = hdf5::Lock();
  return ReadTextDataset(*state_, dataset, 0)[0];
}

std::vector<std::string> ArtifactReader::ReadStrings(const std::string& dataset) const {
  auto lock = hdf5::Lock();
  return ReadTextDataset(*state_, dataset, 1);
}

std::string ArtifactReader::ReadStringAttribute(const std::string& object,
                                                const std::string& name) const {
  auto lock = hdf5::Lock();
  Handle a = OpenAttribute(*state_, object, name);
  return ReadStringAttr(*state_, a.get(), object, name);
}

namespace {
template <typename T>
std::vector<T> ReadNumericAttr(const State& s, const std::string& object, const std::string& name,
                               hid_t mem_type, std::initializer_list<H5T_class_t> allowed,
                               const char* expected, bool single) {
  Handle a = OpenAttribute(s, object, name);
  Handle type(H5Aget_type(a.get()));
  const std::string what = "attribute '" + name + "' of " + object;
  CheckClass(s, object, what, type.get(), allowed, expected);
  Handle space(H5Aget_space(a.get()));
  const std::vector<hsize_t> dims = Dims(space.get());
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (dims.size() > 1 || (single && n != 1))
    Problem(s, object,
            what + " has " + ShapeText(dims) + (single ? " but one value" : " but a list") +
                " was expected");
  if (n > 0)
    CheckStored(s, object, what, static_cast<hsize_t>(n), H5Tget_size(type.get()),
                H5Aget_storage_size(a.get()), 1.0);
  std::vector<T> out(n > 0 ? n : 0);
  if (n > 0 && H5Aread(a.get(), mem_type, out.data()) < 0)
    Problem(s, object, "cannot read " + what + hdf5::ReasonSuffix());
  return out;
}
}  // namespace

double ArtifactReader::ReadDoubleAttribute(const std::string& object,
                                           const std::string& name) const {
  auto lock = hdf5::Lock();
  return ReadNumericAttr<double>(*state_, object, name, H5T_NATIVE_DOUBLE, {H5T_FLOAT, H5T_INTEGER},
                                 "numbers", true)[0];
}

int ArtifactReader::ReadIntAttribute(const std::string& object, const std::string& name) const {
  auto lock = hdf5::Lock();
  return ReadNumericAttr<int>(*state_, object, name, H5T_NATIVE_INT, {H5T_INTEGER}, "integers",
                              true)[0];
}

std::vector<double> ArtifactReader::ReadDoubleArrayAttribute(const std::string& object,
                                                             const std::string& name) const {
  auto lock = hdf5::Lock();
  return ReadNumericAttr<double>(*state_, object, name, H5T_NATIVE_DOUBLE, {H5T_FLOAT, H5T_INTEGER},
                                 "numbers", false);
}

Provenance ArtifactReader::ReadProvenance() const {
  Provenance p;
  p.stage = ReadStringAttribute("/provenance", "stage");
  const auto paths = ReadStrings("/provenance/inputs/path");
  const auto roles = ReadStrings("/provenance/inputs/role");
  const auto hashes = ReadStrings("/provenance/inputs/sha256");
  if (roles.size() != paths.size() || hashes.size() != paths.size())
    Problem(*state_, "/provenance/inputs", "path, role and sha256 have different lengths");
  for (size_t i = 0; i < paths.size(); ++i) p.inputs.push_back({paths[i], hashes[i], roles[i]});
  // options_text keeps the field order; the per-field attributes hold the values.
  std::istringstream text(ReadStringAttribute("/provenance", "options_text"));
  std::string line;
  while (std::getline(text, line)) {
    const size_t eq = line.find(" = ");
    if (eq == std::string::npos)
      Problem(*state_, "/provenance", "options_text line '" + line + "' is not 'name = value'");
    const std::string name = line.substr(0, eq);
    p.options.push_back({name, "", ReadStringAttribute("/provenance/options", name), "", ""});
  }
  return p;
}

}  // namespace aeroid
