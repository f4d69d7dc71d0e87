// Typed, schema-stamped HDF5 artifacts: what one stage writes and the next
// reads. Conventions (schemas/README.md): root attributes `schema`,
// `schema_version`, `aeroid_version`; a `unit` attribute (SI string, "1" if
// dimensionless) on every dataset; a `/provenance` group (stage, inputs with
// their SHA-256, options, tool version); no timestamps, so identical input
// gives a byte-identical file. Writes are atomic: the final name holds either
// the old artifact or the complete new one, whatever happens.
//
//   ArtifactWriter w("out/cal.h5", "aeroid.calibration", 1, provenance);  // temp file
//   w.WriteVector("/estimates/values", v, "1");      // parent groups made as needed
//   w.WriteMatrix("/estimates/covariance", C, "1");  // row-major on disk, shape kept
//   w.SetAttribute("/", "converged", 1);
//   w.Commit();                                      // fsync + rename onto out/cal.h5
//
//   ArtifactReader r("out/cal.h5", "aeroid.calibration", 1);  // checks schema + version
//   Eigen::VectorXd v = r.ReadVector("/estimates/values", "1");  // checks the unit
//
// Every method may be called from any thread (HDF5 runs under one process-wide
// lock). Problems with the file (absent, not HDF5, other schema, newer version,
// missing object, wrong unit, type or shape) are InputErrors naming the file
// and object path; misuse by the caller (bad object path, writing an object
// twice, a non-SI unit) aborts as a bug.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/provenance.h"

namespace aeroid {
class PublishBatch;
namespace internal {
struct WriterState;
struct ReaderState;
}  // namespace internal

// Storage of one dataset. The default is contiguous, which is fastest for the
// short series of a maneuver; long series (>~100k rows) compress well chunked.
struct DatasetOptions {
  int chunk_rows = 0;     // rows per chunk, >= 1; 0 = contiguous (no compression)
  int deflate_level = 0;  // zlib level 1..9 on chunked datasets; 0 = none
  static DatasetOptions Compressed(int chunk_rows = 4096, int deflate_level = 4) {
    return {chunk_rows, deflate_level};
  }
};

// How the file grows while it is built. Either way HDF5 builds it in memory
// and the writer writes the image out in one piece on Commit: HDF5 itself
// never meets a full disk, whose error paths leave file state behind that
// crashes it at exit (seen as SIGSEGV in H5F__close_cb). kOnDisk (the
// default, for artifacts of any size) grows the image in 1 MB steps;
// kInMemory in 64 KB steps, for small artifacts (maneuvers, written many at
// a time, and models). The step changes no byte of the file written. The
// names are historical: kOnDisk once wrote as it went.
enum class ArtifactStorage { kOnDisk, kInMemory };

class ArtifactWriter {
 public:
  // Starts the file (in memory) that Commit writes to a temporary
  // `.<name>.tmp.<pid>.<n>` beside `path`, with the root attributes and
  // /provenance. Throws InputError if the folder is absent.
  ArtifactWriter(std::string path, std::string schema, int schema_version,
                 const Provenance& provenance, ArtifactStorage storage = ArtifactStorage::kOnDisk);
  // Without Commit() the temporary file is removed and `path` is untouched.
  ~ArtifactWriter();
  ArtifactWriter(ArtifactWriter&&) noexcept;
  ArtifactWriter& operator=(ArtifactWriter&&) = delete;

  // Creates a group (and missing parents); nothing happens if it exists.
  void CreateGroup(const std::string& group);

  // Datasets; parent groups are created as needed. `unit` is an SI unit string
  // ("m/s", "rad", "1"); writing an object that exists is a bug.
  void WriteVector(const std::string& dataset, const Eigen::VectorXd& values,
                   const std::string& unit, const DatasetOptions& storage = {});
  void WriteMatrix(const std::string& dataset, const Eigen::MatrixXd& values,
                   const std::string& unit, const DatasetOptions& storage = {});
  void WriteIntVector(const std::string& dataset, const std::vector<int>& values,
                      const std::string& unit, const DatasetOptions& storage = {});
  // Text datasets carry unit "1". Text must not contain NUL characters.
  void WriteString(const std::string& dataset, const std::string& text);
  void WriteStrings(const std::string& dataset, const std::vector<std::string>& texts);

  // Attributes of an existing group or dataset ("/" is the root).
  void SetAttribute(const std::string& object, const std::string& name, const std::string& value);
  void SetAttribute(const std::string& object, const std::string& name, const char* value);
  void SetAttribute(const std::string& object, const std::string& name, double value);
  void SetAttribute(const std::string& object, const std::string& name, int value);
  void SetAttribute(const std::string& object, const std::string& name,
                    const std::vector<double>& values);

  // Closes the file, fsyncs it, renames it onto `path` and fsyncs the folder.
  // Throws InputError if the file cannot be completed (disk full, ...), in
  // which case `path` keeps what it had.
  void Commit();
  // Closes the file and hands it to `batch`, which publishes it with others
  // (see PublishBatch in io/artifact_atomic.h); `path` changes only then.
  void Commit(PublishBatch* batch);

  const std::string& path() const;
  const std::string& temp_path() const;

 private:
  std::unique_ptr<internal::WriterState> state_;
};

class ArtifactReader {
 public:
  // Opens `path` and checks that its root says `schema` with a schema_version
  // in [oldest_version, newest_version] (oldest_version < 0 means newest_version:
  // only the current layout is read).
  ArtifactReader(std::string path, const std::string& schema, int newest_version,
                 int oldest_version = -1);
  ~ArtifactReader();
  ArtifactReader(ArtifactReader&&) noexcept;
  ArtifactReader& operator=(ArtifactReader&&) = delete;

  const std::string& path() const;
  int schema_version() const;
  std::string aeroid_version() const;  // of the aeroid that wrote the file

  // Structure.
  bool Has(const std::string& object) const;
  bool IsGroup(const std::string& object) const;
  bool IsDataset(const std::string& object) const;
  std::vector<std::string> ListChildren(const std::string& group) const;  // name order
  bool HasAttribute(const std::string& object, const std::string& name) const;
  std::vector<std::string> ListAttributes(const std::string& object) const;  // name order

  // Datasets: the stored unit must equal `unit` (same SI unit; "m/s^2" and
  // "m/s2" are the same).
  std::string ReadUnit(const std::string& dataset) const;
  Eigen::VectorXd ReadVector(const std::string& dataset, const std::string& unit) const;
  Eigen::MatrixXd ReadMatrix(const std::string& dataset, const std::string& unit) const;
  std::vector<int> ReadIntVector(const std::string& dataset, const std::string& unit) const;
  std::string ReadString(const std::string& dataset) const;
  std::vector<std::string> ReadStrings(const std::string& dataset) const;

  // Attributes.
  std::string ReadStringAttribute(const std::string& object, const std::string& name) const;
  double ReadDoubleAttribute(const std::string& object, const std::string& name) const;
  int ReadIntAttribute(const std::string& object, const std::string& name) const;
  std::vector<double> ReadDoubleArrayAttribute(const std::string& object,
                                               const std::string& name) const;

  // The /provenance group (options in the order they were written).
  Provenance ReadProvenance() const;

 private:
  std::unique_ptr<internal::ReaderState> state_;
};

// "file:object", the `where` of every artifact message.
std::string ArtifactWhere(const std::string& file, const std::string& object);

}  // namespace aeroid
