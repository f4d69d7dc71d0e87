// Reading the workflow file (see workflow.h): top-level keys, one table per
// stage read by the stage's own field visitor, paths made absolute against
// the workflow file's folder, and the workflow's own fields filled in.
#include "workflow/workflow.h"

#include <filesystem>
#include <set>

#include "core/error.h"
#include "io/options_toml.h"

namespace aeroid {
namespace {

namespace fs = std::filesystem;

const char* const kStageNames[kNumWorkflowStages] = {
    "ingest",     "kinematic",   "structure",  "estimate",
    "recalibrate", "restructure", "reestimate", "validate"};

std::string Resolve(const fs::path& base, const std::string& p) {
  if (p.empty()) return p;
  return fs::absolute(base / p).lexically_normal().string();
}

void ResolveAll(const fs::path& base, std::vector<std::string>* paths) {
  for (std::string& p : *paths) p = Resolve(base, p);
}

std::string ReadString(const toml::table& t, const char* key, const std::string& where) {
  const toml::node* n = t.get(key);
  if (!n) return "";
  if (!n->is_string())
    throw InputError(TomlWhere(where, *n), std::string("'") + key + "' must be a string (a path)",
                     "Write it in quotes, relative to the workflow file");
  return *n->value<std::string>();
}

// Reads the stage table `name` into `step`: the workflow key maneuver_ids,
// then the stage's options, refusing the keys in `refused` (the workflow
// sets them). `placeholders` fills those before the options are validated.
template <typename Options, typename Fill>
void ReadStep(const toml::table& root, const char* name, const std::string& file,
              const std::set<std::string>& refused, const std::string& refused_why,
              Fill placeholders, WorkflowStep<Options>* step) {
  const toml::node* node = root.get(name);
  if (!node) return;
  const toml::table* table = node->as_table();
  if (!table)
    throw InputError(TomlWhere(file, *node), std::string("'") + name + "' must be a table",
                     std::string("Write it as [") + name + "]");
  step->enabled = true;
  toml::table options = *table;
  if (const toml::node* ids = table->get("maneuver_ids")) {
    const std::string where = TomlWhere(file, *ids) + " key 'maneuver_ids'";
    internal::ReadTomlValue(*ids, where, &step->maneuver_ids);
    options.erase("maneuver_ids");
  }
  for (const auto& [key, value] : *table) {
    const std::string k(key.str());
    if (refused.count(k))
      throw InputError(TomlWhere(file, value) + " [" + name + "]",
                       "key '" + k + "' is set by the workflow", "Remove it: " + refused_why);
  }
  placeholders(&step->options);
  ReadOptionsToml(options, file + " [" + std::string(name) + "]", &step->options);
}

}  // namespace

const char* WorkflowStageName(WorkflowStage stage) { return kStageNames[static_cast<int>(stage)]; }

bool ParseWorkflowStage(const std::string& name, WorkflowStage* stage) {
  for (int i = 0; i < kNumWorkflowStages; ++i) {
    if (name == kStageNames[i]) {
      *stage = static_cast<WorkflowStage>(i);
      return true;
    }
  }
  return false;
}

bool Workflow::Enabled(WorkflowStage stage) const {
  switch (stage) {
    case WorkflowStage::kIngest: return ingest.enabled;
    case WorkflowStage::kKinematic: return kinematic.enabled;
    case WorkflowStage::kStructure: return structure.enabled;
    case WorkflowStage::kEstimate: return estimate.enabled;
    case WorkflowStage::kRecalibrate:
    case WorkflowStage::kReestimate: return recalibrate;
    case WorkflowStage::kRestructure: return recalibrate && structure.enabled;
    case WorkflowStage::kValidate: return validate.enabled;
  }
  return false;
}

Workflow ReadWorkflow(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw InputError(path, "workflow file not found", "Give the workflow TOML (schemas/workflow.md)");
  const toml::table root = ParseTomlFile(path);
  Workflow w;
  w.path = fs::absolute(path).lexically_normal().string();
  const fs::path base = fs::path(w.path).parent_path();

  static const std::set<std::string> kTopLevel = {
      "output",    "aircraft", "model_structure", "recalibrate", "ingest",
      "kinematic", "structure", "estimate",       "validate",    "archive"};
  for (const auto& [key, value] : root) {
    if (!kTopLevel.count(std::string(key.str())))
      throw InputError(TomlWhere(path, value), "unknown key '" + std::string(key.str()) + "'",
                       "Known keys: output, aircraft, model_structure, recalibrate, the stage tables "
                       "[ingest] [kinematic] [structure] [estimate] [validate] and [archive]");
  }
  w.output = Resolve(base, ReadString(root, "output", path));
  if (w.output.empty())
    throw InputError(path, "no 'output' folder", "Add output = \"...\" (relative to this file)");
  w.aircraft = Resolve(base, ReadString(root, "aircraft", path));
  if (const toml::node* n = root.get("recalibrate")) {
    internal::ReadTomlValue(*n, TomlWhere(path, *n) + " key 'recalibrate'", &w.recalibrate);
    if (w.recalibrate && !(root.contains("kinematic") && root.contains("estimate")))
      throw InputError(TomlWhere(path, *n) + " key 'recalibrate'",
                       "recalibrate needs a [kinematic] and an [estimate] table (it runs the "
                       "kinematic stage again with the estimate's air-data delays)",
                       "Add them, or remove recalibrate");
  }
  w.model_structure = Resolve(base, ReadString(root, "model_structure", path));
  const bool aero = root.contains("structure") || root.contains("estimate");
  if (aero && w.model_structure.empty())
    throw InputError(path, "[structure] or [estimate] without a model structure",
                     "Add model_structure = \"...\" (TOML, workflows/structures/)");
  if ((aero || root.contains("validate")) && w.aircraft.empty())
    throw InputError(path, "[structure], [estimate] or [validate] without an aircraft",
                     "Add aircraft = \"...\" (TOML, schemas/aircraft.md)");

  const std::string why_out = "aeroid run writes every artifact under output = \"" + w.output + "\"";
  ReadStep(root, "ingest", path, {"output"}, why_out,
           [&](IngestOptions* o) { o->output = w.ManeuverFolder(); }, &w.ingest);
  if (!w.ingest.enabled)
    throw InputError(path, "no [ingest] table",
                     "Add [ingest] with inputs = [...] (raw files or folders) and channel_map");
  ResolveAll(base, &w.ingest.options.inputs);
  w.ingest.options.channel_map = Resolve(base, w.ingest.options.channel_map);
  w.ingest.options.manifest = Resolve(base, w.ingest.options.manifest);
  if (!w.ingest.maneuver_ids.empty())
    throw InputError(path + " [ingest]", "maneuver_ids has no meaning for ingest",
                     "Name the raw files or folders in inputs");

  const std::string maneuvers = w.ManeuverFolder();
  ReadStep(root, "kinematic", path, {"maneuvers", "inputs", "output", "delays_from_model"},
           why_out +
               "; the inputs are the ingest's maneuvers (select with maneuver_ids), and "
               "recalibrate = true (top level) takes the air-data delays from the estimate's model",
           [&](KinematicOptions* o) {
             o->inputs = {maneuvers};
             o->output = w.CalibrationPath();
           },
           &w.kinematic);
  const std::set<std::string> aero_refused = {"structure", "maneuvers", "calibration", "output",
                                              "structure_selection"};
  const std::string aero_why = why_out +
                               "; the model structure is the top-level model_structure, the "
                               "maneuvers the ingest's (select with maneuver_ids)";
  ReadStep(root, "structure", path, aero_refused, aero_why,
           [&](StructureOptions* o) {
             o->structure = w.model_structure;
             o->maneuvers = {maneuvers};
             o->output = w.StructurePath();
           },
           &w.structure);
  w.structure.options.model = Resolve(base, w.structure.options.model);
  ReadStep(root, "estimate", path, aero_refused, aero_why,
           [&](EstimateOptions* o) {
             o->structure = w.model_structure;
             o->maneuvers = {maneuvers};
             o->output = w.ModelPath();
           },
           &w.estimate);
  ReadStep(root, "validate", path,
           {"maneuvers", "calibration", "model", "structure", "output", "report"},
           why_out + "; the model is the estimate's, the maneuvers the ingest's",
           [&](ValidateOptions* o) {
             o->maneuvers = {maneuvers};
             o->model = w.ModelPath();
           },
           &w.validate);
  ResolveAll(base, &w.validate.options.compare_models);
  w.validate.options.plotly_js = Resolve(base, w.validate.options.plotly_js);

  if (const toml::node* node = root.get("archive")) {
    const toml::table* table = node->as_table();
    if (!table)
      throw InputError(TomlWhere(path, *node), "'archive' must be a table",
                       "Write it as [archive] with folder, register and tags");
    if (!w.estimate.enabled)
      throw InputError(TomlWhere(path, *node) + " [archive]",
                       "an archive without [estimate]: no model is made to register",
                       "Add an [estimate] table or remove [archive]");
    ReadOptionsToml(*table, path + " [archive]", &w.archive);
    w.archive.archive = Resolve(base, w.archive.archive);
  }

  if (w.validate.enabled && !w.estimate.enabled)
    throw InputError(path, "[validate] without [estimate]",
                     "Validation needs the identified model: add an [estimate] table");
  return w;
}

}  // namespace aeroid
