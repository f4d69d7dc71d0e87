// Truth recovery on the default path, as a new user runs it: an archive of
// `aeroid simulate` (the twin-jet test archive: its sensor positions, biases,
// scale factor and noise, the demo's light turbulence; 8 maneuvers at two
// flight conditions, seed 1, picked before any run), ingest, the kinematic
// stage with KinematicOptions as they default, and the estimate stage with
// EstimateOptions as they default on the truth's terms, all starting at
// zero (no structure stage). The calibration's free instrument parameters
// and every estimate must lie within 3 of their coloured bounds of the
// archive's truth (stages/truth_grading.h). Both do, with the kinematic
// stage's gust states, which are on by default; without them the estimate
// does not (a DISABLED_ test, with the measured misses).
#include <gtest/gtest.h>

#include <fstream>

#include "core/progress.h"
#include "model/aircraft_config.h"
#include "model/model_structure.h"
#include "stages/estimate.h"
#include "stages/kinematic.h"
#include "stages/truth_grading.h"
#include "support/simulated_archive.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

struct DefaultPathRun {
  std::vector<GradedEstimate> calibration, model;
  KinematicSummary kinematic;
  EstimateSummary estimate;
};

// Simulate, ingest, kinematic (without gust states if `no_gusts`, else as
// it defaults), estimate (if `estimate`), grade.
DefaultPathRun RunTwinJet(bool no_gusts, bool estimate) {
  {
    DefaultPathRun r;
    const std::string dir = testing::FreshTemporaryFolder();
    toml::table c = testing::TwinJetSimulateConfig();
    testing::SetConfig(&c, "archive", "maneuvers", toml::value<int64_t>(8));
    const testing::TestArchive a = testing::SimulateTestArchive(c, dir);
    EXPECT_EQ(a.maneuvers.size(), 8u);
    const ProgressSink old = SetProgressSink({});
    KinematicOptions ko;
    ko.inputs = a.maneuvers;
    ko.output = dir + "/calibration.h5";
    ko.num_threads = 2;
    if (no_gusts) ko.gust_states = false;
    r.kinematic = RunKinematic(ko);
    r.calibration = GradeCalibrationAgainstTruth(ko.output, a.truth_dir);
    std::cout << GradingReport("kinematic", r.calibration);
    if (!estimate) {
      SetProgressSink(old);
      return r;
    }
    // The truth's terms, from zero.
    IncrementModel terms = LoadModelStructure(
        testing::SourcePath("workflows/simulate/twinjet_truth_increment.toml"));
    terms.SetParameterValues(std::vector<double>(terms.parameter_count(), 0.0));
    EstimateOptions eo;
    eo.structure = dir + "/structure.toml";
    std::ofstream(eo.structure) << WriteModelStructureToml(terms);
    eo.maneuvers = a.maneuvers;
    eo.calibration = ko.output;
    eo.output = dir + "/model.h5";
    eo.num_threads = 2;
    r.estimate = RunEstimate(
        eo, LoadAircraftConfig(testing::SourcePath("workflows/aircraft/twinjet.toml")));
    SetProgressSink(old);
    r.model = GradeModelAgainstTruth(eo.output, a.truth_dir, eo.calibration);
    std::cout << GradingReport("estimate", r.model);
    return r;
  }
}

// Once per test program each.
const DefaultPathRun& TwinJetDefaultPath(bool estimate) {
  static const DefaultPathRun kinematic_only = RunTwinJet(false, false);
  if (!estimate) return kinematic_only;
  static const DefaultPathRun run = RunTwinJet(false, true);
  return run;
}
const DefaultPathRun& TwinJetWithoutGustStates() {
  static const DefaultPathRun run = RunTwinJet(true, true);
  return run;
}

void ExpectWithinThreeColouredBounds(const std::vector<GradedEstimate>& graded) {
  for (const GradedEstimate& g : graded) {
    EXPECT_GT(g.bound_colored, 0.0) << g.name;
    EXPECT_LE(g.off_by(), 3.0) << g.name << " = " << g.value << " +- " << g.bound()
                               << " (coloured), truth " << g.truth << ": off by " << g.off_by()
                               << " bounds";
  }
}

TEST(DefaultPathRecovery, KinematicStageRecoversTheInstrumentErrorsWithinThreeColouredBounds) {
  const DefaultPathRun& r = TwinJetDefaultPath(false);
  ASSERT_EQ(r.kinematic.maneuvers_used, 8) << r.kinematic.BriefReport();
  EXPECT_GE(r.calibration.size(), 10u);
  ExpectWithinThreeColouredBounds(r.calibration);
}

// The default path: the kinematic stage with its gust states, the estimate
// as it defaults. Measured at this commit: 11 of 11 estimates within 2
// coloured bounds (at e312ff3, without gust states by default and before the
// calibration's uncertainty counted: 2 of 11 within 3, CL.alpha[1] 22 bounds
// off).
TEST(DefaultPathRecovery, EstimateStageRecoversTheIncrementAndKeWithinThreeColouredBounds) {
  const DefaultPathRun& r = TwinJetDefaultPath(true);
  EXPECT_TRUE(r.estimate.converged) << r.estimate.BriefReport();
  EXPECT_GE(r.model.size(), 10u);
  ExpectWithinThreeColouredBounds(r.model);
}

// Disabled: fails. The same archive with the kinematic stage's gust states
// off (the default before this commit). Measured with velocity_tau_s 0.1 and
// the calibration's uncertainty in the bounds: 7 of 11 estimates within 3
// coloured bounds, CL.alpha[0] 0.047 +- 0.0126 for 0 (3.8 bounds), CL.alpha[2]
// 3.4, Cm.alpha[0] 3.5, Cm.alpha[2] 3.4. Without gust states the gusts the
// vanes see are taken for vane errors. Run with --gtest_also_run_disabled_tests.
TEST(WithoutGustStates, DISABLED_EstimateStageRecoversTheIncrementAndKeWithinThreeColouredBounds) {
  const DefaultPathRun& r = TwinJetWithoutGustStates();
  ExpectWithinThreeColouredBounds(r.calibration);
  EXPECT_TRUE(r.estimate.converged) << r.estimate.BriefReport();
  EXPECT_GE(r.model.size(), 10u);
  ExpectWithinThreeColouredBounds(r.model);
}

}  // namespace
}  // namespace aeroid
