// The units of a workflow (see workflow_units.h): stage options built from
// the workflow, the provenance each artifact must carry, and the in-process
// Run<Stage> calls.
#include "workflow/workflow_units.h"

#include <fnmatch.h>

#include <algorithm>
#include <filesystem>

#include "core/error.h"
#include "core/progress.h"
#include "core/sha256.h"
#include "estimation/calibration.h"
#include "estimation/model_artifact.h"
#include "estimation/structure_artifact.h"
#include "io/artifact_atomic.h"
#include "io/channel_map.h"
#include "io/maneuver_artifact.h"
#include "io/provenance.h"
#include "model/aircraft_config.h"

namespace aeroid::internal {
namespace {

namespace fs = std::filesystem;

constexpr const char* kValidationSchema = "aeroid.validation";  // validate_artifact.cc
constexpr int kValidationSchemaVersion = 1;
constexpr const char* kValidationPartSchema = "aeroid.validation_part";  // validate_part.cc

std::string Stem(const std::string& path) { return fs::path(path).stem().string(); }

// The maneuvers whose ids match any of the patterns ([] = all), in order.
std::vector<std::string> Matching(const std::vector<std::string>& maneuvers,
                                  const std::vector<std::string>& patterns) {
  if (patterns.empty()) return maneuvers;
  std::vector<std::string> out;
  for (const std::string& m : maneuvers) {
    const std::string id = Stem(m);
    for (const std::string& p : patterns) {
      if (fnmatch(p.c_str(), id.c_str(), 0) == 0) {
        out.push_back(m);
        break;
      }
    }
  }
  return out;
}

// The same for a stage's maneuver_ids, which must match some maneuver.
std::vector<std::string> Select(const std::vector<std::string>& maneuvers,
                                const std::vector<std::string>& patterns, const char* stage) {
  if (patterns.empty() || maneuvers.empty()) return maneuvers;  // none yet: a plan
  const std::vector<std::string> out = Matching(maneuvers, patterns);
  if (out.empty())
    throw InputError(std::string("workflow [") + stage + "] maneuver_ids",
                     "the patterns match none of the " + std::to_string(maneuvers.size()) +
                         " ingested maneuvers",
                     "Check the patterns against the file stems in the maneuvers folder");
  return out;
}

std::vector<std::string> Failures(const BatchOutcome& o) {
  std::vector<std::string> out;
  for (const ItemFailure& f : o.failures) out.push_back(f.item + ": " + f.reason);
  for (const ItemFailure& f : o.output_failures) out.push_back("not written: " + f.item + ": " + f.reason);
  return out;
}

void RequireWritten(const std::string& path, const BatchOutcome& outcome, const char* stage) {
  std::error_code ec;
  if (outcome.output_failures.empty() && fs::is_regular_file(path, ec)) return;
  std::string why = outcome.output_failures.empty() ? std::string("no artifact written")
                                                    : outcome.output_failures.front().reason;
  throw InputError(path, std::string(stage) + " did not write its artifact: " + why,
                   "See the stage's messages above");
}

// The one-artifact check shared by the whole stages.
std::function<std::string(const CompletionRecord&, FileHashes*)> ArtifactCheck(
    std::string artifact, ExpectedProvenance expected) {
  return [artifact, expected](const CompletionRecord&, FileHashes* hashes) {
    return ProvenanceStaleReason(artifact, expected, hashes);
  };
}

std::vector<std::string> AircraftFiles(const std::string& aircraft) {
  std::vector<std::string> out;
  for (const InputRecord& r : AircraftConfigInputs(aircraft)) out.push_back(r.path);
  return out;
}

}  // namespace

const Aircraft& AircraftOnce::Get() {
  if (!aircraft_) aircraft_ = LoadAircraftConfig(path_);
  return *aircraft_;
}

std::string RecordPath(const Workflow& w, const std::string& unit) {
  return w.StateFolder() + "/" + unit + ".toml";
}

std::vector<Unit> IngestUnits(const Workflow& w, int num_threads) {
  const IngestOptions& base = w.ingest.options;
  const ChannelMap map = ReadChannelMap(base.channel_map);
  const std::vector<std::string> files = ListIngestInputs(base, map);
  std::vector<Unit> units;
  std::map<std::string, std::string> first_with;
  for (const std::string& file : files) {
    const std::string stem = Stem(file);
    IngestOptions o = base;
    o.inputs = {file};
    o.num_threads = num_threads;
    Unit u;
    u.stage = WorkflowStage::kIngest;
    u.name = "ingest/" + stem;
    u.record = RecordPath(w, u.name);
    u.inputs = {file};
    if (const std::string t = map.TimeFileFor(file); !t.empty()) u.inputs.push_back(t);
    u.inputs.push_back(base.channel_map);
    if (!base.manifest.empty()) u.inputs.push_back(base.manifest);
    u.inputs.push_back(w.path);
    u.options = ResultOptions(OptionFields(o));
    const ExpectedProvenance expected{kManeuverSchema, kManeuverSchemaVersion, ""};
    u.stale = [expected](const CompletionRecord& r, FileHashes* hashes) -> std::string {
      if (r.outputs.empty()) return "the record lists no maneuver";
      for (const OutputRecord& out : r.outputs)
        if (std::string why = ProvenanceStaleReason(out.path, expected, hashes); !why.empty())
          return why;
      return "";
    };
    auto [it, inserted] = first_with.emplace(stem, file);
    if (!inserted) {
      const std::string other = it->second;
      u.run = [file, other, stem]() -> UnitResult {
        throw InputError(file, "maneuver id '" + stem + "' is already taken by " + other,
                         "Rename one of the files");
      };
    } else {
      u.run = [o]() {
        const ProgressSink old = SetProgressSink({});  // one log line per file instead
        IngestSummary s;
        try {
          s = RunIngest(o);
        } catch (...) {
          SetProgressSink(old);
          throw;
        }
        SetProgressSink(old);
        if (!s.outcome.ok() || s.written.empty()) {
          const std::vector<std::string> f = Failures(s.outcome);
          throw InputError(o.inputs.front(), f.empty() ? "no maneuver written" : f.front());
        }
        UnitResult r;
        for (const IngestedManeuver& m : s.written) r.outputs.push_back(m.artifact);
        r.report = std::to_string(s.maneuvers) + " maneuver(s), " + std::to_string(s.samples) +
                   " samples, " + std::to_string(s.warnings) + " quality warning(s)";
        return r;
      };
    }
    units.push_back(std::move(u));
  }
  return units;
}

std::vector<std::string> IngestedManeuvers(const std::vector<Unit>& ingest,
                                           std::vector<std::string>* missing) {
  std::vector<std::string> out;
  for (const Unit& u : ingest) {
    const auto r = ReadCompletionRecord(u.record);
    if (!r) {
      missing->push_back(u.name);
      continue;
    }
    for (const OutputRecord& o : r->outputs) out.push_back(o.path);
  }
  return out;
}

Unit StageUnit(const Workflow& w, WorkflowStage stage, const std::vector<std::string>& maneuvers,
               const std::vector<Unit>& ingest, int num_threads, AircraftOnce* aircraft,
               const std::vector<Unit>& parts) {
  Unit u;
  u.stage = stage;
  u.name = WorkflowStageName(stage);
  u.record = RecordPath(w, u.name);
  for (const Unit& i : ingest) u.inputs.push_back(i.record);
  for (int s = 1; s < static_cast<int>(stage); ++s)
    if (w.Enabled(static_cast<WorkflowStage>(s)))
      u.inputs.push_back(RecordPath(w, WorkflowStageName(static_cast<WorkflowStage>(s))));
  if (stage != WorkflowStage::kKinematic && stage != WorkflowStage::kRecalibrate) {
    for (const std::string& f : AircraftFiles(w.aircraft)) u.inputs.push_back(f);
    if (stage != WorkflowStage::kValidate) u.inputs.push_back(w.model_structure);
  }
  u.inputs.push_back(w.path);
  // The first pass's calibration (structure, estimate); the validation's is the final one.
  const std::string calibration = w.kinematic.enabled ? w.FirstCalibrationPath() : "";

  switch (stage) {
    case WorkflowStage::kKinematic:
    case WorkflowStage::kRecalibrate: {
      KinematicOptions o = w.kinematic.options;
      o.inputs = Select(maneuvers, w.kinematic.maneuver_ids, "kinematic");
      o.num_threads = num_threads;
      o.output = w.FirstCalibrationPath();
      // The second calibration's provenance hashes the first calibration and
      // the first model it starts from and holds the delays of.
      if (stage == WorkflowStage::kRecalibrate)
        o = SecondCalibrationOptions(o, w.FirstCalibrationPath(), w.FirstModelPath(),
                                     w.CalibrationPath());
      u.options = ResultOptions(OptionFields(o));
      u.stale = ArtifactCheck(o.output, {kCalibrationSchema, kCalibrationSchemaVersion, ""});
      u.run = [o] {
        const KinematicSummary s = RunKinematic(o);
        RequireWritten(o.output, s.outcome, "kinematic");
        return UnitResult{{o.output}, {}, Failures(s.outcome), s.BriefReport()};
      };
      break;
    }
    case WorkflowStage::kStructure:
    case WorkflowStage::kRestructure: {
      StructureOptions o = w.structure.options;
      o.maneuvers = Select(maneuvers, w.structure.maneuver_ids, "structure");
      o.calibration = calibration;
      o.output = w.FirstStructurePath();
      // The second starts from the first model (its provenance hashes it).
      if (stage == WorkflowStage::kRestructure)
        o = SecondStructureOptions(o, w.FirstModelPath(), w.CalibrationPath(), w.StructurePath());
      o.num_threads = num_threads;
      u.options = ResultOptions(OptionFields(o));
      u.stale = ArtifactCheck(o.output, {kStructureSchema, kStructureSchemaVersion, w.aircraft});
      u.run = [o, aircraft] {
        const StructureSummary s = RunStructure(o, aircraft->Get());
        RequireWritten(o.output, s.outcome, "structure");
        return UnitResult{{o.output}, {}, Failures(s.outcome), s.BriefReport()};
      };
      break;
    }
    case WorkflowStage::kEstimate:
    case WorkflowStage::kReestimate: {
      EstimateOptions o = w.estimate.options;
      o.maneuvers = Select(maneuvers, w.estimate.maneuver_ids, "estimate");
      o.calibration = stage == WorkflowStage::kReestimate ? w.CalibrationPath() : calibration;
      o.structure_selection = !w.structure.enabled ? ""
                              : stage == WorkflowStage::kReestimate ? w.StructurePath()
                                                                    : w.FirstStructurePath();
      o.output = stage == WorkflowStage::kReestimate ? w.ModelPath() : w.FirstModelPath();
      o.num_threads = num_threads;
      u.options = ResultOptions(OptionFields(o));
      u.stale = ArtifactCheck(o.output, {kModelSchema, kModelSchemaVersion, w.aircraft});
      u.run = [o, aircraft] {
        const EstimateSummary s = RunEstimate(o, aircraft->Get());
        RequireWritten(o.output, s.outcome, "estimate");
        // The run registers the model in the archive once the unit has
        // finished (run_workflow.cc), as aeroid-estimate does.
        UnitResult r{{o.output}, {}, Failures(s.outcome), s.BriefReport()};
        return r;
      };
      break;
    }
    case WorkflowStage::kValidate: {
      ValidateOptions o = w.validate.options;
      o.maneuvers = Select(maneuvers, w.validate.maneuver_ids, "validate");
      o.calibration = w.kinematic.enabled ? w.CalibrationPath() : "";
      o.model = w.ModelPath();
      o.structure = w.structure.enabled ? w.StructurePath() : "";
      o.output = w.ValidationPath();
      o.report = w.ReportFolder();
      o.num_threads = num_threads;
      // It reads the parts (the part units' inputs cover the ingest).
      u.inputs.clear();
      for (const Unit& p : parts) u.inputs.push_back(p.record);
      for (int s = 1; s < static_cast<int>(stage); ++s)
        if (w.Enabled(static_cast<WorkflowStage>(s)))
          u.inputs.push_back(RecordPath(w, WorkflowStageName(static_cast<WorkflowStage>(s))));
      for (const std::string& f : AircraftFiles(w.aircraft)) u.inputs.push_back(f);
      u.inputs.push_back(w.path);
      // The validation artifact's provenance does not name the aircraft
      // config; the record hashes it and its DAVE-ML files instead, and the
      // parts it was assembled from.
      u.options = ResultOptions(OptionFields(o));
      u.stale = ArtifactCheck(o.output, {kValidationSchema, kValidationSchemaVersion, ""});
      std::vector<std::string> part_paths;
      for (const std::string& m : o.maneuvers) part_paths.push_back(ValidationPartPath(w, m));
      const std::string aircraft_config = w.aircraft;
      u.run = [o, aircraft, aircraft_config, part_paths] {
        const ValidateSummary s = RunValidateFromParts(o, aircraft->Get(), part_paths);
        RequireWritten(o.output, s.outcome, "validate");
        UnitResult r{{o.output}, {}, Failures(s.outcome), s.BriefReport()};
        std::vector<std::string> report;
        for (const auto& e : fs::recursive_directory_iterator(o.report))
          if (e.is_regular_file() && !IsTemporaryArtifactName(e.path().filename().string()))
            report.push_back(e.path().string());
        std::sort(report.begin(), report.end());
        r.outputs.insert(r.outputs.end(), report.begin(), report.end());
        for (const InputRecord& in : AircraftConfigInputs(aircraft_config))
          r.inputs.push_back({in.path, in.sha256});
        for (const std::string& p : part_paths) r.inputs.push_back({p, Sha256OfFile(p)});
        return r;
      };
      break;
    }
    case WorkflowStage::kIngest:
      AEROID_CHECK_MSG(false, "ingest runs per file (IngestUnits)");
  }
  return u;
}

std::string ValidationPartPath(const Workflow& w, const std::string& maneuver) {
  return w.ValidationPartFolder() + "/" + Stem(maneuver) + ".h5";
}

std::vector<Unit> ValidatePartUnits(const Workflow& w, const std::vector<Unit>& ingest,
                                    int num_threads, AircraftOnce* aircraft) {
  std::vector<Unit> units;
  if (!w.validate.enabled) return units;
  ValidateOptions base = w.validate.options;
  base.calibration = w.kinematic.enabled ? w.CalibrationPath() : "";
  base.model = w.ModelPath();
  base.num_threads = num_threads;
  const std::vector<std::string> aircraft_files = AircraftFiles(w.aircraft);
  for (const Unit& in : ingest) {
    Unit u;
    u.stage = WorkflowStage::kValidate;
    const std::string stem = in.name.substr(std::string("ingest/").size());
    u.name = "validate/" + stem;
    u.record = RecordPath(w, u.name);
    u.inputs = {in.record};
    if (w.kinematic.enabled) u.inputs.push_back(RecordPath(w, w.FinalCalibrationUnit()));
    u.inputs.push_back(RecordPath(w, w.FinalModelUnit()));
    u.inputs.insert(u.inputs.end(), aircraft_files.begin(), aircraft_files.end());
    u.inputs.push_back(w.path);
    // The maneuvers its ingest unit wrote (none yet, or none selected: a
    // unit with nothing to do, which reruns when that changes).
    std::vector<std::string> written;
    if (const auto r = ReadCompletionRecord(in.record))
      for (const OutputRecord& o : r->outputs) written.push_back(o.path);
    ValidateOptions o = ValidatePartOptions(base, "");
    o.maneuvers = Matching(written, w.validate.maneuver_ids);
    u.options = ResultOptions(OptionFields(o));
    u.stale = [](const CompletionRecord& r, FileHashes* hashes) -> std::string {
      for (const OutputRecord& out : r.outputs)
        if (std::string why = ProvenanceStaleReason(out.path, {kValidationPartSchema, 1, ""}, hashes);
            !why.empty())
          return why;
      return "";
    };
    const std::string aircraft_config = w.aircraft;
    std::vector<std::string> part_paths;
    for (const std::string& m : o.maneuvers) part_paths.push_back(ValidationPartPath(w, m));
    u.run = [base, o, part_paths, aircraft, aircraft_config]() {
      UnitResult r;
      int failed = 0;
      if (!part_paths.empty()) fs::create_directories(fs::path(part_paths.front()).parent_path());
      for (size_t k = 0; k < o.maneuvers.size(); ++k) {
        ValidateOptions one = ValidatePartOptions(base, o.maneuvers[k]);
        one.output = part_paths[k];
        const ProgressSink old = SetProgressSink({});
        ValidationPart part;
        try {
          part = RunValidatePart(one, aircraft->Get());
        } catch (...) {
          SetProgressSink(old);
          throw;
        }
        SetProgressSink(old);
        failed += part.failure.has_value();
        r.outputs.push_back(part_paths[k]);
      }
      // A maneuver that cannot be used is the validate unit's failed item.
      r.report = o.maneuvers.empty()
                     ? "no maneuver of this file to validate"
                     : std::to_string(o.maneuvers.size()) + " maneuver(s) simulated" +
                           (failed ? ", " + std::to_string(failed) + " could not be used" : "");
      for (const InputRecord& in : AircraftConfigInputs(aircraft_config))
        r.inputs.push_back({in.path, in.sha256});
      return r;
    };
    units.push_back(std::move(u));
  }
  return units;
}

}  // namespace aeroid::internal
