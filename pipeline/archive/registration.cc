// Registering a model artifact (see registration.h).
#include "archive/registration.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "archive/model_archive.h"
#include "archive/model_version.h"
#include "core/error.h"
#include "core/sha256.h"

namespace aeroid {

std::string DefaultArchiveFor(const std::string& artifact_path) {
  std::filesystem::path folder = std::filesystem::path(artifact_path).parent_path();
  return (folder / "aeroid-archive").string();
}

std::string RegistrationSummary::BriefReport() const {
  if (termination == "disabled") return "archive: registration disabled";
  std::string s =
      "archive: " + std::string(termination == "registered" ? "registered " : "already archived ") +
      id.substr(0, 12) + " in " + archive;
  if (!parent.empty()) s += " (parent " + parent.substr(0, 12) + ")";
  if (!tags.empty()) {
    s += ", tagged";
    for (const std::string& t : tags) s += " " + t;
  }
  return s;
}

RegistrationSummary RegisterModel(const std::string& artifact_path,
                                  const RegistrationOptions& options, const WrittenModel* written) {
  RegistrationSummary s;
  if (!options.enabled) {
    s.termination = "disabled";
    return s;
  }
  s.archive = options.archive.empty() ? DefaultArchiveFor(artifact_path) : options.archive;
  // Hash the bytes we store, so the id and the copy agree even if the file
  // is overwritten meanwhile; read and check the artifact before making the
  // archive, so a wrong file leaves no empty archive behind.
  std::ifstream in(artifact_path, std::ios::binary);
  if (!in)
    throw InputError(artifact_path, "cannot be read", "Give the model artifact the stage wrote");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  // What the stage wrote needs no reading back (it was a tenth of the
  // HFB-320 textbook run); a file from elsewhere is read and checked.
  ModelVersion v;
  if (written) {
    v = MakeModelVersion(artifact_path, written->artifact, written->provenance,
                         Sha256Hex(bytes.str()), nullptr);
  } else {
    v = MakeModelVersion(artifact_path, nullptr);
    if (Sha256Hex(bytes.str()) != v.id)
      throw InputError(artifact_path, "changed while it was being registered",
                       "Register it again when nothing writes to it");
  }
  ModelArchive archive = ModelArchive::Open(s.archive, true);
  v.parent = FindParent(v, archive);
  s.id = v.id;
  s.parent = v.parent;
  if (!archive.Register(v, bytes.str())) s.termination = "already_archived";
  const std::optional<ModelVersion> stored = archive.Find(v.id);
  for (const std::string& tag : options.tags) {
    if (!stored || std::find(stored->tags.begin(), stored->tags.end(), tag) == stored->tags.end())
      archive.Tag(v.id, tag);
    s.tags.push_back(tag);
  }
  return s;
}

std::string AttachValidationMetrics(const std::string& validation_path,
                                    const std::string& archive_folder) {
  const ValidationMetrics m = ReadValidationMetrics(validation_path);
  ModelArchive archive = ModelArchive::Open(archive_folder, false);
  const auto v = archive.Find(m.model_sha256);
  if (!v)
    throw InputError(
        validation_path,
        "validated model " + m.model_sha256.substr(0, 12) + ", which is not in " + archive.folder(),
        "Register the model first: aeroid models register MODEL.h5");
  const std::string what =
      std::to_string(m.metrics.size()) + " validation metrics of " + v->id.substr(0, 12);
  if (v->metrics_source == m.validation_sha256) return what + " attached already";
  archive.SetMetrics(v->id, m.metrics, m.validation_sha256);
  return what + " attached";
}

bool RegistrationOptions::IsValid(std::string* error) const {
  for (const std::string& tag : tags) {
    std::string why;
    if (!IsValidTag(tag, &why)) {
      if (error) *error = "tags: " + why;
      return false;
    }
  }
  return true;
}

bool RegisterStageOutput(const std::string& artifact_path, const RegistrationOptions& options,
                         std::ostream& out, std::ostream& err, const WrittenModel* written) {
  try {
    out << RegisterModel(artifact_path, options, written).BriefReport() << "\n";
    return true;
  } catch (const InputError& e) {
    err << "the model was written but not archived: " << e.what() << "\n";
    return false;
  }
}

}  // namespace aeroid
