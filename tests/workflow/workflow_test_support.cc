// The small demo workflow of the tests (see workflow_test_support.h).
#include "workflow/workflow_test_support.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/progress.h"
#include "io/artifact_atomic.h"
#include "stages/simulate.h"
#include "support/test_support.h"

namespace aeroid::testing {
namespace fs = std::filesystem;

bool SmallWorkflowAvailable(std::string* why) {
  for (const char* f : {"F16_aero.dml", "F16_prop.dml", "F16_inertia.dml"}) {
    if (!fs::exists(SharedPath(std::string("data/daveml/") + f))) {
      *why = "shared data absent: data/daveml/" + std::string(f) + " (set AEROID_SHARED)";
      return false;
    }
  }
  return true;
}

std::string MakeSmallWorkflow(const std::string& dir) {
  SimulateOptions sim;
  sim.config = SourcePath("workflows/simulate/f16_demo.toml");
  sim.output = dir + "/archive";
  sim.maneuvers = 3;
  const ProgressSink old = SetProgressSink({});
  const bool ok = RunSimulate(sim).outcome.ok();
  SetProgressSink(old);
  EXPECT_TRUE(ok) << "simulate failed";

  // The aircraft config and its DAVE-ML files, copied so a test may edit them.
  fs::create_directories(dir + "/aircraft");
  std::string config = ReadFileOrEmpty(SourcePath("workflows/aircraft/f16.toml"));
  const std::string shared_prefix = "../../../shared/data/daveml/";
  for (size_t at; (at = config.find(shared_prefix)) != std::string::npos;)
    config.replace(at, shared_prefix.size(), "");
  std::ofstream(dir + "/aircraft/f16.toml") << config;
  for (const char* f : {"F16_aero.dml", "F16_prop.dml", "F16_inertia.dml"})
    fs::copy_file(SharedPath(std::string("data/daveml/") + f), dir + "/aircraft/" + f);
  std::ofstream(dir + "/plotly.min.js") << "/* a stand-in for plotly.js in the tests */\n";

  const std::string workflow = dir + "/workflow.toml";
  std::ofstream(workflow) << "output = \"out\"\n"
                          << "aircraft = \"aircraft/f16.toml\"\n"
                          << "model_structure = \""
                          << SourcePath("workflows/simulate/f16_demo_structure.toml") << "\"\n"
                          << "[ingest]\n"
                          << "inputs = [\"archive/raw\"]\n"
                          << "channel_map = \"archive/channel_map.toml\"\n"
                          << "manifest = \"archive/manifest.csv\"\n"
                          << "[kinematic]\n"
                          << "noise_cycles = 1\nmax_iterations = 4\n"
                          << "[structure]\n"
                          << "fit_iterations = 2\ntime_budget_s = 0\n"
                          << "[estimate]\n"
                          << "maneuver_ids = [\"m000[12]_*\"]\n"
                          << "taus_s = [0.5, 3.0]\nmax_iterations = 2\n"
                          << "[validate]\n"
                          << "plotly_js = \"plotly.min.js\"\n";
  return workflow;
}

std::map<std::string, UnitAction> RunSmallWorkflow(const std::string& workflow,
                                                   const RunOptions& options,
                                                   RunSummary* summary) {
  const ProgressSink old = SetProgressSink({});
  RunSummary s;
  try {
    s = RunWorkflow(ReadWorkflow(workflow), options, {});
  } catch (...) {
    SetProgressSink(old);
    throw;
  }
  SetProgressSink(old);
  std::map<std::string, UnitAction> actions;
  for (const UnitOutcome& u : s.units) actions[u.unit] = u.action;
  if (summary) *summary = s;
  return actions;
}

std::map<std::string, std::string> OutputBytes(const std::string& dir) {
  std::map<std::string, std::string> out;
  const fs::path root = fs::path(dir) / "out";
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), root).string();
    // The run's bookkeeping and the model archive (a registry whose index
    // holds registration times) are not artifacts of the run.
    if (rel.rfind(".aeroid-run", 0) == 0 || rel == "run-record.toml" ||
        rel.rfind("aeroid-archive/index", 0) == 0)
      continue;
    out[rel] = ReadFileOrEmpty(e.path().string());
  }
  return out;
}

std::vector<std::string> Temporaries(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (IsTemporaryArtifactName(e.path().filename().string())) out.push_back(e.path().string());
  return out;
}

}  // namespace aeroid::testing
