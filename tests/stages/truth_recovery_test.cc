// Truth recovery on the default path, as a new user runs it: an archive of
// `aeroid simulate` (the twin-jet test archive: its sensor positions, biases,
// scale factor and noise, the demo's light turbulence; 8 maneuvers at two
// flight conditions, seed 1, picked before any run), ingest, the kinematic
// stage with KinematicOptions as they default, and the estimate stage with
// EstimateOptions as they default on the truth's terms, all starting at
// zero (no structure stage). The calibration's free instrument parameters
// and every estimate must lie within 3 of their coloured bounds of the
// archive's truth (stages/truth_grading.h). Today the calibration does, the
// estimate does not (its tests are DISABLED_, with the measured misses).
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

// Disabled: fails. Measured at e312ff3's estimator (8 maneuvers, seed 1):
// 2 of 11 estimates within 3 coloured bounds; CL.alpha[1] 0.0013 +- 0.0017
// for 0.04 (22 bounds), Cn_stab.beta -0.0182 +- 0.00028 for -0.015 (11),
// CL.alpha[0] 9.4, CL.alpha[2] 8.5, Cm.alpha[0..2] 7.6, 8.3, 8.2, Cm.q
// -5.80 +- 0.26 for -4 (7.0), CD.zero 4.1; K_e 0.74 +- 0.07 for 0.95 (2.9).
// The calibration it ran on covers its truth (the test above) but with wide
// bounds: k_alpha 0.005 +- 0.018 for 0.05, b_V -5.2 +- 2.1 m/s for 0; the
// estimate's bounds do not count the calibration's errors. Run with
// --gtest_also_run_disabled_tests.
TEST(DefaultPathRecovery, DISABLED_EstimateStageRecoversTheIncrementAndKeWithinThreeColouredBounds) {
  const DefaultPathRun& r = TwinJetDefaultPath(true);
  EXPECT_TRUE(r.estimate.converged) << r.estimate.BriefReport();
  EXPECT_GE(r.model.size(), 10u);
  ExpectWithinThreeColouredBounds(r.model);
}

// The same archive with the kinematic stage's gust states (the demo
// workflow's choice, workflows/kinematic/f16_demo.toml), estimate as it
// defaults. Disabled: fails. Measured at e312ff3's estimator: every
// calibration parameter within 1.4 coloured bounds (k_alpha 0.0436 +-
// 0.0076), 10 of 11 estimates within 3, but CL.alpha[1] 0.0445 +- 0.00085
// for 0.04 (5.3 bounds). Run with --gtest_also_run_disabled_tests.
TEST(GustStateRecovery, DISABLED_EstimateStageRecoversTheIncrementAndKeWithinThreeColouredBounds) {
  const DefaultPathRun& r = TwinJetWithGustStates();
  ExpectWithinThreeColouredBounds(r.calibration);
  EXPECT_TRUE(r.estimate.converged) << r.estimate.BriefReport();
  EXPECT_GE(r.model.size(), 10u);
  ExpectWithinThreeColouredBounds(r.model);
}

}  // namespace
}  // namespace aeroid
