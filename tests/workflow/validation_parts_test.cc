// The validation per maneuver in `aeroid run`: one part per maneuver
// (validate/<file stem>), the combined validation assembled from the parts.
// A changed maneuver that only the validation uses reruns its ingest, its
// part and the assembly, nothing else, and the bytes are those of a run
// from scratch at another thread count; the assembly is the one-shot
// aeroid-validate byte for byte; a part that does not belong is refused.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/progress.h"
#include "estimation/aero_problem.h"
#include "estimation/kinematic_model.h"
#include "io/artifact.h"
#include "io/schema_check.h"
#include "model/aircraft_config.h"
#include "stages/calibrated_maneuvers.h"
#include "stages/validate.h"
#include "support/test_support.h"
#include "workflow/workflow_test_support.h"

namespace aeroid {
namespace {
namespace fs = std::filesystem;
using testing::RunSmallWorkflow;

const char* const kM1 = "m0001_bank_to_bank_roll";
const char* const kM2 = "m0002_swept_sine_longitudinal";
const char* const kM3 = "m0003_swept_sine_lateral";

class ValidationParts : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    if (!testing::SmallWorkflowAvailable(&why)) GTEST_SKIP() << why;
    dir_ = testing::ScratchDir();
    workflow_ = testing::MakeSmallWorkflow(dir_);
  }
  std::vector<std::string> Ran(const std::map<std::string, UnitAction>& actions) const {
    std::vector<std::string> ran;
    for (const auto& [unit, action] : actions)
      if (action == UnitAction::kRan) ran.push_back(unit);
    return ran;
  }
  std::string Out(const std::string& rel) const { return dir_ + "/out/" + rel; }
  // The options the workflow's validate unit assembles with.
  ValidateOptions AssemblyOptions() const {
    ValidateOptions o;
    for (const char* m : {kM1, kM2, kM3}) o.maneuvers.push_back(Out("maneuvers/") + m + ".h5");
    o.calibration = Out("calibration.h5");
    o.model = Out("model.h5");
    o.structure = Out("structure.h5");
    o.output = Out("validation.h5");
    o.report = Out("report");
    o.plotly_js = dir_ + "/plotly.min.js";
    return o;
  }
  std::string dir_, workflow_;
};

TEST_F(ValidationParts, AChangedManeuverOnlyTheValidationUsesRerunsItsIngestPartAndTheAssembly) {
  // The calibration, structure and model from the first two maneuvers: the
  // third is validation only.
  std::string text = testing::ReadFileOrEmpty(workflow_);
  for (const char* table : {"[kinematic]\n", "[structure]\n"})
    text.replace(text.find(table), std::string(table).size(),
                 std::string(table) + "maneuver_ids = [\"m000[12]_*\"]\n");
  std::ofstream(workflow_, std::ios::trunc) << text;
  RunSummary s;
  RunSmallWorkflow(workflow_, {}, &s);
  ASSERT_EQ(s.termination, RunTermination::kDone) << s.BriefReport();
  const auto before = testing::OutputBytes(dir_);

  const std::string raw = dir_ + "/archive/raw/" + kM3 + ".csv";
  std::string csv = testing::ReadFileOrEmpty(raw);
  const size_t last = csv.find_last_of("0123456789");
  ASSERT_NE(last, std::string::npos);
  csv[last] = csv[last] == '1' ? '2' : '1';
  std::ofstream(raw, std::ios::trunc) << csv;
  const auto actions = RunSmallWorkflow(workflow_, {}, &s);
  EXPECT_EQ(Ran(actions), (std::vector<std::string>{std::string("ingest/") + kM3, "validate",
                                                    std::string("validate/") + kM3}))
      << s.BriefReport();
  const auto after = testing::OutputBytes(dir_);
  for (const std::string& f : std::vector<std::string>{
           "calibration.h5", "structure.h5", "model.h5",
           std::string("validation-parts/") + kM1 + ".h5",
           std::string("validation-parts/") + kM2 + ".h5"})
    EXPECT_TRUE(after.at(f) == before.at(f)) << f << " changed";
  for (const std::string& f : std::vector<std::string>{
           std::string("validation-parts/") + kM3 + ".h5", "validation.h5"})
    EXPECT_FALSE(after.at(f) == before.at(f)) << f << " did not change";

  // From scratch on one thread: the same bytes as the incremental run.
  fs::remove_all(dir_ + "/out");
  RunOptions one;
  one.num_threads = 1;
  RunSmallWorkflow(workflow_, one, &s);
  ASSERT_EQ(s.termination, RunTermination::kDone) << s.BriefReport();
  const auto scratch = testing::OutputBytes(dir_);
  ASSERT_EQ(scratch.size(), after.size());
  for (const auto& [name, bytes] : after) {
    ASSERT_TRUE(scratch.count(name)) << name;
    EXPECT_TRUE(scratch.at(name) == bytes) << name << " differs from a run from scratch";
  }
}

TEST_F(ValidationParts, TheAssembledValidationIsTheOneShotStageByteForByte) {
  RunSummary s;
  RunSmallWorkflow(workflow_, {}, &s);
  ASSERT_EQ(s.termination, RunTermination::kDone) << s.BriefReport();
  const std::string assembled = testing::ReadFileOrEmpty(Out("validation.h5"));
  const std::string page = testing::ReadFileOrEmpty(Out("report/index.html"));
  ASSERT_FALSE(assembled.empty());
  fs::remove(Out("validation.h5"));
  fs::remove_all(Out("report"));

  ValidateOptions o = AssemblyOptions();
  o.num_threads = 1;
  const Aircraft aircraft = LoadAircraftConfig(dir_ + "/aircraft/f16.toml");
  const ProgressSink old = SetProgressSink({});
  const ValidateSummary one_shot = RunValidate(o, aircraft);
  SetProgressSink(old);
  EXPECT_TRUE(testing::ReadFileOrEmpty(Out("validation.h5")) == assembled)
      << "aeroid-validate in one go wrote other bytes than the assembly of the parts";
  EXPECT_TRUE(testing::ReadFileOrEmpty(Out("report/index.html")) == page);
  for (const char* m : {kM1, kM2, kM3}) {  // each part against its machine-checkable layout
    const auto problems =
        CheckArtifactAgainstSchema(Out("validation-parts/") + m + ".h5",
                                   testing::SourcePath("schemas/validation_part.schema.toml"));
    std::string all;
    for (const std::string& p : problems) all += p + "\n";
    EXPECT_TRUE(problems.empty()) << m << ":\n" << all;
  }

  // The weights pooled from the parts are the estimation's, from the maneuvers.
  const CalibratedManeuvers in = LoadCalibratedManeuvers(o.maneuvers, o.calibration);
  std::map<std::string, double> given;
  for (int j = 0; j < kKinOutputs; ++j)
    if (in.calibration->output_noise[j] > 0.0)
      given[kKinOutputChannels[j]] = in.calibration->output_noise[j];
  AeroProblemConfig config;
  config.outputs = one_shot.channels;
  const auto expected = ChannelWeights(in.maneuvers, config, given);
  ArtifactReader r(Out("validation.h5"), "aeroid.validation", 1);
  for (size_t c = 0; c < one_shot.channels.size(); ++c)
    EXPECT_EQ(r.ReadDoubleAttribute("/channels/weights", one_shot.channels[c]),
              expected.at(one_shot.channels[c]))
        << one_shot.channels[c];
}

TEST_F(ValidationParts, APartThatDoesNotBelongIsRefusedSayingWhatToDo) {
  RunSmallWorkflow(workflow_);
  const Aircraft aircraft = LoadAircraftConfig(dir_ + "/aircraft/f16.toml");
  ValidateOptions o = AssemblyOptions();
  o.output = dir_ + "/other.h5";
  o.report = "";
  std::vector<std::string> parts;
  for (const char* m : {kM1, kM2, kM3}) parts.push_back(Out("validation-parts/") + m + ".h5");
  const ProgressSink old = SetProgressSink({});
  EXPECT_NO_THROW(RunValidateFromParts(o, aircraft, parts));
  std::swap(parts[0], parts[1]);
  try {
    RunValidateFromParts(o, aircraft, parts);
    ADD_FAILURE() << "parts in the wrong order were taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is the part of"), std::string::npos) << e.what();
  }
  std::swap(parts[0], parts[1]);
  o.calibration = "";  // the parts were made with the calibration
  try {
    RunValidateFromParts(o, aircraft, parts);
    ADD_FAILURE() << "parts of another calibration were taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("another model, calibration"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("Make the part again"), std::string::npos) << e.what();
  }
  SetProgressSink(old);
  EXPECT_TRUE(testing::Temporaries(dir_).empty());  // the refused assemblies left nothing
}

TEST_F(ValidationParts, OnlyValidateWithAManeuverRunsThatPartAlone) {
  RunSmallWorkflow(workflow_);
  fs::remove(Out(".aeroid-run/validate/") + kM2 + ".toml");  // as if killed
  RunOptions only;
  only.only = "validate";
  only.maneuvers = {kM2};
  RunSummary s;
  const auto actions = RunSmallWorkflow(workflow_, only, &s);
  EXPECT_EQ(actions.size(), 1u) << s.BriefReport();
  EXPECT_EQ(actions.at(std::string("validate/") + kM2), UnitAction::kRan);
  // The assembly finds its inputs as they were: nothing else to do.
  only.maneuvers.clear();
  EXPECT_EQ(Ran(RunSmallWorkflow(workflow_, only, &s)), std::vector<std::string>{})
      << s.BriefReport();
}

}  // namespace
}  // namespace aeroid
