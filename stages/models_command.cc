// `aeroid models` (see models_command.h): thin wiring of the archive library.
#include "models_command.h"

#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include "archive/model_archive.h"
#include "archive/model_export.h"
#include "archive/model_version.h"
#include "archive/registration.h"
#include "core/error.h"
#include "stages/batch.h"

namespace aeroid {
namespace {

struct ModelsFlags {
  std::string archive;
  std::string aircraft, tag;  // list filters
  std::string id, other, name, file;
  ExportOptions export_options;
};

std::string ArchiveFolder(const ModelsFlags& f) {
  if (!f.archive.empty()) return f.archive;
  if (const char* env = std::getenv("AEROID_ARCHIVE")) return env;
  return "aeroid-archive";
}

void PrintVersion(const ModelVersion& v) {
  std::cout << "version   " << v.id << "\n"
            << "parent    " << (v.parent.empty() ? "(none)" : v.parent) << "\n"
            << "aircraft  " << v.aircraft << "\nstructure " << v.structure_name << "\n"
            << "created   " << v.created_utc << "\nartifact  " << v.source_path << "\n"
            << "tool      " << v.tool_version << " (stage " << v.stage << ")\n"
            << "options   sha256 " << v.options_sha256 << "\n"
            << "size      " << v.parameters << " parameters, " << v.estimates << " estimated\n"
            << "tags      ";
  for (const std::string& t : v.tags) std::cout << t << " ";
  std::cout << "\ninputs:\n";
  for (const VersionInput& in : v.inputs)
    std::cout << "  " << std::left << std::setw(20) << in.role << " " << in.sha256 << "  "
              << in.path << "\n";
  std::cout << "envelope (SI):\n";
  for (const EnvelopeRange& r : v.envelope)
    std::cout << "  " << std::setw(12) << r.variable << " [" << r.min << ", " << r.max << "] from "
              << r.source << "\n";
  if (v.metrics.empty()) {
    std::cout << "metrics: not validated\n";
  } else {
    std::cout << "metrics (validation " << v.metrics_source.substr(0, 12) << "):\n";
    for (const VersionMetric& m : v.metrics)
      std::cout << "  " << std::setw(40) << m.name << " " << m.value << "\n";
  }
  std::cout << "summary:\n" << v.summary << "\n";
}

int Run(const std::string& what, const ModelsFlags& f) {
  try {
    if (what == "register") {
      RegistrationOptions r;
      r.archive = ArchiveFolder(f);
      std::cout << RegisterModel(f.file, r).BriefReport() << "\n";
      return kExitOk;
    }
    ModelArchive archive = ModelArchive::Open(ArchiveFolder(f), false);
    if (what == "list") {
      const std::vector<ModelVersion> versions = archive.List({f.aircraft, f.tag});
      std::cout << std::left << std::setw(14) << "id" << std::setw(22) << "created" << std::setw(14)
                << "parent" << std::setw(24) << "aircraft"
                << "est  tags\n";
      for (const ModelVersion& v : versions) {
        std::cout << std::setw(14) << v.id.substr(0, 12) << std::setw(22) << v.created_utc
                  << std::setw(14) << (v.parent.empty() ? "-" : v.parent.substr(0, 12))
                  << std::setw(24) << v.aircraft << std::setw(5) << v.estimates;
        for (const std::string& t : v.tags) std::cout << t << " ";
        std::cout << "\n";
      }
      std::cout << versions.size() << " version(s) in " << archive.folder() << "\n";
      return kExitOk;
    }
    if (what == "show") {
      PrintVersion(archive.Get(f.id));
      return kExitOk;
    }
    if (what == "diff") {
      const ModelVersion a = archive.Get(f.id), b = archive.Get(f.other);
      std::cout << "a = " << a.id.substr(0, 12) << ", b = " << b.id.substr(0, 12)
                << "; change = b - a, bound = sqrt(crlb_a^2 + crlb_b^2) (coloured residuals)\n"
                << DiffVersions(a, archive.ModelPath(a.id), b, archive.ModelPath(b.id)).Report();
      return kExitOk;
    }
    if (what == "tag") {
      const ModelVersion v = archive.Get(f.id);
      archive.Tag(v.id, f.name);
      std::cout << "tagged " << v.id.substr(0, 12) << " " << f.name << "\n";
      return kExitOk;
    }
    if (what == "export") {
      std::cout << ExportModelVersion(archive, archive.Get(f.id), f.export_options).BriefReport();
      return kExitOk;
    }
    if (what == "metrics") {
      const ValidationMetrics m = ReadValidationMetrics(f.file);
      const auto v = archive.Find(m.model_sha256);
      if (!v)
        throw InputError(f.file,
                         "validated model " + m.model_sha256.substr(0, 12) + ", which is not in " +
                             archive.folder(),
                         "Register the model first: aeroid models register MODEL.h5");
      archive.SetMetrics(v->id, m.metrics, m.validation_sha256);
      std::cout << "metrics: " << m.metrics.size() << " values attached to " << v->id.substr(0, 12)
                << "\n";
      return kExitOk;
    }
  } catch (const InputError& e) {
    std::cerr << "aeroid models " << what << ": " << e.what() << "\n";
    return kExitNothingDone;
  }
  return kExitBadUsage;
}

}  // namespace

void AddModelsCommand(CLI::App& app, int* exit_code) {
  auto f = std::make_shared<ModelsFlags>();
  CLI::App* models = app.add_subcommand("models", "The model archive: every fitted model version");
  models->require_subcommand(1);
  auto sub = [&](const char* name, const char* help) {
    CLI::App* s = models->add_subcommand(name, help);
    s->add_option("--archive", f->archive,
                  "archive folder (default: $AEROID_ARCHIVE, else ./aeroid-archive)");
    s->callback([f, exit_code, name = std::string(name)] { *exit_code = Run(name, *f); });
    return s;
  };
  CLI::App* list = sub("list", "List versions, oldest first");
  list->add_option("--aircraft", f->aircraft, "only this aircraft (its name)");
  list->add_option("--tag", f->tag, "only versions with this tag");
  sub("show", "Show one version")->add_option("id", f->id, "id, id prefix or tag")->required();
  CLI::App* diff = sub("diff", "Parameter changes of b from a with their bounds, metric changes");
  diff->add_option("a", f->id, "id, id prefix or tag")->required();
  diff->add_option("b", f->other, "id, id prefix or tag")->required();
  CLI::App* tag = sub("tag", "Tag a version");
  tag->add_option("id", f->id, "id, id prefix or tag")->required();
  tag->add_option("name", f->name, "the tag")->required();
  CLI::App* exp =
      sub("export", "Export a version to DAVE-ML (total and increment), C or a structure");
  exp->add_option("id", f->id, "id, id prefix or tag")->required();
  exp->add_option("--format", f->export_options.format, "daveml, c or structure")->required();
  exp->add_option("-o,--output", f->export_options.output, "file to write")->required();
  exp->add_option("--aircraft", f->export_options.aircraft,
                  "aircraft config of the baseline (default: the model's)");
  exp->add_option("--check-points", f->export_options.check_points,
                  "staticShots / test-vector points (1..10000, default 8)");
  sub("register", "Register a model artifact (aeroid-estimate does this itself)")
      ->add_option("model", f->file, "model artifact (.h5)")
      ->required();
  sub("metrics", "Attach a validation artifact's metrics to the model it validated")
      ->add_option("validation", f->file, "validation artifact of aeroid-validate (.h5)")
      ->required();
}

}  // namespace aeroid
