// `aeroid run` on a small demo workflow (workflow_test_support.h): a second
// run does no work and leaves the bytes alone; a changed raw file reruns
// exactly its maneuver's ingest and what depends on it; a changed baseline
// DAVE-ML file reruns structure, estimate and validate, not ingest or the
// kinematic stage; --dry-run, --force and --only do what they say; a unit
// killed before it finished reruns and stale temporaries go; the artifacts of
// a raw file that left the archive, and outputs a unit no longer writes, go.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "archive/model_archive.h"
#include "estimation/calibration.h"
#include "estimation/model_artifact.h"
#include "io/artifact.h"
#include "core/sha256.h"
#include "support/test_support.h"
#include "workflow/workflow_test_support.h"

namespace aeroid {
namespace {
namespace fs = std::filesystem;
using testing::RunSmallWorkflow;

class AeroidRun : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    if (!testing::SmallWorkflowAvailable(&why)) GTEST_SKIP() << why;
    dir_ = testing::ScratchDir();
    workflow_ = testing::MakeSmallWorkflow(dir_);
  }
  // The units that ran, by name.
  std::vector<std::string> Ran(const std::map<std::string, UnitAction>& actions) const {
    std::vector<std::string> ran;
    for (const auto& [unit, action] : actions)
      if (action == UnitAction::kRan) ran.push_back(unit);
    return ran;
  }
  std::string dir_, workflow_;
};

const char* const kM1 = "ingest/m0001_bank_to_bank_roll";
const char* const kM2 = "ingest/m0002_swept_sine_longitudinal";
const char* const kM3 = "ingest/m0003_swept_sine_lateral";
const char* const kV1 = "validate/m0001_bank_to_bank_roll";
const char* const kV2 = "validate/m0002_swept_sine_longitudinal";
const char* const kV3 = "validate/m0003_swept_sine_lateral";

TEST_F(AeroidRun, ASecondRunDoesNoWorkAndLeavesTheBytesAlone) {
  RunSummary first;
  const auto actions = RunSmallWorkflow(workflow_, {}, &first);
  ASSERT_EQ(first.termination, RunTermination::kDone) << first.BriefReport();
  // 3 ingest units, kinematic, structure, estimate, 3 validation parts, validate
  EXPECT_EQ(actions.size(), 10u);
  EXPECT_EQ(first.Count(UnitAction::kRan), 10) << first.BriefReport();
  const auto bytes = testing::OutputBytes(dir_);
  for (const char* f : {"calibration.h5", "structure.h5", "model.h5", "validation.h5",
                        "maneuvers/m0002_swept_sine_longitudinal.h5", "report/index.html",
                        "validation-parts/m0003_swept_sine_lateral.h5"})
    EXPECT_TRUE(bytes.count(f)) << f;

  RunSummary second;
  RunOptions two_threads;
  two_threads.num_threads = 2;  // thread count does not make anything stale
  RunSmallWorkflow(workflow_, two_threads, &second);
  EXPECT_EQ(second.Count(UnitAction::kUpToDate), 10) << second.BriefReport();
  EXPECT_EQ(second.Count(UnitAction::kRan), 0);
  EXPECT_EQ(second.ExitCode(), 0);
  EXPECT_TRUE(testing::OutputBytes(dir_) == bytes) << "a run that did no work changed bytes";
  EXPECT_TRUE(fs::exists(dir_ + "/out/run-record.toml"));
}

TEST_F(AeroidRun, AChangedRawFileRerunsItsIngestAndEverythingDownstream) {
  RunSmallWorkflow(workflow_);
  const auto before = testing::OutputBytes(dir_);
  {  // a sensor value changed in the last sample of the second maneuver
    const std::string raw = dir_ + "/archive/raw/m0002_swept_sine_longitudinal.csv";
    std::string text = testing::ReadFileOrEmpty(raw);
    const size_t last = text.find_last_of("0123456789");
    ASSERT_NE(last, std::string::npos);
    text[last] = text[last] == '1' ? '2' : '1';
    std::ofstream(raw, std::ios::trunc) << text;
  }
  const auto actions = RunSmallWorkflow(workflow_);
  // The model changed, so every maneuver's validation part is made again.
  EXPECT_EQ(Ran(actions), (std::vector<std::string>{"estimate", kM2, "kinematic", "structure",
                                                    "validate", kV1, kV2, kV3}));
  EXPECT_EQ(actions.at(kM1), UnitAction::kUpToDate);
  EXPECT_EQ(actions.at(kM3), UnitAction::kUpToDate);
  const auto after = testing::OutputBytes(dir_);
  EXPECT_TRUE(after.at("maneuvers/m0001_bank_to_bank_roll.h5") ==
              before.at("maneuvers/m0001_bank_to_bank_roll.h5"));
  EXPECT_FALSE(after.at("maneuvers/m0002_swept_sine_longitudinal.h5") ==
               before.at("maneuvers/m0002_swept_sine_longitudinal.h5"));
}

TEST_F(AeroidRun, AChangedBaselineDaveMlRerunsStructureEstimateAndValidateNotIngest) {
  RunSmallWorkflow(workflow_);
  // A comment appended to the aerodynamic model: its content hash changes.
  std::ofstream(dir_ + "/aircraft/F16_aero.dml", std::ios::app) << "<!-- edited -->\n";
  const auto actions = RunSmallWorkflow(workflow_);
  EXPECT_EQ(Ran(actions),
            (std::vector<std::string>{"estimate", "structure", "validate", kV1, kV2, kV3}));
  for (const char* u : {kM1, kM2, kM3, "kinematic"})
    EXPECT_EQ(actions.at(u), UnitAction::kUpToDate) << u;
}

TEST_F(AeroidRun, DryRunSaysWhatWouldRunAndWhyAndWritesNothing) {
  RunOptions dry;
  dry.dry_run = true;
  RunSummary s;
  auto actions = RunSmallWorkflow(workflow_, dry, &s);
  EXPECT_EQ(actions.at(kM1), UnitAction::kWouldRun);
  EXPECT_EQ(s.units.front().reason, "never completed");
  EXPECT_FALSE(fs::exists(dir_ + "/out"));

  RunSmallWorkflow(workflow_);
  dry.force = {"structure"};  // and every stage after it
  actions = RunSmallWorkflow(workflow_, dry, &s);
  EXPECT_EQ(actions.at("kinematic"), UnitAction::kUpToDate);
  for (const char* u : {"structure", "estimate", "validate", kV1, kV2, kV3})
    EXPECT_EQ(actions.at(u), UnitAction::kWouldRun) << u;

  // An estimate that never finished: whether validation reruns depends on
  // the bytes the estimate will write.
  fs::remove(dir_ + "/out/.aeroid-run/estimate.toml");
  dry.force.clear();
  actions = RunSmallWorkflow(workflow_, dry, &s);
  EXPECT_EQ(actions.at("structure"), UnitAction::kUpToDate);
  EXPECT_EQ(actions.at("estimate"), UnitAction::kWouldRun);
  EXPECT_EQ(actions.at("validate"), UnitAction::kMayRun);
  EXPECT_EQ(actions.at(kV2), UnitAction::kMayRun);
  EXPECT_FALSE(fs::exists(dir_ + "/out/.aeroid-run/estimate.toml"));
}

TEST_F(AeroidRun, ForceRerunsTheStageAndEveryStageAfterItAndOnlyRunsOne) {
  RunSmallWorkflow(workflow_);
  const auto bytes = testing::OutputBytes(dir_);
  RunOptions force;
  force.force = {"structure"};
  EXPECT_EQ(Ran(RunSmallWorkflow(workflow_, force)),
            (std::vector<std::string>{"estimate", "structure", "validate", kV1, kV2, kV3}));
  EXPECT_TRUE(testing::OutputBytes(dir_) == bytes) << "a forced rerun gave other bytes";

  RunOptions only;
  only.only = "kinematic";
  only.force = {"kinematic"};
  EXPECT_EQ(Ran(RunSmallWorkflow(workflow_, only)), (std::vector<std::string>{"kinematic"}));
  only.force.clear();
  only.only = "ingest";
  only.maneuvers = {"m0003_swept_sine_lateral"};
  const auto actions = RunSmallWorkflow(workflow_, only);
  EXPECT_EQ(actions.size(), 1u);
  EXPECT_EQ(actions.at(kM3), UnitAction::kUpToDate);
}

TEST_F(AeroidRun, AUnitKilledBeforeItFinishedRerunsAndStaleTemporariesGo) {
  RunSmallWorkflow(workflow_);
  const auto bytes = testing::OutputBytes(dir_);
  // What a kill -9 leaves: no completion record for the unit that was
  // running, a half-written temporary of a process that is gone.
  fs::remove(dir_ + "/out/.aeroid-run/kinematic.toml");
  const std::string temp = dir_ + "/out/.calibration.h5.tmp.999999999.1";
  std::ofstream(temp) << "half an artifact";
  fs::last_write_time(temp, fs::file_time_type::clock::now() - std::chrono::seconds(5));
  RunSummary s;
  const auto actions = RunSmallWorkflow(workflow_, {}, &s);
  // The kinematic unit reruns and writes the same bytes, so what depends on
  // it is up to date by content.
  EXPECT_EQ(Ran(actions), (std::vector<std::string>{"kinematic"}));
  EXPECT_EQ(s.stale_temporaries_removed, 1);
  EXPECT_TRUE(testing::Temporaries(dir_).empty());
  EXPECT_TRUE(testing::OutputBytes(dir_) == bytes);
}

TEST_F(AeroidRun, AChangedOptionRerunsItsStageAndNamesTheOption) {
  RunSmallWorkflow(workflow_);
  std::ofstream(workflow_, std::ios::app) << "whiteness_lags = 10\n";  // into [validate]
  RunSummary s;
  const auto actions = RunSmallWorkflow(workflow_, {}, &s);
  EXPECT_EQ(Ran(actions), (std::vector<std::string>{"validate"}));
  EXPECT_EQ(s.units.back().reason, "option 'whiteness_lags' changed (20 -> 10)");
}

TEST_F(AeroidRun, ABadRawFileFailsAloneAndEveryRunSaysSo) {
  std::ofstream(dir_ + "/archive/raw/m0003_swept_sine_lateral.csv", std::ios::trunc)
      << "not,a,flight\nrecord\n";
  RunSummary s;
  auto actions = RunSmallWorkflow(workflow_, {}, &s);
  EXPECT_EQ(actions.at(kM3), UnitAction::kFailed);
  for (const char* u : {kM1, kM2, "kinematic", "structure", "estimate", "validate", kV1, kV2})
    EXPECT_EQ(actions.at(u), UnitAction::kRan) << u;
  EXPECT_EQ(actions.at(kV3), UnitAction::kRan);  // with nothing to validate
  EXPECT_FALSE(fs::exists(dir_ + "/out/validation-parts/m0003_swept_sine_lateral.h5"));
  EXPECT_EQ(s.termination, RunTermination::kSomeInputsFailed);
  EXPECT_EQ(s.ExitCode(), 1);
  EXPECT_NE(s.BriefReport().find("m0003_swept_sine_lateral.csv"), std::string::npos)
      << s.BriefReport();
  // The next run tries the bad file again, and nothing else.
  actions = RunSmallWorkflow(workflow_, {}, &s);
  EXPECT_EQ(Ran(actions), std::vector<std::string>{});
  EXPECT_EQ(actions.at(kM3), UnitAction::kFailed);
  EXPECT_EQ(s.ExitCode(), 1);
}

TEST_F(AeroidRun, ARawFileThatLeftTheArchiveHasItsArtifactsRemovedAndTheSummarySaysSo) {
  RunSmallWorkflow(workflow_);
  const std::string maneuver = dir_ + "/out/maneuvers/m0003_swept_sine_lateral.h5";
  const std::string part = dir_ + "/out/validation-parts/m0003_swept_sine_lateral.h5";
  ASSERT_TRUE(fs::exists(maneuver) && fs::exists(part));
  fs::remove(dir_ + "/archive/raw/m0003_swept_sine_lateral.csv");

  RunOptions dry;
  dry.dry_run = true;
  RunSummary s;
  RunSmallWorkflow(workflow_, dry, &s);
  EXPECT_EQ(s.removed_raw_files, std::vector<std::string>{"m0003_swept_sine_lateral"});
  EXPECT_EQ(s.removed_files, 2);
  EXPECT_NE(s.BriefReport().find("would remove 2 file(s) of 1 raw file(s) no longer in the "
                                 "ingest inputs: m0003_swept_sine_lateral"),
            std::string::npos)
      << s.BriefReport();
  EXPECT_TRUE(fs::exists(maneuver) && fs::exists(part)) << "a dry run removed files";

  const auto actions = RunSmallWorkflow(workflow_, {}, &s);
  EXPECT_FALSE(fs::exists(maneuver));
  EXPECT_FALSE(fs::exists(part));
  EXPECT_FALSE(fs::exists(dir_ + "/out/.aeroid-run/" + std::string(kM3) + ".toml"));
  EXPECT_FALSE(actions.count(kM3));
  EXPECT_NE(s.BriefReport().find("removed 2 file(s) of 1 raw file(s)"), std::string::npos)
      << s.BriefReport();
  // The stages that took it run again without it.
  for (const char* u : {"kinematic", "structure", "validate"})
    EXPECT_EQ(actions.at(u), UnitAction::kRan) << u;
  EXPECT_EQ(testing::OutputBytes(dir_).count("maneuvers/m0003_swept_sine_lateral.h5"), 0u);

  RunSmallWorkflow(workflow_, {}, &s);
  EXPECT_TRUE(s.removed_raw_files.empty());
  EXPECT_EQ(s.Count(UnitAction::kRan), 0) << s.BriefReport();
}

TEST_F(AeroidRun, AnOutputAUnitNoLongerWritesIsRemovedWhenItRunsAgain) {
  RunSmallWorkflow(workflow_);
  const std::string part = dir_ + "/out/validation-parts/m0003_swept_sine_lateral.h5";
  ASSERT_TRUE(fs::exists(part));
  // Validate the first two maneuvers only: the third's part goes.
  std::ofstream(workflow_, std::ios::app) << "maneuver_ids = [\"m000[12]_*\"]\n";  // [validate]
  RunSummary s;
  const auto actions = RunSmallWorkflow(workflow_, {}, &s);
  EXPECT_EQ(actions.at(kV3), UnitAction::kRan);
  EXPECT_FALSE(fs::exists(part));
  EXPECT_EQ(actions.at(kV1), UnitAction::kUpToDate);
}

TEST_F(AeroidRun, RegistersTheModelInTheWorkflowsArchiveWithItsTagsAndMetrics) {
  std::ofstream(workflow_, std::ios::app)
      << "[archive]\nfolder = \"models\"\ntags = [\"nightly\"]\n";
  RunSummary s;
  RunSmallWorkflow(workflow_, {}, &s);
  ASSERT_EQ(s.termination, RunTermination::kDone) << s.BriefReport();
  EXPECT_FALSE(fs::exists(dir_ + "/out/aeroid-archive"));
  ModelArchive archive = ModelArchive::Open(dir_ + "/models", false);
  const std::vector<ModelVersion> versions = archive.List({"", "nightly"});
  ASSERT_EQ(versions.size(), 1u);
  EXPECT_EQ(versions[0].id, Sha256OfFile(dir_ + "/out/model.h5"));
  EXPECT_FALSE(versions[0].metrics.empty()) << "the validation's metrics were not attached";
  EXPECT_NE(s.BriefReport().find("archive: registered " + versions[0].id.substr(0, 12)),
            std::string::npos)
      << s.BriefReport();
  EXPECT_NE(s.BriefReport().find("aeroid models list --archive " + dir_ + "/models"),
            std::string::npos)
      << s.BriefReport();
  // A second run registers nothing new and says the version is there.
  RunSmallWorkflow(workflow_, {}, &s);
  EXPECT_EQ(s.Count(UnitAction::kRan), 0);
  EXPECT_NE(s.BriefReport().find("already archived"), std::string::npos) << s.BriefReport();
  EXPECT_EQ(archive.List().size(), 1u);

  // register = false: nothing is registered, and the summary has no archive line.
  fs::remove_all(dir_ + "/models");
  std::ofstream(workflow_, std::ios::app) << "register = false\n";
  RunSmallWorkflow(workflow_, {}, &s);
  EXPECT_FALSE(fs::exists(dir_ + "/models"));
  EXPECT_TRUE(s.archive.empty()) << s.archive;
}

// recalibrate = true: the kinematic stage again with the first model's
// air-data delays held, then the structure and the estimate again; the first pass's artifacts
// keep their own names, the final ones the usual, and only the final model
// is registered.
TEST_F(AeroidRun, RecalibrateRunsTheKinematicStageAgainWithTheFirstModelsDelaysThenTheEstimate) {
  const std::string text = testing::ReadFileOrEmpty(workflow_);
  std::ofstream(workflow_) << "recalibrate = true\n"
                           << text << "[archive]\nfolder = \"models\"\n";
  RunSummary s;
  const auto actions = RunSmallWorkflow(workflow_, {}, &s);
  ASSERT_EQ(s.termination, RunTermination::kDone) << s.BriefReport();
  // 3 ingest units, kinematic, structure, estimate, recalibrate, restructure, reestimate, 3
  // parts, validate
  EXPECT_EQ(actions.size(), 13u);
  EXPECT_EQ(s.Count(UnitAction::kRan), 13) << s.BriefReport();
  for (const char* f : {"calibration_first.h5", "structure_first.h5", "model_first.h5",
                        "calibration.h5", "structure.h5", "model.h5"})
    EXPECT_TRUE(fs::exists(dir_ + "/out/" + f)) << f;
  const Calibration cal = ReadCalibrationArtifact(dir_ + "/out/calibration.h5");
  EXPECT_EQ(cal.delays_model, dir_ + "/out/model_first.h5");
  EXPECT_EQ(cal.from_model[FindKinematicGlobal("tau_alpha")], 1);
  // The final model was fitted on the second calibration and structure.
  for (const char* f : {"calibration.h5", "structure.h5"}) {
    bool on_final = false;
    for (const InputRecord& in : ArtifactReader(dir_ + "/out/model.h5", kModelSchema,
                                                kModelSchemaVersion)
                                     .ReadProvenance()
                                     .inputs)
      on_final |= in.path == dir_ + "/out/" + f && in.sha256 == Sha256OfFile(dir_ + "/out/" + f);
    EXPECT_TRUE(on_final) << f;
  }
  ModelArchive archive = ModelArchive::Open(dir_ + "/models", false);
  ASSERT_EQ(archive.List().size(), 1u);
  EXPECT_EQ(archive.List()[0].id, Sha256OfFile(dir_ + "/out/model.h5"));

  // The second calibration started from the first (start_calibration, no
  // noise cycles: its noise levels are the first's), which its provenance
  // hashes.
  const std::string first = dir_ + "/out/calibration_first.h5";
  const Calibration first_cal = ReadCalibrationArtifact(first);
  EXPECT_EQ(cal.output_noise, first_cal.output_noise);
  const Provenance prov =
      ArtifactReader(dir_ + "/out/calibration.h5", kCalibrationSchema, kCalibrationSchemaVersion)
          .ReadProvenance();
  bool hashed = false;
  for (const InputRecord& in : prov.inputs)
    hashed |= in.path == first && in.sha256 == Sha256OfFile(first) && in.role == "calibration";
  EXPECT_TRUE(hashed);

  RunSmallWorkflow(workflow_, {}, &s);
  EXPECT_EQ(s.Count(UnitAction::kRan), 0) << s.BriefReport();
  // --force recalibrate reruns it and everything after it.
  RunOptions force;
  force.force = {"recalibrate"};
  EXPECT_EQ(Ran(RunSmallWorkflow(workflow_, force, &s)),
            (std::vector<std::string>{"recalibrate", "reestimate", "restructure", "validate", kV1,
                                      kV2, kV3}));
  // Another first calibration (here: a value edited in place) makes the
  // second stale, naming it.
  {
    Calibration edited = first_cal;
    edited.value[FindKinematicGlobal("b_ax")] += 0.01;
    WriteCalibrationArtifact(
        first, edited,
        ArtifactReader(first, kCalibrationSchema, kCalibrationSchemaVersion).ReadProvenance());
  }
  RunOptions dry;
  dry.dry_run = true;
  dry.only = "recalibrate";
  const auto would = RunSmallWorkflow(workflow_, dry, &s);
  EXPECT_EQ(would.at("recalibrate"), UnitAction::kWouldRun) << s.BriefReport();
  for (const UnitOutcome& u : s.units) {
    if (u.unit != "recalibrate") continue;
    EXPECT_NE(u.reason.find("calibration_first.h5"), std::string::npos) << u.reason;
  }
}

}  // namespace
}  // namespace aeroid
