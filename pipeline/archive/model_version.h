// Building a model version (model_archive.h) from a model artifact and its
// provenance, the diff of two versions, and the validation metrics a
// validation artifact gives a version.
//
//   ModelVersion v = MakeModelVersion("out/model.h5", &archive);  // parent looked up
//   VersionDiff d = DiffVersions(archive.ModelPath(a.id), archive.ModelPath(b.id));
#pragma once

#include <string>
#include <vector>

#include "archive/model_archive.h"
#include "estimation/model_artifact.h"
#include "io/provenance.h"

namespace aeroid {

// Reads the artifact (InputError if it is not a model artifact), hashes it
// and its options, and takes the envelope from the maneuver artifacts its
// provenance lists (those still readable; the knots, else a default, for a
// variable no maneuver records). `archive` (may be null) finds the parent:
// the version whose structure text is the structure file this one started
// from (aeroid models export ID --format structure writes it).
ModelVersion MakeModelVersion(const std::string& artifact_path, const ModelArchive* archive);

// The same version from what was written to `artifact_path` (`artifact` and
// `provenance` as given to WriteModelArtifact, `sha256` that of the file's
// bytes), without reading the model back: what a stage registers right
// after writing. The envelope still reads the maneuvers.
ModelVersion MakeModelVersion(const std::string& artifact_path, const ModelArtifact& artifact,
                              const Provenance& provenance, const std::string& sha256,
                              const ModelArchive* archive);

// The parent of `version` in `archive` (see MakeModelVersion), "" if none.
std::string FindParent(const ModelVersion& version, const ModelArchive& archive);

// SHA-256 of the options as "name=value" lines, in provenance order.
std::string OptionsSha256(const std::string& artifact_path);
std::string OptionsSha256(const Provenance& provenance);

struct ParameterChange {
  std::string name;
  bool in_a = false, in_b = false;  // estimated in each version
  double value_a = 0.0, value_b = 0.0;
  double bound_a = 0.0, bound_b = 0.0;  // coloured-residual Cramer-Rao bounds (0 if not estimated)
  double change = 0.0;                  // value_b - value_a
  double combined_bound = 0.0;          // sqrt(bound_a^2 + bound_b^2)
  double ratio = 0.0;                   // |change| / combined_bound (inf if the bound is 0)
};

struct MetricChange {
  std::string name;
  bool in_a = false, in_b = false;
  double value_a = 0.0, value_b = 0.0;
};

struct VersionDiff {
  std::vector<ParameterChange> parameters;  // the union of both, in a's order then b's
  std::vector<MetricChange> metrics;
  int within_one = 0, within_two = 0, within_three = 0, compared = 0;
  std::string Report() const;  // a table, worst ratio marked
};

VersionDiff DiffVersions(const ModelVersion& a, const std::string& a_artifact,
                         const ModelVersion& b, const std::string& b_artifact);

// The identified model's metrics in a validation artifact (its "all" groups,
// held-out and training: rms, theil, r_squared and improvement per channel),
// and the SHA-256 of the model artifact it validated (provenance role "model").
struct ValidationMetrics {
  std::string model_sha256;
  std::string validation_sha256;
  std::vector<VersionMetric> metrics;
};
ValidationMetrics ReadValidationMetrics(const std::string& validation_path);

}  // namespace aeroid
