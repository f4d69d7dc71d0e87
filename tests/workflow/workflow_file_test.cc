// The workflow file (schemas/workflow.md): paths relative to the file, the
// stage tables read by the stages' own field visitors, and clear errors for
// keys the workflow sets itself, unknown keys and missing pieces.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/error.h"
#include "support/test_support.h"
#include "workflow/workflow.h"

namespace aeroid {
namespace {
namespace fs = std::filesystem;

std::string Write(const std::string& dir, const std::string& text) {
  const std::string path = dir + "/sub/workflow.toml";
  fs::create_directories(dir + "/sub");
  std::ofstream(path) << text;
  return path;
}

// The InputError message ReadWorkflow gives, "" if none.
std::string ErrorOf(const std::string& path) {
  try {
    ReadWorkflow(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* const kIngest =
    "[ingest]\ninputs = [\"raw\"]\nchannel_map = \"map.toml\"\n";

TEST(WorkflowFile, ResolvesPathsAgainstItsOwnFolderAndReadsStageOptions) {
  const std::string dir = testing::ScratchDir();
  const Workflow w =
      ReadWorkflow(Write(dir, std::string("output = \"../out\"\naircraft = \"a.toml\"\n"
                                          "model_structure = \"s.toml\"\n") +
                                  kIngest + "gap_factor = 2.5\n[kinematic]\nmax_iterations = 7\n"
                                  "maneuver_ids = [\"m1*\"]\n[estimate]\ntaus_s = [1.0]\n"));
  const std::string base = fs::path(dir).lexically_normal().string();
  EXPECT_EQ(w.output, base + "/out");
  EXPECT_EQ(w.aircraft, base + "/sub/a.toml");
  EXPECT_EQ(w.ingest.options.inputs, std::vector<std::string>{base + "/sub/raw"});
  EXPECT_EQ(w.ingest.options.channel_map, base + "/sub/map.toml");
  EXPECT_EQ(w.ingest.options.output, base + "/out/maneuvers");
  EXPECT_DOUBLE_EQ(w.ingest.options.gap_factor, 2.5);
  EXPECT_TRUE(w.kinematic.enabled);
  EXPECT_EQ(w.kinematic.options.max_iterations, 7);
  EXPECT_EQ(w.kinematic.maneuver_ids, std::vector<std::string>{"m1*"});
  EXPECT_FALSE(w.structure.enabled);
  EXPECT_TRUE(w.estimate.enabled);
  EXPECT_EQ(w.estimate.options.structure, base + "/sub/s.toml");
  EXPECT_EQ(w.estimate.options.output, base + "/out/model.h5");
  EXPECT_FALSE(w.validate.enabled);
}

TEST(WorkflowFile, RefusesAKeyTheWorkflowSetsNamingTheLine) {
  const std::string dir = testing::ScratchDir();
  const std::string e =
      ErrorOf(Write(dir, std::string("output = \"out\"\n") + kIngest +
                             "[kinematic]\noutput = \"cal.h5\"\n"));
  EXPECT_NE(e.find("workflow.toml:6"), std::string::npos) << e;
  EXPECT_NE(e.find("key 'output' is set by the workflow"), std::string::npos) << e;
}

TEST(WorkflowFile, RejectsUnknownKeysBadValuesAndMissingPieces) {
  const std::string dir = testing::ScratchDir();
  EXPECT_NE(ErrorOf(Write(dir, std::string("output = \"o\"\nspeed = 1\n") + kIngest))
                .find("unknown key 'speed'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Write(dir, std::string("output = \"o\"\n") + kIngest +
                                   "[kinematic]\nmax_iteration = 3\n"))
                .find("unknown key 'max_iteration'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Write(dir, std::string("output = \"o\"\n") + kIngest +
                                   "[kinematic]\nmax_iterations = 0\n"))
                .find("max_iterations"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Write(dir, "output = \"o\"\n")).find("no [ingest] table"), std::string::npos);
  EXPECT_NE(ErrorOf(Write(dir, kIngest)).find("no 'output' folder"), std::string::npos);
  EXPECT_NE(ErrorOf(Write(dir, std::string("output = \"o\"\n") + kIngest + "[estimate]\n"))
                .find("without a model structure"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Write(dir, std::string("output = \"o\"\nmodel_structure = \"s\"\n"
                                           "aircraft = \"a\"\n") +
                                   kIngest + "[validate]\n"))
                .find("[validate] without [estimate]"),
            std::string::npos);
  EXPECT_NE(ErrorOf(dir + "/absent.toml").find("workflow file not found"), std::string::npos);
}

TEST(WorkflowFile, ReadsTheArchiveTableAndRefusesBadArchiveOptionsNamingTheKey) {
  const std::string dir = testing::ScratchDir();
  const std::string head = std::string("output = \"../out\"\naircraft = \"a.toml\"\n"
                                       "model_structure = \"s.toml\"\n") +
                           kIngest + "[estimate]\n";
  const std::string base = fs::path(dir).lexically_normal().string();
  Workflow w = ReadWorkflow(Write(dir, head));
  EXPECT_TRUE(w.archive.enabled);  // by default every version is registered beside the model
  EXPECT_EQ(w.ArchiveFolder(), base + "/out/aeroid-archive");
  w = ReadWorkflow(Write(dir, head + "[archive]\nfolder = \"../models\"\nregister = false\n"
                                     "tags = [\"nightly\", \"flight-release-1\"]\n"));
  EXPECT_EQ(w.ArchiveFolder(), base + "/models");
  EXPECT_FALSE(w.archive.enabled);
  EXPECT_EQ(w.archive.tags, (std::vector<std::string>{"nightly", "flight-release-1"}));

  std::string e = ErrorOf(Write(dir, head + "[archive]\ntags = [\"two words\"]\n"));
  EXPECT_NE(e.find("workflow.toml [archive]"), std::string::npos) << e;
  EXPECT_NE(e.find("tag 'two words' is empty, has blanks"), std::string::npos) << e;
  e = ErrorOf(Write(dir, head + "[archive]\ntags = [\"3fa9c1\"]\n"));  // reads as an id
  EXPECT_NE(e.find("looks like an id"), std::string::npos) << e;
  e = ErrorOf(Write(dir, head + "[archive]\nregister = \"yes\"\n"));
  EXPECT_NE(e.find("workflow.toml:9"), std::string::npos) << e;
  EXPECT_NE(e.find("register"), std::string::npos) << e;
  e = ErrorOf(Write(dir, head + "[archive]\nfolders = \"x\"\n"));
  EXPECT_NE(e.find("unknown key 'folders'"), std::string::npos) << e;
  e = ErrorOf(Write(dir, head + "archive = \"x\"\n"));  // inside [estimate]: not its key
  EXPECT_NE(e.find("unknown key 'archive'"), std::string::npos) << e;
  e = ErrorOf(Write(dir, std::string("output = \"o\"\n") + kIngest + "[archive]\n"));
  EXPECT_NE(e.find("an archive without [estimate]"), std::string::npos) << e;
}

TEST(WorkflowFile, RefusesTheOldSpellingOfAKeyTheWorkflowSetsToo) {
  const std::string dir = testing::ScratchDir();
  for (const char* key : {"maneuvers", "inputs"}) {
    const std::string e = ErrorOf(Write(dir, std::string("output = \"out\"\n") + kIngest +
                                                 "[kinematic]\n" + key + " = [\"m.h5\"]\n"));
    EXPECT_NE(e.find(std::string("key '") + key + "' is set by the workflow"), std::string::npos)
        << e;
  }
}

TEST(WorkflowFile, RecalibrateNeedsTheKinematicAndEstimateTablesAndIsABool) {
  const std::string dir = testing::ScratchDir();
  std::string e = ErrorOf(Write(dir, std::string("output = \"out\"\nrecalibrate = true\n") + kIngest +
                                         "[kinematic]\n"));
  EXPECT_NE(e.find("recalibrate needs a [kinematic] and an [estimate] table"), std::string::npos)
      << e;
  e = ErrorOf(Write(dir, std::string("output = \"out\"\nrecalibrate = \"yes\"\n") + kIngest));
  EXPECT_NE(e.find("recalibrate"), std::string::npos) << e;
  e = ErrorOf(Write(dir, std::string("output = \"out\"\n") + kIngest +
                             "[kinematic]\ndelays_from_model = \"m.h5\"\n"));
  EXPECT_NE(e.find("key 'delays_from_model' is set by the workflow"), std::string::npos) << e;
}

TEST(WorkflowFile, TheDemoWorkflowReads) {
  const Workflow w = ReadWorkflow(testing::SourcePath("workflows/demo.toml"));
  for (int s = 0; s < kNumWorkflowStages; ++s)
    EXPECT_TRUE(w.Enabled(static_cast<WorkflowStage>(s))) << s;
  EXPECT_EQ(w.estimate.maneuver_ids.size(), 2u);
  EXPECT_EQ(w.structure.options.time_budget_s, 0.0);  // no clock: same bytes every run
}

}  // namespace
}  // namespace aeroid
