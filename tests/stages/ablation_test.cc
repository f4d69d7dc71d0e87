// The ablation of the demo archive's error sources (BENCHMARKS.md, "Ablation
// of the demo archive's error sources"; issue 11), one test per step: the
// README demo's `aeroid simulate` config (the F-16, workflows/simulate/
// f16_demo.toml) with error sources switched off, a small archive (the first
// 5 maneuvers of the test block, one flight condition, seed 1, picked before
// any run), then ingest, the demo's kinematic stage and the demo's estimate
// stage with every structure term free (no structure stage), as the
// workflow configs say. Every estimate must lie within 3 of its coloured
// bounds of the truth (truth_grading.h). Skips when the F-16 DAVE-ML of
// ../shared is absent.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/progress.h"
#include "io/options_toml.h"
#include "model/aircraft_config.h"
#include "stages/estimate.h"
#include "stages/kinematic.h"
#include "stages/truth_grading.h"
#include "support/simulated_archive.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

namespace fs = std::filesystem;

enum class Step { kIdeal, kSensorPositions, kAirDataDelays, kInstrumentErrorsCalm, kTurbulence };

// Six maneuvers that fly the demo structure's whole alpha range (its knots
// at -5, 5, 15 and 25 deg): the high-alpha block's doublets, pull and rolls,
// with the longitudinal and lateral sweeps and a steady sideslip.
const std::vector<std::string> kSpanningTypes = {
    "three_axis_doublets", "pull_to_max_nz", "bank_to_bank_roll_rudder",
    "swept_sine_longitudinal", "swept_sine_lateral", "steady_sideslip"};

// The demo's config at an ablation step: each step adds one error source.
// `types` empty: the test block's first maneuvers, in its order.
toml::table ConfigAt(Step step, const std::vector<std::string>& types, int maneuvers) {
  toml::table c = testing::DemoSimulateConfig();
  testing::SetConfig(&c, "archive", "maneuvers", toml::value<int64_t>(maneuvers));
  testing::SetConfig(&c, "archive", "seed", toml::value<int64_t>(1));
  if (!types.empty()) {
    toml::array a;
    for (const std::string& t : types) a.push_back(t);
    testing::SetConfig(&c, "archive", "types", std::move(a));
  }
  if (step < Step::kTurbulence)
    testing::SetConfig(&c, "turbulence", "enabled", toml::value<bool>(false));
  if (step < Step::kInstrumentErrorsCalm) {
    testing::ClearConfig(&c, "bias");
    testing::ClearConfig(&c, "scale_factor");
  }
  if (step < Step::kAirDataDelays)
    testing::SetConfig(&c, "sensors", "air_data_delay", toml::value<double>(0.0));
  if (step < Step::kSensorPositions)
    for (const char* s : {"alpha_vane", "beta_vane", "airspeed_probe", "accelerometer"})
      testing::SetConfig(&c, "sensors", s, toml::array{0.0, 0.0, 0.0});
  return c;
}

template <typename Options>
Options WorkflowOptions(const std::string& relative, const char* section) {
  const std::string path = testing::SourcePath(relative);
  Options o;
  ReadOptionsToml(*ParseTomlFile(path)[section].as_table(), path + " [" + section + "]", &o);
  return o;
}

// Simulate, ingest, kinematic, estimate; the graded estimates.
std::vector<GradedEstimate> RunStep(Step step, const std::vector<std::string>& types = kSpanningTypes,
                                    int maneuvers = 6) {
  const std::string dir = testing::ScratchDir();
  const testing::TestArchive a =
      testing::SimulateTestArchive(ConfigAt(step, types, maneuvers), dir);
  EXPECT_EQ(static_cast<int>(a.maneuvers.size()), maneuvers);
  const ProgressSink old = SetProgressSink({});
  KinematicOptions ko = WorkflowOptions<KinematicOptions>("workflows/kinematic/f16_demo.toml",
                                                          "kinematic");
  ko.inputs = a.maneuvers;
  ko.output = dir + "/calibration.h5";
  ko.num_threads = 2;
  RunKinematic(ko);
  EstimateOptions eo =
      WorkflowOptions<EstimateOptions>("workflows/estimate/f16_demo.toml", "estimate");
  eo.structure = testing::SourcePath(eo.structure);
  eo.maneuvers = a.maneuvers;
  eo.calibration = ko.output;
  eo.output = dir + "/model.h5";
  eo.num_threads = 2;
  const EstimateSummary es =
      RunEstimate(eo, LoadAircraftConfig(testing::SourcePath("workflows/aircraft/f16.toml")));
  SetProgressSink(old);
  EXPECT_TRUE(es.converged) << es.BriefReport();
  const std::vector<GradedEstimate> graded =
      GradeModelAgainstTruth(eo.output, a.truth_dir, eo.calibration);
  std::cout << GradingReport("ablation step", graded);
  return graded;
}

void ExpectTruthWithinThreeColouredBounds(Step step,
                                          const std::vector<std::string>& types = kSpanningTypes,
                                          int maneuvers = 6) {
  const std::vector<GradedEstimate> graded = RunStep(step, types, maneuvers);
  EXPECT_GE(graded.size(), 10u);
  for (const GradedEstimate& g : graded) {
    EXPECT_GT(g.bound_colored, 0.0) << g.name;
    EXPECT_LE(g.off_by(), 3.0) << g.name << " = " << g.value << " +- " << g.bound()
                               << " (coloured), truth " << g.truth;
  }
}

#define AEROID_REQUIRE_DEMO_AIRCRAFT()                                                   \
  if (!testing::DemoAircraftPresent())                                                   \
  GTEST_SKIP() << "shared data absent: the F-16 DAVE-ML model (set AEROID_SHARED to the" \
               << " shared folder to run this test)"

TEST(Ablation, IdealArchiveSensorsAtTheCgNoInstrumentErrorsCalm) {
  AEROID_REQUIRE_DEMO_AIRCRAFT();
  ExpectTruthWithinThreeColouredBounds(Step::kIdeal);
}

// The ideal archive with the test block's first 5 maneuvers (one flight
// condition; none reaches the 25 deg knot). Held at its start, zero, as not
// excited, the knot's error moved its flown neighbours through the cubic
// spline, and their bounds did not count it: at e312ff3 CL.alpha[2],
// CD.alpha[2] and Cm.alpha[2] 4.3, 9.0 and 30.7 bounds off. The estimate
// stage now estimates a knot beyond the flown envelope of a spline whose
// other knots the data excite, and marks it.
TEST(Ablation, AnUnflownKnotHeldAtZeroDoesNotBiasItsFlownNeighbours) {
  AEROID_REQUIRE_DEMO_AIRCRAFT();
  ExpectTruthWithinThreeColouredBounds(Step::kIdeal, {}, 5);
}

TEST(Ablation, PlusTheSensorPositions) {
  AEROID_REQUIRE_DEMO_AIRCRAFT();
  ExpectTruthWithinThreeColouredBounds(Step::kSensorPositions);
}

TEST(Ablation, PlusTheAirDataDelays) {
  AEROID_REQUIRE_DEMO_AIRCRAFT();
  ExpectTruthWithinThreeColouredBounds(Step::kAirDataDelays);
}

TEST(Ablation, PlusAllInstrumentErrorsCalm) {
  AEROID_REQUIRE_DEMO_AIRCRAFT();
  ExpectTruthWithinThreeColouredBounds(Step::kInstrumentErrorsCalm);
}

TEST(Ablation, PlusTheDemosLightTurbulence) {
  AEROID_REQUIRE_DEMO_AIRCRAFT();
  ExpectTruthWithinThreeColouredBounds(Step::kTurbulence);
}

}  // namespace
}  // namespace aeroid
