// The model archive: every fitted model version, immutable, in a folder
// (schemas/model_archive.md):
//   <archive>/index.sqlite        the index (SQLite): versions, their inputs,
//                                 envelope, validation metrics and tags
//   <archive>/models/<id>.h5      the model artifact's bytes, as registered
// A version's id is the SHA-256 of its artifact's bytes (artifacts are
// byte-reproducible, so the same run registers the same id). Writes are
// SQLite transactions taken with BEGIN IMMEDIATE under a busy timeout, so
// processes registering at once queue up and all land.
//
//   ModelArchive archive = ModelArchive::Open("out/aeroid-archive", true);
//   bool added = archive.Register(MakeModelVersion("out/model.h5"), bytes);
//   ModelVersion v = archive.Get("3fa9c1");   // id prefix or tag
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace aeroid {

struct VersionInput {
  std::string role;  // "maneuver", "calibration", "structure", "aircraft", "daveml", ...
  std::string path;  // as the stage was given it
  std::string sha256;
};

// Range of one increment input variable over the maneuvers the model was
// estimated from (SI; schemas/model_archive.md says where a range comes from
// when a maneuver has no such channel).
struct EnvelopeRange {
  std::string variable;  // increment variable name: alpha, mach, delta_e, ...
  double min = 0.0, max = 0.0;
  std::string source;  // "maneuvers" or "knots" or "default"
};

struct VersionMetric {
  std::string name;  // e.g. "held_out.alpha.theil"
  double value = 0.0;
};

struct ModelVersion {
  std::string id;      // SHA-256 (hex) of the artifact's bytes
  std::string parent;  // id of the version it started from, "" = none
  std::string aircraft;
  std::string structure_name;
  std::string created_utc;       // registration time, ISO 8601 (UTC)
  std::string source_path;       // where the stage wrote the artifact
  std::string tool_version;      // aeroid version that wrote the artifact
  std::string stage;             // provenance stage ("estimate")
  std::string options_sha256;    // of the stage's result options (name=value lines)
  std::string structure_sha256;  // of the artifact's structure text (parents are found by it)
  int parameters = 0, estimates = 0;
  std::string summary;  // the stage's brief report
  std::vector<VersionInput> inputs;
  std::vector<EnvelopeRange> envelope;
  std::vector<VersionMetric> metrics;  // empty until validated
  std::string metrics_source;          // SHA-256 of the validation artifact
  std::vector<std::string> tags;
};

struct VersionFilter {
  std::string aircraft;  // "" = any
  std::string tag;       // "" = any
};

class ModelArchive {
 public:
  // Opens (and with `create`, makes) the archive folder and its index.
  // InputError if it cannot, naming the folder and what to do.
  static ModelArchive Open(const std::string& folder, bool create);
  ModelArchive(ModelArchive&&) noexcept;
  ModelArchive& operator=(ModelArchive&&) noexcept;
  ~ModelArchive();

  const std::string& folder() const;
  std::string ModelPath(const std::string& id) const;  // <folder>/models/<id>.h5

  // Stores `artifact_bytes` (whose SHA-256 must be version.id) under
  // models/<id>.h5 and the version in the index, in one transaction. Returns
  // false, changing nothing, when the id is already there.
  bool Register(const ModelVersion& version, const std::string& artifact_bytes);
  std::vector<ModelVersion> List(const VersionFilter& filter = {}) const;  // oldest first
  // By full id, unique id prefix (at least 4 hex digits) or tag; InputError
  // when nothing or more than one version matches.
  ModelVersion Get(const std::string& id_prefix_or_tag) const;
  std::optional<ModelVersion> Find(const std::string& id) const;  // full id only
  // The newest version whose structure text has this SHA-256 (parent lookup).
  std::optional<std::string> FindByStructure(const std::string& structure_sha256) const;
  void Tag(const std::string& id, const std::string& tag);
  // Replaces the version's metrics with these, from the validation artifact
  // whose SHA-256 is `source_sha256`.
  void SetMetrics(const std::string& id, const std::vector<VersionMetric>& metrics,
                  const std::string& source_sha256);

 private:
  struct State;
  explicit ModelArchive(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

// A tag names a version: not empty, no blanks, and not 4+ lower-case hex
// digits (which would read as an id prefix). False with `why` otherwise.
bool IsValidTag(const std::string& tag, std::string* why);

// Busy timeout of every connection: how long a writer waits for another.
inline constexpr int kArchiveBusyTimeoutMs = 60000;

}  // namespace aeroid
