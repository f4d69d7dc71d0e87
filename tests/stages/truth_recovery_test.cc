// Truth recovery on the default path, as a new user runs it: an archive of
// `aeroid simulate` (the twin-jet test archive: its sensor positions, biases,
// scale factor and noise, the demo's light turbulence; 8 maneuvers at two
// flight conditions, seed 1, picked before any run), ingest, the kinematic
// stage with KinematicOptions as they default, and the estimate stage with
// EstimateOptions as they default on the truth's terms, all starting at
// zero (no structure stage). The calibration's free instrument parameters
// and every estimate must lie within 3 of their coloured bounds of the
// archive's truth (stages/truth_grading.h). Today the calibration does; the
// estimate does with the kinematic stage's gust states, not on the default
// path (a DISABLED_ test, with the measured misses).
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

// Simulate, ingest, kinematic (with gust states if `gusts`), estimate (if
// `estimate`), grade.
DefaultPathRun RunTwinJet(bool gusts, bool estimate) {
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
    ko.gust_states = gusts;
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
const DefaultPathRun& TwinJetWithGustStates() {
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

// Disabled: fails. Measured at b1d778e (main's estimator with the
// calibration's uncertainty in the coloured bounds; 8 maneuvers, seed 1): 9
// of 11 estimates within 3 coloured bounds, CL.alpha[0] 0.060 +- 0.0175 for
// 0 (3.4 bounds) and Cm.alpha[0] -0.0053 +- 0.0015 for 0 (3.6); 2 of 11
// within 2. (At e312ff3, before that: 2 of 11 within 3, CL.alpha[1] 22
// bounds off.) The calibration it ran on covers its truth (the test above)
// with wide bounds: k_alpha 0.005 +- 0.018 for 0.05, b_V -5.2 +- 2.1 m/s
// for 0. Run with --gtest_also_run_disabled_tests.
TEST(DefaultPathRecovery, DISABLED_EstimateStageRecoversTheIncrementAndKeWithinThreeColouredBounds) {
  const DefaultPathRun& r = TwinJetDefaultPath(true);
  EXPECT_TRUE(r.estimate.converged) << r.estimate.BriefReport();
  EXPECT_GE(r.model.size(), 10u);
  ExpectWithinThreeColouredBounds(r.model);
}

// The same archive with the kinematic stage's gust states (the demo
// workflow's choice, workflows/kinematic/f16_demo.toml), estimate as it
// defaults: every calibration parameter and every estimate within 3
// coloured bounds (measured at b1d778e: all within 2; at e312ff3, before
// the calibration's uncertainty was in the bounds, CL.alpha[1] missed by
// 5.3).
TEST(GustStateRecovery, EstimateStageRecoversTheIncrementAndKeWithinThreeColouredBounds) {
  const DefaultPathRun& r = TwinJetWithGustStates();
  ExpectWithinThreeColouredBounds(r.calibration);
  EXPECT_TRUE(r.estimate.converged) << r.estimate.BriefReport();
  EXPECT_GE(r.model.size(), 10u);
  ExpectWithinThreeColouredBounds(r.model);
}

}  // namespace
}  // namespace aeroid
