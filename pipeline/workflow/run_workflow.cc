// Orchestration of `aeroid run` (see run_workflow.h): the stages in order,
// each unit checked, run or skipped, one log line per event, the closing
// summary and the run record (timings and thread count, kept out of the
// artifacts).
#include "workflow/run_workflow.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/error.h"
#include "archive/registration.h"
#include "core/version.h"
#include "io/artifact_atomic.h"
#include "stages/batch.h"
#include "workflow/workflow_units.h"

namespace aeroid {
namespace {

namespace fs = std::filesystem;
using internal::Unit;
using internal::UnitResult;
using Clock = std::chrono::steady_clock;

std::string UtcNow(const char* format) {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, format, &tm);
  return buf;
}

double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Only what aeroid run wrote under the output folder is ever removed.
bool InOutputFolder(const Workflow& w, const std::string& path) {
  const std::string p = fs::path(path).lexically_normal().string();
  const std::string root = fs::path(w.output).lexically_normal().string() + "/";
  return p.compare(0, root.size(), root) == 0;
}

class Runner {
 public:
  Runner(const Workflow& w, const RunOptions& o, const std::function<void(const std::string&)>& log)
      : w_(w), o_(o), log_(log), run_start_(Clock::now()) {}

  void Log(const std::string& line) const {
    if (log_) log_("[" + UtcNow("%H:%M:%S") + "] " + line);
  }

  // Decides, runs or skips one unit; appends its outcome.
  UnitOutcome Process(const Unit& u, bool forced, bool upstream_pending, bool quiet_skip) {
    UnitOutcome out;
    out.unit = u.name;
    std::string why;
    std::optional<CompletionRecord> record = ReadCompletionRecord(u.record);
    if (forced) {
      why = "forced (--force)";
    } else if (!record) {
      why = "never completed";
    } else {
      why = RecordStaleReason(*record, u.options, &hashes_);
      if (why.empty()) why = u.stale(*record, &hashes_);
    }
    if (why.empty()) {
      out.failures = static_cast<int>(record->failures.size());
      if (o_.dry_run && upstream_pending) {
        out.action = UnitAction::kMayRun;
        out.reason = "up to date now; decided once the stages before it have run";
        Log(u.name + ": " + out.reason);
        return out;
      }
      out.action = UnitAction::kUpToDate;
      if (out.failures > 0)
        out.reason = std::to_string(out.failures) + " item(s) failed when it ran";
      if (!o_.only.empty() && !o_.dry_run) {  // a scheduler's job (Snakemake) sees it done
        std::error_code ec;
        fs::last_write_time(u.record, fs::file_time_type::clock::now(), ec);
      }
      if (!quiet_skip || out.failures > 0)
        Log(u.name + ": up to date" + (out.reason.empty() ? "" : " (" + out.reason + ")"));
      return out;
    }
    out.reason = why;
    if (o_.dry_run) {
      out.action = UnitAction::kWouldRun;
      Log(u.name + ": would run: " + why);
      return out;
    }
    if (!quiet_skip) Log(u.name + ": running: " + why);
    const auto start = Clock::now();
    out.start_seconds = std::chrono::duration<double>(start - run_start_).count();
    std::error_code ec;
    fs::remove(u.record, ec);  // until it has finished again
    try {
      UnitResult r = u.run();
      if (record) RemoveReplaced(*record, r.outputs);
      CompletionRecord rec;
      rec.unit = u.name;
      for (const std::string& path : r.outputs) {
        hashes_.Forget(path);
        rec.outputs.push_back({path, hashes_.Of(path)});
      }
      rec.inputs = r.inputs;
      rec.options = u.options;
      rec.failures = r.failures;
      WriteCompletionRecord(u.record, rec);
      out.action = UnitAction::kRan;
      out.failures = static_cast<int>(r.failures.size());
      out.seconds = Since(start);
      if (!r.report.empty() && !quiet_skip) Log(u.name + ": " + r.report);
      for (const std::string& f : r.failures) Log(u.name + ": failed item: " + f);
      Log(u.name + (quiet_skip ? ": ran (" + why + "): " + r.report : ": done") +
          fmt::format(" in {:.1f} s", out.seconds));
    } catch (const InputError& e) {
      out.action = UnitAction::kFailed;
      out.reason = e.what();
      out.seconds = Since(start);
      Log(u.name + ": FAILED: " + out.reason);
    }
    return out;
  }

  // The outputs a unit's last run wrote that this run did not (a raw file
  // that holds fewer maneuvers now, a maneuver no longer selected): removed.
  void RemoveReplaced(const CompletionRecord& last, const std::vector<std::string>& now) const {
    const std::set<std::string> kept(now.begin(), now.end());
    for (const OutputRecord& o : last.outputs) {
      if (kept.count(o.path) || !InOutputFolder(w_, o.path)) continue;
      std::error_code ec;
      if (fs::remove(o.path, ec)) Log(last.unit + ": removed " + o.path + " (no longer written)");
    }
  }

  FileHashes hashes_;

 private:
  const Workflow& w_;
  const RunOptions& o_;
  const std::function<void(const std::string&)>& log_;
  Clock::time_point run_start_;
};

// The records of units of raw files no longer in the ingest inputs
// (ingest/<stem>, validate/<stem>) and the artifacts they list: removed, or
// only named in a dry run. The maneuver artifact of a raw file that left the
// archive would otherwise stay in the maneuvers folder, where a stage run by
// hand on maneuvers/*.h5, or a scheduler, would take it.
void RemoveOrphans(const Workflow& w, const std::vector<Unit>& ingest, bool dry_run,
                   RunSummary* summary, const Runner& runner) {
  std::set<std::string> current;
  for (const Unit& u : ingest) current.insert(u.name.substr(std::string("ingest/").size()));
  std::set<std::string> gone;
  for (const char* kind : {"ingest", "validate"}) {
    const std::string dir = w.StateFolder() + "/" + kind;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> records;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.path().extension() == ".toml" && !IsTemporaryArtifactName(e.path().filename().string()))
        records.push_back(e.path());
    std::sort(records.begin(), records.end());
    for (const fs::path& record : records) {
      const std::string stem = record.stem().string();
      if (current.count(stem)) continue;
      gone.insert(stem);
      const auto r = ReadCompletionRecord(record.string());
      if (r) {
        for (const OutputRecord& o : r->outputs) {
          if (!InOutputFolder(w, o.path) || !fs::is_regular_file(o.path, ec)) continue;
          ++summary->removed_files;
          if (dry_run) {
            runner.Log(std::string(kind) + "/" + stem + ": would remove " + o.path +
                       " (its raw file is no longer in the ingest inputs)");
          } else if (fs::remove(o.path, ec)) {
            runner.Log(std::string(kind) + "/" + stem + ": removed " + o.path +
                       " (its raw file is no longer in the ingest inputs)");
          }
        }
      }
      if (!dry_run) fs::remove(record, ec);
    }
  }
  summary->removed_raw_files.assign(gone.begin(), gone.end());
}

int RemoveTemporaries(const Workflow& w, fs::file_time_type run_start) {
  int removed = 0;
  std::error_code ec;
  for (const std::string& dir :
       {w.output, w.ManeuverFolder(), w.ReportFolder(), w.ValidationPartFolder(), w.StateFolder(),
        w.StateFolder() + "/ingest", w.StateFolder() + "/validate",
        w.ArchiveFolder() + "/models"})
    if (fs::is_directory(dir, ec)) removed += RemoveStaleTemporaries(dir, run_start);
  return removed;
}

void WriteRunRecord(const Workflow& w, const RunOptions& o, const RunSummary& s,
                    const std::string& started) {
  toml::table t;
  t.insert("workflow", w.path);
  t.insert("aeroid_version", kAeroidVersion);
  t.insert("started_utc", started);
  t.insert("num_threads", o.num_threads);
  t.insert("seconds", s.seconds);
  t.insert("summary", s.BriefReport());
  toml::array units;
  for (const UnitOutcome& u : s.units)
    units.push_back(toml::table{{"unit", u.unit},
                                {"action", UnitActionName(u.action)},
                                {"reason", u.reason},
                                {"failures", u.failures},
                                {"start_s", u.start_seconds},
                                {"seconds", u.seconds}});
  t.insert("unit", std::move(units));
  std::ostringstream text;
  text << "# aeroid run: the last run of " << w.path
       << " (timings and threads live here, not in the artifacts)\n"
       << t << "\n";
  const std::string path = w.output + "/run-record.toml";
  const std::string temp = TemporaryPathFor(path);
  std::ofstream(temp, std::ios::binary) << text.str();
  PublishFile(temp, path);
}

}  // namespace

const char* UnitActionName(UnitAction action) {
  switch (action) {
    case UnitAction::kUpToDate: return "up to date";
    case UnitAction::kRan: return "ran";
    case UnitAction::kFailed: return "failed";
    case UnitAction::kSkipped: return "skipped";
    case UnitAction::kWouldRun: return "would run";
    case UnitAction::kMayRun: return "may run";
  }
  return "?";
}

bool RunOptions::IsValid(std::string* error) const {
  WorkflowStage s;
  for (const std::string& f : force) {
    if (!ParseWorkflowStage(f, &s)) {
      *error = "--force: unknown stage '" + f +
               "' (ingest, kinematic, structure, estimate or validate)";
      return false;
    }
  }
  if (!only.empty() && !ParseWorkflowStage(only, &s)) {
    *error = "--only: unknown stage '" + only +
             "' (ingest, kinematic, structure, estimate or validate)";
    return false;
  }
  if (!maneuvers.empty() && only != "ingest" && only != "validate") {
    *error = "--maneuver needs --only ingest or --only validate (it selects raw files: their "
             "ingest, or the validation of what their ingest wrote)";
    return false;
  }
  if (num_threads < 0) {
    *error = "num_threads must be >= 0, got " + std::to_string(num_threads);
    return false;
  }
  return true;
}

int RunSummary::Count(UnitAction action) const {
  int n = 0;
  for (const UnitOutcome& u : units) n += u.action == action;
  return n;
}

std::string RunSummary::BriefReport() const {
  std::string s = fmt::format("aeroid run: {} unit(s): ", units.size());
  if (dry_run)
    s += fmt::format("{} would run, {} may run, {} up to date (dry run, nothing done)",
                     Count(UnitAction::kWouldRun), Count(UnitAction::kMayRun),
                     Count(UnitAction::kUpToDate));
  else
    s += fmt::format("{} ran, {} up to date, {} failed, {} skipped ({:.1f} s)",
                     Count(UnitAction::kRan), Count(UnitAction::kUpToDate),
                     Count(UnitAction::kFailed), Count(UnitAction::kSkipped), seconds);
  int items = 0;
  for (const UnitOutcome& u : units) items += u.failures;
  if (items > 0) s += fmt::format("; {} item(s) failed inside units", items);
  if (stale_temporaries_removed > 0)
    s += fmt::format("; removed {} stale temporary file(s)", stale_temporaries_removed);
  if (!removed_raw_files.empty()) {
    s += fmt::format("; {} {} file(s) of {} raw file(s) no longer in the ingest inputs:",
                     dry_run ? "would remove" : "removed", removed_files,
                     removed_raw_files.size());
    for (size_t i = 0; i < removed_raw_files.size() && i < 10; ++i)
      s += " " + removed_raw_files[i];
    if (removed_raw_files.size() > 10)
      s += fmt::format(" and {} more", removed_raw_files.size() - 10);
  }
  for (const UnitOutcome& u : units)
    if (u.action == UnitAction::kFailed || u.action == UnitAction::kSkipped)
      s += "\n  " + u.unit + ": " + std::string(UnitActionName(u.action)) + ": " + u.reason;
  if (!archive.empty()) s += "\n" + archive;
  return s;
}

int RunSummary::ExitCode() const {
  switch (termination) {
    case RunTermination::kDone: return kExitOk;
    case RunTermination::kSomeInputsFailed: return kExitSomeFailed;
    case RunTermination::kBadInput: return kExitNothingDone;
  }
  return kExitNothingDone;
}

std::vector<PlannedUnit> PlanWorkflow(const Workflow& w) {
  std::vector<PlannedUnit> plan;
  const std::vector<Unit> ingest = internal::IngestUnits(w, 0);
  for (const Unit& u : ingest) plan.push_back({u.stage, u.name, u.record, u.inputs});
  internal::AircraftOnce aircraft(w.aircraft);
  for (int s = 1; s < kNumWorkflowStages; ++s) {
    const auto stage = static_cast<WorkflowStage>(s);
    if (!w.Enabled(stage)) continue;
    std::vector<Unit> parts;
    if (stage == WorkflowStage::kValidate) {
      parts = internal::ValidatePartUnits(w, ingest, 0, &aircraft);
      for (const Unit& u : parts) plan.push_back({u.stage, u.name, u.record, u.inputs});
    }
    // The maneuvers are not known before the ingest: a placeholder list.
    const Unit u = internal::StageUnit(w, stage, {}, ingest, 0, &aircraft, parts);
    plan.push_back({u.stage, u.name, u.record, u.inputs});
  }
  return plan;
}

RunSummary RunWorkflow(const Workflow& w, const RunOptions& o,
                       const std::function<void(const std::string&)>& log) {
  std::string error;
  if (!o.IsValid(&error)) throw InputError("aeroid run", error, "See aeroid run --help");
  const auto start = Clock::now();
  const auto run_start = fs::file_time_type::clock::now();
  const std::string started = UtcNow("%Y-%m-%dT%H:%M:%SZ");
  RunSummary summary;
  summary.dry_run = o.dry_run;
  Runner runner(w, o, log);
  WorkflowStage only = WorkflowStage::kIngest;
  const bool has_only = !o.only.empty() && ParseWorkflowStage(o.only, &only);
  int first_forced = kNumWorkflowStages;
  for (const std::string& f : o.force) {
    WorkflowStage s;
    ParseWorkflowStage(f, &s);
    first_forced = std::min(first_forced, static_cast<int>(s));
  }
  runner.Log(std::string("aeroid run ") + w.path + (o.dry_run ? " (dry run)" : "") + ", " +
             kAeroidVersion);
  if (!o.dry_run) {
    fs::create_directories(w.StateFolder());
    summary.stale_temporaries_removed = RemoveTemporaries(w, run_start);
    if (summary.stale_temporaries_removed > 0)
      runner.Log(fmt::format("removed {} stale temporary file(s) of killed runs",
                             summary.stale_temporaries_removed));
  }

  std::vector<Unit> ingest = internal::IngestUnits(w, o.num_threads);
  // A per-file job (--maneuver) leaves the other files' records alone.
  if (o.maneuvers.empty()) RemoveOrphans(w, ingest, o.dry_run, &summary, runner);
  bool pending = false;       // dry run: an earlier unit would run
  std::string blocked;        // a stage that failed: the later ones cannot run
  bool items_failed = false;  // some inputs failed
  internal::AircraftOnce aircraft(w.aircraft);

  if (!has_only || only == WorkflowStage::kIngest) {
    const std::set<std::string> chosen(o.maneuvers.begin(), o.maneuvers.end());
    std::set<std::string> found;
    int ran = 0, up = 0, failed = 0;
    for (const Unit& u : ingest) {
      const std::string stem = u.name.substr(std::string("ingest/").size());
      if (!chosen.empty() && !chosen.count(stem)) continue;
      found.insert(stem);
      UnitOutcome out = runner.Process(u, first_forced == 0, false, true);
      ran += out.action == UnitAction::kRan;
      up += out.action == UnitAction::kUpToDate;
      failed += out.action == UnitAction::kFailed;
      pending |= out.action == UnitAction::kWouldRun;
      items_failed |= out.action == UnitAction::kFailed || out.failures > 0;
      summary.units.push_back(std::move(out));
    }
    for (const std::string& m : chosen)
      if (!found.count(m))
        throw InputError("--maneuver " + m, "no raw file of the ingest inputs has this stem",
                         "Give the stem of a raw file (aeroid run WORKFLOW --list lists them)");
    runner.Log(fmt::format("ingest: {} file(s): {} ran, {} up to date, {} failed", found.size(),
                           ran, up, failed));
  }

  std::vector<std::string> missing;
  const std::vector<std::string> maneuvers = internal::IngestedManeuvers(ingest, &missing);
  for (int s = 1; s < kNumWorkflowStages; ++s) {
    const auto stage = static_cast<WorkflowStage>(s);
    if (!w.Enabled(stage)) continue;
    const std::string name = WorkflowStageName(stage);
    if (has_only && stage != only) continue;
    if (has_only) {
      if (!missing.empty())
        throw InputError(missing.front(), "has not completed (" + std::to_string(missing.size()) +
                                              " ingest unit(s) without a completion record)",
                         "Run the ingest first: aeroid run " + w.path + " --only ingest");
      for (int before = 1; before < s; ++before) {
        const auto b = static_cast<WorkflowStage>(before);
        if (w.Enabled(b) && !ReadCompletionRecord(internal::RecordPath(w, WorkflowStageName(b))))
          throw InputError(std::string(WorkflowStageName(b)), "has not completed",
                           "Run it first: aeroid run " + w.path + " --only " +
                               WorkflowStageName(b));
      }
    }
    if (!blocked.empty()) {
      summary.units.push_back({name, UnitAction::kSkipped, "needs " + blocked + ", which failed"});
      runner.Log(name + ": skipped: needs " + blocked + ", which failed");
      continue;
    }
    std::vector<Unit> parts;
    if (stage == WorkflowStage::kValidate && !maneuvers.empty()) {
      // Per maneuver first (per ingest unit), then the assembly.
      parts = internal::ValidatePartUnits(w, ingest, o.num_threads, &aircraft);
      const std::set<std::string> chosen(o.maneuvers.begin(), o.maneuvers.end());
      std::set<std::string> found;
      int ran = 0, up = 0, failed = 0;
      for (const Unit& u : parts) {
        const std::string stem = u.name.substr(std::string("validate/").size());
        if (!chosen.empty() && !chosen.count(stem)) continue;
        found.insert(stem);
        UnitOutcome out = runner.Process(u, first_forced <= s, pending, true);
        ran += out.action == UnitAction::kRan;
        up += out.action == UnitAction::kUpToDate;
        failed += out.action == UnitAction::kFailed;
        if (out.action == UnitAction::kFailed && blocked.empty()) blocked = u.name;
        pending |= out.action == UnitAction::kWouldRun || out.action == UnitAction::kMayRun;
        summary.units.push_back(std::move(out));
      }
      for (const std::string& m : chosen)
        if (!found.count(m))
          throw InputError("--maneuver " + m, "no raw file of the ingest inputs has this stem",
                           "Give the stem of a raw file (aeroid run WORKFLOW --list lists them)");
      runner.Log(fmt::format("validate: {} part unit(s): {} ran, {} up to date, {} failed",
                             found.size(), ran, up, failed));
      if (!chosen.empty()) continue;  // the parts alone (a scheduler's per-maneuver jobs)
      if (!blocked.empty()) {
        summary.units.push_back(
            {name, UnitAction::kSkipped, "needs " + blocked + ", which failed"});
        runner.Log(name + ": skipped: needs " + blocked + ", which failed");
        continue;
      }
    }
    UnitOutcome out;
    try {
      if (maneuvers.empty())
        throw InputError(w.ManeuverFolder(), "no maneuver was ingested",
                         "See the ingest's messages above");
      const Unit u =
          internal::StageUnit(w, stage, maneuvers, ingest, o.num_threads, &aircraft, parts);
      out = runner.Process(u, first_forced <= s, pending, false);
    } catch (const InputError& e) {
      if (o.dry_run && pending) {
        out = {name, UnitAction::kMayRun, "decided once the stages before it have run"};
      } else {
        out = {name, o.dry_run ? UnitAction::kWouldRun : UnitAction::kFailed, e.what()};
        runner.Log(name + ": FAILED: " + out.reason);
      }
    }
    if (out.action == UnitAction::kFailed) blocked = name;
    pending |= out.action == UnitAction::kWouldRun || out.action == UnitAction::kMayRun;
    items_failed |= out.failures > 0;
    summary.units.push_back(std::move(out));
  }

  // The model archive: the estimate's model registered (once: a version
  // already there is left as it is), the validation's metrics attached. Not
  // a unit: it writes no artifact, and it happens on every run after the
  // estimate has completed, so a run killed before it registers next time.
  const bool archive_step = !o.dry_run && o.maneuvers.empty() && w.estimate.enabled &&
                            w.archive.enabled &&
                            (!has_only || only == WorkflowStage::kEstimate ||
                             only == WorkflowStage::kReestimate ||
                             only == WorkflowStage::kValidate);
  // With recalibrate the model is the reestimate's (the first pass's is not registered).
  const bool final_model = !w.recalibrate || !has_only || only != WorkflowStage::kEstimate;
  if (archive_step && final_model &&
      ReadCompletionRecord(internal::RecordPath(w, w.FinalModelUnit()))) {
    try {
      RegistrationOptions r = w.archive;
      r.archive = w.ArchiveFolder();
      summary.archive = RegisterModel(w.ModelPath(), r).BriefReport();
      if (w.validate.enabled && ReadCompletionRecord(internal::RecordPath(w, "validate")))
        summary.archive += "; " + AttachValidationMetrics(w.ValidationPath(), r.archive);
      summary.archive += "\n  list it: aeroid models list --archive " + r.archive;
      runner.Log(summary.archive);
    } catch (const InputError& e) {
      summary.archive = "archive: the model was written but not archived: " + std::string(e.what());
      runner.Log(summary.archive);
      items_failed = true;
    }
  }

  summary.seconds = Since(start);
  summary.termination = !blocked.empty() ? RunTermination::kBadInput
                        : items_failed   ? RunTermination::kSomeInputsFailed
                                         : RunTermination::kDone;
  if (!o.dry_run) WriteRunRecord(w, o, summary, started);
  return summary;
}

}  // namespace aeroid
