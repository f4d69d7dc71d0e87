// Registering a freshly written model artifact in the archive: what every
// estimation run does (aeroid-estimate calls it after writing --output; a
// workflow runner calls the same). The archive is by default the folder
// "aeroid-archive" beside the artifact.
//
//   RegistrationOptions r;                       // archive beside the output
//   std::cout << RegisterModel("out/model.h5", r).BriefReport();
#pragma once

#include <ostream>
#include <string>

namespace aeroid {

struct RegistrationOptions {
  std::string archive;  // archive folder, "" = DefaultArchiveFor(artifact)
  bool enabled = true;  // false: register nothing

  template <typename V>
  void VisitFields(V& v) {
    v("archive", archive, "model archive folder, \"\" = aeroid-archive beside the output", "");
    v("enabled", enabled, "register the model in the archive", "");
  }
};

struct RegistrationSummary {
  std::string termination = "registered";  // "registered", "already_archived", "disabled"
  std::string id, parent, archive;
  std::string BriefReport() const;
};

// <folder of artifact>/aeroid-archive.
std::string DefaultArchiveFor(const std::string& artifact_path);

// Throws InputError when the artifact is no model artifact or the archive
// cannot be opened or written.
RegistrationSummary RegisterModel(const std::string& artifact_path,
                                  const RegistrationOptions& options);

// What a stage main calls after writing its artifact: registers it, prints
// the brief report to `out`, or why it could not to `err` ("the model was
// written but not archived: ..."). Returns false when registration failed.
bool RegisterStageOutput(const std::string& artifact_path, const RegistrationOptions& options,
                         std::ostream& out, std::ostream& err);

}  // namespace aeroid
