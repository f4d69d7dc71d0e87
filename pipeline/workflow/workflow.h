// The workflow file of `aeroid run` (layout: schemas/workflow.md): one TOML
// file that names the archive and its channel map, the aircraft, the model
// structure, each stage's options and the output folder. Paths in it are
// relative to the workflow file; ReadWorkflow makes them absolute, so a run
// gives the same artifacts from whichever folder it is started.
//   output = "../demo-output"
//   aircraft = "aircraft/f16.toml"
//   model_structure = "simulate/f16_demo_structure.toml"
//   [ingest]      inputs = ["../demo-output/archive/raw"]  channel_map = "..."
//   [kinematic]   free = [...]
//   [structure]   maneuver_ids = ["m000[1-9]_*", "m001[0-5]_*"]
//   [estimate]    ...
//   [validate]    ...
//   [archive]     folder = "../demo-output/aeroid-archive"  register = true  tags = ["demo"]
// Each stage table holds that stage's option keys (the Options field names);
// the keys the workflow fills itself (where the artifacts go and come from)
// are refused with a message saying so. A stage whose table is absent does
// not run (ingest is required). [archive] says where and how the estimate's
// model versions are registered (registration.h; default: register in
// <output>/aeroid-archive, no tags).
#pragma once

#include <string>
#include <vector>

#include "archive/registration.h"
#include "stages/estimate.h"
#include "stages/ingest.h"
#include "stages/kinematic.h"
#include "stages/structure.h"
#include "stages/validate.h"

namespace aeroid {

// The stages of a workflow, in the order they run; each depends on all before it.
// kRecalibrate, kRestructure and kReestimate run only with `recalibrate =
// true`: the kinematic stage again with the first model's air-data delays
// held (KinematicOptions::delays_from_model), then the structure (with
// [structure]) and the estimate again on that calibration; the first pass
// writes calibration_first.h5, structure_first.h5 and model_first.h5.
enum class WorkflowStage {
  kIngest = 0,
  kKinematic,
  kStructure,
  kEstimate,
  kRecalibrate,
  kRestructure,
  kReestimate,
  kValidate
};
inline constexpr int kNumWorkflowStages = 8;
const char* WorkflowStageName(WorkflowStage stage);
// "ingest" -> kIngest, ...; false for an unknown name.
bool ParseWorkflowStage(const std::string& name, WorkflowStage* stage);

template <typename Options>
struct WorkflowStep {
  bool enabled = false;
  Options options;  // paths absolute; the workflow's own fields filled at run time
  // Maneuver ids (artifact file stems) this stage uses, as glob patterns
  // (fnmatch); [] = every maneuver the ingest wrote.
  std::vector<std::string> maneuver_ids;
};

struct Workflow {
  std::string path;             // the workflow file, absolute
  std::string output;           // output folder, absolute
  std::string aircraft;         // aircraft config, absolute; "" = none (ingest/kinematic only)
  std::string model_structure;  // model structure TOML, absolute; "" = none
  // Calibrate twice (top-level `recalibrate`): needs [kinematic] and [estimate].
  bool recalibrate = false;
  WorkflowStep<IngestOptions> ingest;
  WorkflowStep<KinematicOptions> kinematic;
  WorkflowStep<StructureOptions> structure;
  WorkflowStep<EstimateOptions> estimate;
  WorkflowStep<ValidateOptions> validate;
  // [archive]: the model archive every model version the estimate writes is
  // registered in (folder absolute, "" = ArchiveFolder()'s default), whether, and its tags.
  RegistrationOptions archive;

  bool Enabled(WorkflowStage stage) const;
  // Where the workflow puts its artifacts, under `output`.
  std::string ManeuverFolder() const { return output + "/maneuvers"; }
  // The final calibration and model (the recalibration's when recalibrate).
  std::string CalibrationPath() const { return output + "/calibration.h5"; }
  std::string StructurePath() const { return output + "/structure.h5"; }
  std::string ModelPath() const { return output + "/model.h5"; }
  // The first pass's: the same files without recalibrate.
  std::string FirstCalibrationPath() const {
    return recalibrate ? output + "/calibration_first.h5" : CalibrationPath();
  }
  std::string FirstStructurePath() const {
    return recalibrate ? output + "/structure_first.h5" : StructurePath();
  }
  std::string FirstModelPath() const {
    return recalibrate ? output + "/model_first.h5" : ModelPath();
  }
  // The units that wrote the final calibration and model.
  const char* FinalCalibrationUnit() const { return recalibrate ? "recalibrate" : "kinematic"; }
  const char* FinalModelUnit() const { return recalibrate ? "reestimate" : "estimate"; }
  std::string ValidationPath() const { return output + "/validation.h5"; }
  // The validation's per-maneuver parts, <id>.h5 (schemas/validation.md).
  std::string ValidationPartFolder() const { return output + "/validation-parts"; }
  std::string ReportFolder() const { return output + "/report"; }
  std::string ArchiveFolder() const {
    return archive.archive.empty() ? output + "/aeroid-archive" : archive.archive;
  }
  // The run's own bookkeeping (completion records, the run record).
  std::string StateFolder() const { return output + "/.aeroid-run"; }
};

// Reads and checks a workflow file. Any problem (syntax, unknown or refused
// key, bad option value, a stage that needs what is not given) is an
// InputError naming the file, line and key.
Workflow ReadWorkflow(const std::string& path);

}  // namespace aeroid
