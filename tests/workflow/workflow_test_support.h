// A small demo workflow for the tests of `aeroid run`: a 3-maneuver F-16
// archive from the simulate stage (the demo's config, fewer maneuvers), a
// copy of the F-16 aircraft config and its DAVE-ML files (so a test may
// change the baseline), and a workflow file with short fits, all in the
// test's scratch folder. Seconds, not minutes.
#pragma once

#include <map>
#include <string>

#include "workflow/run_workflow.h"

namespace aeroid::testing {

// False (with `why`) when the shared F-16 DAVE-ML files are absent.
bool SmallWorkflowAvailable(std::string* why);

// Writes archive/, aircraft/ and workflow.toml under `dir`; returns the workflow path.
std::string MakeSmallWorkflow(const std::string& dir);

// Runs it in process (progress and log silenced); unit name -> action.
std::map<std::string, UnitAction> RunSmallWorkflow(const std::string& workflow,
                                                   const RunOptions& options = {},
                                                   RunSummary* summary = nullptr);

// Every file under `dir`/out except the run's bookkeeping (.aeroid-run/,
// run-record.toml), by path relative to out/, with its bytes.
std::map<std::string, std::string> OutputBytes(const std::string& dir);

// The names of files under `dir` (recursively) that are temporaries of
// killed writers (".<name>.tmp.<pid>.<n>").
std::vector<std::string> Temporaries(const std::string& dir);

}  // namespace aeroid::testing
