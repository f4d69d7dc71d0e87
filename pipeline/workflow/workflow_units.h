// The units of work of a workflow (internal to pipeline/workflow): for each
// stage, how to build its options from the workflow and the maneuvers the
// ingest wrote, what its artifacts' provenance must say to be up to date,
// and how to run it in process. run_workflow.cc orders and schedules them.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "model/aircraft.h"
#include "workflow/freshness.h"
#include "workflow/workflow.h"

namespace aeroid::internal {

// What a unit left behind when it ran to its end.
struct UnitResult {
  std::vector<std::string> outputs;   // files written (hashed into the record)
  std::vector<OutputRecord> inputs;   // inputs the run hashes itself (see CompletionRecord)
  std::vector<std::string> failures;  // items that failed, one line each
  std::string report;                 // the stage's brief report, for the log
};

struct Unit {
  WorkflowStage stage;
  std::string name;                 // "ingest/<stem>" or the stage name
  std::string record;               // completion record path
  std::vector<std::string> inputs;  // files it reads, for --list
  std::vector<OptionField> options;  // the stage's options as given (kept in the record)
  // "" if the record's artifacts are what the unit would write now, else why not.
  std::function<std::string(const CompletionRecord&, FileHashes*)> stale;
  // Runs the unit; InputError when it cannot (nothing usable, bad input).
  std::function<UnitResult()> run;
};

// The aircraft, read once when a stage first needs it.
class AircraftOnce {
 public:
  explicit AircraftOnce(std::string path) : path_(std::move(path)) {}
  const Aircraft& Get();

 private:
  std::string path_;
  std::optional<Aircraft> aircraft_;
};

std::string RecordPath(const Workflow& w, const std::string& unit);

// One unit per raw file the ingest inputs name (sorted, as aeroid-ingest lists them).
std::vector<Unit> IngestUnits(const Workflow& w, int num_threads);

// The maneuver artifacts the ingest units' records list, in unit order;
// `missing` gets the units without a record.
std::vector<std::string> IngestedManeuvers(const std::vector<Unit>& ingest,
                                           std::vector<std::string>* missing);

// The unit of a whole stage (kinematic, structure, estimate, validate) over
// `maneuvers` (all the ingest wrote; the stage's maneuver_ids select from them).
// The validate unit assembles the validation from the parts that `parts`
// (ValidatePartUnits) make, and reads those for --list.
Unit StageUnit(const Workflow& w, WorkflowStage stage, const std::vector<std::string>& maneuvers,
               const std::vector<Unit>& ingest, int num_threads, AircraftOnce* aircraft,
               const std::vector<Unit>& parts = {});

// The validation's per-maneuver units, one per ingest unit ("validate/<file
// stem>"): each simulates the maneuvers that ingest unit wrote (those the
// [validate] maneuver_ids select) and writes one part artifact per maneuver,
// <output>/validation-parts/<id>.h5. A changed maneuver reruns its own unit
// only; the validate unit then assembles the totals and the report.
std::vector<Unit> ValidatePartUnits(const Workflow& w, const std::vector<Unit>& ingest,
                                    int num_threads, AircraftOnce* aircraft);

// The part artifact of a maneuver artifact.
std::string ValidationPartPath(const Workflow& w, const std::string& maneuver);

}  // namespace aeroid::internal
