// Registering a freshly written model artifact in the archive: what every
// estimation run does (aeroid-estimate calls it after writing --output; a
// workflow runner calls the same). The archive is by default the folder
// "aeroid-archive" beside the artifact.
//
//   RegistrationOptions r;                       // archive beside the output
//   r.tags = {"nightly"};
//   std::cout << RegisterModel("out/model.h5", r).BriefReport();
//   std::cout << AttachValidationMetrics("out/validation.h5", r.archive) << "\n";
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "estimation/model_artifact.h"
#include "io/provenance.h"

namespace aeroid {

struct RegistrationOptions {
  std::string archive;            // archive folder, "" = DefaultArchiveFor(artifact)
  bool enabled = true;            // false: register nothing
  std::vector<std::string> tags;  // given to the version registered (ModelArchive::Tag's rule)

  // The keys of a workflow's [archive] table (schemas/workflow.md).
  template <typename V>
  void VisitFields(V& v) {
    v("folder", archive, "model archive folder, \"\" = aeroid-archive beside the model", "");
    v("register", enabled, "register every model version the estimate writes", "");
    v("tags", tags, "tags given to each version registered", "");
  }
  bool IsValid(std::string* error) const;
};

struct RegistrationSummary {
  std::string termination = "registered";  // "registered", "already_archived", "disabled"
  std::string id, parent, archive;
  std::vector<std::string> tags;  // the options' tags, now on the version
  std::string BriefReport() const;
};

// <folder of artifact>/aeroid-archive.
std::string DefaultArchiveFor(const std::string& artifact_path);

// What a stage has just written to the artifact: given, the version is made
// from it and the file's bytes, without reading the model back.
struct WrittenModel {
  const ModelArtifact& artifact;
  const Provenance& provenance;
};

// Throws InputError when the artifact is no model artifact or the archive
// cannot be opened or written.
RegistrationSummary RegisterModel(const std::string& artifact_path,
                                  const RegistrationOptions& options,
                                  const WrittenModel* written = nullptr);

// Attaches the identified model's metrics in a validation artifact to its
// version in the archive (what `aeroid models metrics` does); nothing is
// written when they are attached already. Returns a brief report; InputError
// when the artifact is unreadable or its model is not in the archive.
std::string AttachValidationMetrics(const std::string& validation_path,
                                    const std::string& archive_folder);

// What a stage main calls after writing its artifact: registers it, prints
// the brief report to `out`, or why it could not to `err` ("the model was
// written but not archived: ..."). Returns false when registration failed.
bool RegisterStageOutput(const std::string& artifact_path, const RegistrationOptions& options,
                         std::ostream& out, std::ostream& err,
                         const WrittenModel* written = nullptr);

}  // namespace aeroid
