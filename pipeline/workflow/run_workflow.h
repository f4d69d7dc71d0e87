// `aeroid run`: runs a workflow's stages in order, in process (the
// Run<Stage> functions of pipeline/stages), and skips what is up to date by
// content (workflow/freshness.h). Ingest runs per raw file, one unit each
// ("ingest/<file stem>"); kinematic, structure and estimate are one unit
// each; the validation simulates each raw file's maneuvers in a unit of its
// own ("validate/<file stem>", one part artifact per maneuver), then the
// "validate" unit assembles the artifact and the report (the totals over
// all maneuvers, the held-out/training split) from the parts. A unit that
// runs rewrites its completion record at the end, so a run killed at any
// moment redoes exactly the unfinished units next time; stale temporaries of
// killed writers are removed at the start, and so are the artifacts and
// records of raw files that have left the ingest inputs.
//   Workflow w = ReadWorkflow("workflows/demo.toml");
//   RunOptions o;  o.force = {"structure"};          // and everything after it
//   RunSummary s = RunWorkflow(w, o, [](const std::string& l) { std::cout << l << "\n"; });
//   return s.ExitCode();
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "workflow/workflow.h"

namespace aeroid {

struct RunOptions {
  // Say what would run and why; run nothing, write nothing.
  bool dry_run = false;
  // Stages rerun whatever their state, with every stage after them.
  std::vector<std::string> force;
  // Run this stage alone ("" = all): the stages before it must have completed.
  std::string only;
  // With only = "ingest": just the raw files with these stems ([] = all);
  // with only = "validate": just the validation parts of those files, and
  // no assembly (a scheduler's per-file jobs).
  std::vector<std::string> maneuvers;
  // Worker threads of every stage, 0 = all cores. Artifacts do not depend on it.
  int num_threads = 0;

  template <typename V>
  void VisitFields(V& v) {
    v("dry_run", dry_run, "say what would run and why, run nothing", "");
    v("force", force, "rerun these stages and every stage after them", "");
    v("only", only, "run this stage alone (ingest, kinematic, structure, estimate, validate)", "");
    v("maneuvers", maneuvers,
      "with only = ingest or validate: just the raw files (their validation parts) with these "
      "stems", "");
    v("num_threads", num_threads, "worker threads of every stage, 0 = all cores", "");
  }
  bool IsValid(std::string* error) const;
};

enum class UnitAction { kUpToDate, kRan, kFailed, kSkipped, kWouldRun, kMayRun };
const char* UnitActionName(UnitAction action);

struct UnitOutcome {
  std::string unit;  // "ingest/m0001_doublet", "kinematic", ...
  UnitAction action = UnitAction::kUpToDate;
  std::string reason;  // why it ran, failed, was skipped; "" when up to date
  int failures = 0;    // items (maneuvers, files) that failed in it
  double seconds = 0.0;
  double start_seconds = 0.0;  // when it started running, from the run's start (0 if it did not)
};

// How the run ended: every unit done or up to date; done, but some inputs
// failed (a bad raw file, maneuvers a stage went on without); a stage failed
// on bad input (its dependents skipped).
enum class RunTermination { kDone, kSomeInputsFailed, kBadInput };

struct RunSummary {
  bool dry_run = false;
  std::vector<UnitOutcome> units;
  int stale_temporaries_removed = 0;
  // Raw files no longer in the ingest inputs whose artifacts (maneuvers,
  // validation parts) and records this run removed (a dry run: would
  // remove), so that nothing downstream picks them up; and how many files.
  std::vector<std::string> removed_raw_files;
  int removed_files = 0;
  // The model archive after the run: the version the estimate made (its id,
  // registered now or already), its tags and validation metrics, and the
  // command that lists it; "" when the run registers nothing.
  std::string archive;
  double seconds = 0.0;
  RunTermination termination = RunTermination::kDone;
  int Count(UnitAction action) const;
  // "aeroid run: 34 units: 3 ran, 31 up to date, 0 failed, 0 skipped (12.3 s)"
  // and, on failure, which units failed and why.
  std::string BriefReport() const;
  // 0 done, 1 some inputs failed, 3 bad input (batch.h's exit codes).
  int ExitCode() const;
};

// One unit of the plan, what it reads (for --list and the Snakefile) and the
// completion record it writes.
struct PlannedUnit {
  WorkflowStage stage;
  std::string unit;    // "ingest/<stem>" or the stage name
  std::string record;  // its completion record
  std::vector<std::string> inputs;  // files it reads (upstream records for later stages)
};
std::vector<PlannedUnit> PlanWorkflow(const Workflow& workflow);

// Runs (see the file comment). `log` gets one line per event, each with the
// UTC time; the stages' own progress goes to the progress sink (stderr).
// A bad option is an InputError.
RunSummary RunWorkflow(const Workflow& workflow, const RunOptions& options,
                       const std::function<void(const std::string&)>& log);

}  // namespace aeroid
