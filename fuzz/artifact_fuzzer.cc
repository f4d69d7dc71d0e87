// Fuzz target: the HDF5 artifact reader (io/artifact.h) on a file image in
// memory: the maneuver artifact as the stages read it, then every object and
// attribute of the file through each typed read; no HDF5 handle may stay open.
#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "fuzz_support.h"
#include "io/artifact.h"
#include "io/maneuver_artifact.h"

namespace {
using aeroid::ArtifactReader;
using aeroid::fuzz::Expect;

// Every typed read of one object's attributes.
void ReadAttributes(const ArtifactReader& r, const std::string& object) {
  std::vector<std::string> names;
  Expect([&] { names = r.ListAttributes(object); });
  if (names.size() > 16) names.resize(16);
  for (const std::string& a : names) {
    Expect([&] { (void)r.ReadStringAttribute(object, a); });
    Expect([&] { (void)r.ReadDoubleAttribute(object, a); });
    Expect([&] { (void)r.ReadIntAttribute(object, a); });
    Expect([&] { (void)r.ReadDoubleArrayAttribute(object, a); });
  }
}

// Walks the groups below `group`, reading each dataset every way; `budget`
// bounds the objects visited.
void Walk(const ArtifactReader& r, const std::string& group, int depth, int* budget) {
  std::vector<std::string> children;
  Expect([&] { children = r.ListChildren(group); });
  for (const std::string& name : children) {
    // Names that cannot form an object path are the caller's to refuse (as
    // ReadManeuverArtifact does for sensors); the reader's paths are checked.
    if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos)
      continue;
    if (--*budget < 0) return;
    const std::string object = (group == "/" ? "" : group) + "/" + name;
    ReadAttributes(r, object);
    if (r.IsDataset(object)) {
      std::string unit = "1";
      Expect([&] { unit = r.ReadUnit(object); });
      Expect([&] { (void)r.ReadVector(object, unit); });
      Expect([&] { (void)r.ReadMatrix(object, unit); });
      Expect([&] { (void)r.ReadIntVector(object, unit); });
      Expect([&] { (void)r.ReadString(object); });
      Expect([&] { (void)r.ReadStrings(object); });
    } else if (depth < 8 && r.IsGroup(object)) {
      Walk(r, object, depth + 1, budget);
    }
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace aeroid;
  const fuzz::InputFile file("input.h5", data, size);
  Expect([&] { (void)ReadManeuverArtifact(file.path()); });
  for (const char* schema : {"aeroid.maneuver", "aeroid.calibration", "aeroid.model"}) {
    Expect([&] {
      const ArtifactReader r(file.path(), schema, 1000, 0);
      (void)r.aeroid_version();
      Expect([&] { (void)r.ReadProvenance(); });
      ReadAttributes(r, "/");
      int budget = 256;
      Walk(r, "/", 0, &budget);
    });
  }
  // Every HDF5 handle the reader opened is closed again (a leaked file,
  // group, dataset, type or space id would keep the file open).
  const ssize_t open_ids = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
  if (open_ids > 0) {
    std::fprintf(stderr, "artifact fuzz: %zd HDF5 object(s) left open\n", open_ids);
    __builtin_trap();
  }
  return 0;
}
