// The second calibration of a turbulent archive: the kinematic stage holds
// the air-data delays a model artifact of the estimate stage used
// (KinematicOptions::delays_from_model), with the model's bounds, instead of
// taking the air data for late itself; and a bad model is refused before
// any work, naming the file.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>

#include "core/error.h"
#include "core/progress.h"
#include "estimation/calibration.h"
#include "estimation/model_artifact.h"
#include "io/artifact.h"
#include "stages/estimate.h"
#include "stages/kinematic.h"
#include "stages/model_delays.h"
#include "stages/truth_grading.h"
#include "support/simulated_archive.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

// A model artifact as the estimate stage writes one after a turbulent
// calibration: alpha and beta delays estimated, airspeed held at 0.01 s.
std::string WriteDelayModel(const std::string& dir) {
  ModelArtifact a;
  a.aircraft_name = "twin-jet";
  a.structure_toml = "";
  a.estimate_names = {"delay.alpha", "delay.beta"};
  a.estimate_values = Eigen::Vector2d(0.0412, 0.0387);
  a.crlb_white = Eigen::Vector2d(0.001, 0.0008);
  a.crlb_colored = Eigen::Vector2d(0.0031, 0.0019);
  EstimateOptions eo;
  eo.instrument_delays = {"alpha", "beta"};
  eo.air_data_delays_s = {0.01, 0.0, 0.0};
  const std::string path = dir + "/model_first.h5";
  WriteModelArtifact(path, a, Provenance{"estimate", {}, ResultOptions(OptionFields(eo))});
  return path;
}

class DelaysFromModel : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(testing::FreshTemporaryFolder());
    toml::table c = testing::TwinJetSimulateConfig();  // the demo's light turbulence
    testing::SetConfig(&c, "sensors", "air_data_delay", toml::value<double>(0.04));
    archive_ = new testing::TestArchive(testing::SimulateTestArchive(c, *dir_));
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete archive_;
    delete dir_;
  }
  static std::string* dir_;
  static testing::TestArchive* archive_;
};
std::string* DelaysFromModel::dir_ = nullptr;
testing::TestArchive* DelaysFromModel::archive_ = nullptr;

TEST_F(DelaysFromModel, ModelArtifactGivesTheDelaysItEstimatedAndThoseItHeld) {
  const std::array<ModelAirDataDelay, 3> d = ModelAirDataDelays(WriteDelayModel(*dir_));
  EXPECT_EQ(d[0].channel, "airspeed");
  EXPECT_FALSE(d[0].estimated);
  EXPECT_EQ(d[0].value, 0.01);
  EXPECT_EQ(d[0].crlb_colored, 0.0);
  EXPECT_TRUE(d[1].estimated);
  EXPECT_EQ(d[1].value, 0.0412);
  EXPECT_EQ(d[1].crlb_colored, 0.0031);
  EXPECT_EQ(d[1].crlb_white, 0.001);
  EXPECT_TRUE(d[2].estimated);
  EXPECT_EQ(d[2].value, 0.0387);
}

TEST_F(DelaysFromModel, ATiedAirDataDelayIsEveryChannelsEstimateWithItsBounds) {
  ModelArtifact a;
  a.aircraft_name = "twin-jet";
  a.estimate_names = {"delay.air_data"};
  a.estimate_values = Eigen::VectorXd::Constant(1, 0.0417);
  a.crlb_white = Eigen::VectorXd::Constant(1, 0.00015);
  a.crlb_colored = Eigen::VectorXd::Constant(1, 0.0012);
  EstimateOptions eo;
  eo.instrument_delays = {"air_data"};
  const std::string path = *dir_ + "/model_tied.h5";
  WriteModelArtifact(path, a, Provenance{"estimate", {}, ResultOptions(OptionFields(eo))});
  const std::array<ModelAirDataDelay, 3> d = ModelAirDataDelays(path);
  for (const ModelAirDataDelay& x : d) {
    EXPECT_TRUE(x.estimated) << x.channel;
    EXPECT_EQ(x.value, 0.0417) << x.channel;
    EXPECT_EQ(x.crlb_colored, 0.0012) << x.channel;
    EXPECT_EQ(x.crlb_white, 0.00015) << x.channel;
  }
}

TEST_F(DelaysFromModel, KinematicStageHoldsTheModelsDelaysWithItsBoundsAndNamesItAsAnInput) {
  const ProgressSink old = SetProgressSink({});
  KinematicOptions o;
  o.inputs = archive_->maneuvers;
  o.output = *dir_ + "/calibration.h5";
  o.num_threads = 2;
  o.noise_cycles = 1;
  // Free and started elsewhere: the model's delays override both.
  o.free.insert(o.free.end(), {"tau_V", "tau_alpha", "tau_beta"});
  o.values = {"tau_alpha=0.1"};
  o.delays_from_model = WriteDelayModel(*dir_);
  const KinematicSummary s = RunKinematic(o);
  SetProgressSink(old);
  ASSERT_TRUE(s.outcome.ok()) << s.BriefReport();
  std::printf("%s", s.BriefReport().c_str());
  EXPECT_NE(s.BriefReport().find("air-data delays held at the aerodynamic mode's (model_first.h5): "
                                 "tau_V 0.01 s (held there too) tau_alpha 0.0412 +- 0.0031 s"),
            std::string::npos)
      << s.BriefReport();
  for (const KinematicEstimateLine& e : s.estimates) EXPECT_NE(e.name.rfind("tau_", 0), 0u) << e.name;

  const Calibration cal = ReadCalibrationArtifact(o.output);
  EXPECT_EQ(cal.delays_model, o.delays_from_model);
  const double want[3] = {0.01, 0.0412, 0.0387}, bound[3] = {0.0, 0.0031, 0.0019};
  const char* names[3] = {"tau_V", "tau_alpha", "tau_beta"};
  for (int c = 0; c < 3; ++c) {
    const int g = FindKinematicGlobal(names[c]);
    EXPECT_EQ(cal.value[g], want[c]) << names[c];
    EXPECT_EQ(cal.free[g], 0) << names[c];
    EXPECT_EQ(cal.from_model[g], 1) << names[c];
    EXPECT_EQ(cal.biased[g], 0) << names[c];
    EXPECT_EQ(cal.crlb_colored[g], bound[c]) << names[c];
  }
  EXPECT_TRUE(CalibrationSawTurbulence(cal));
  EXPECT_TRUE(AirDataDelaysTrusted(cal));
  // The model is an input of the calibration, by hash.
  bool named = false;
  for (const InputRecord& in : ArtifactReader(o.output, kCalibrationSchema,
                                              kCalibrationSchemaVersion)
                                   .ReadProvenance()
                                   .inputs)
    named |= in.role == "model" && in.path == o.delays_from_model && in.sha256.size() == 64;
  EXPECT_TRUE(named);
  // The other instrument parameters, with the delays held near the truth.
  for (const GradedEstimate& g : GradeCalibrationAgainstTruth(o.output, archive_->truth_dir))
    EXPECT_LE(g.off_by(), 3.0) << g.name << " " << g.value << " +- " << g.bound() << ", truth "
                               << g.truth;
}

// A delay the estimate stage found tau-sensitive is read as such, and the
// calibration that holds it warns that its bound may not hold.
TEST_F(DelaysFromModel, WarnsWhenAHeldDelayWasTauSensitiveInTheModel) {
  ModelArtifact a;
  a.aircraft_name = "twin-jet";
  a.estimate_names = {"delay.alpha", "delay.beta"};
  a.estimate_values = Eigen::Vector2d(0.0339, 0.0424);
  a.crlb_white = Eigen::Vector2d(0.0002, 0.0001);
  a.crlb_colored = Eigen::Vector2d(0.0007, 0.0002);
  a.tau_sensitive = {1};
  EstimateOptions eo;
  eo.instrument_delays = {"alpha", "beta"};
  const std::string path = *dir_ + "/model_sensitive.h5";
  WriteModelArtifact(path, a, Provenance{"estimate", {}, ResultOptions(OptionFields(eo))});
  const std::array<ModelAirDataDelay, 3> d = ModelAirDataDelays(path);
  EXPECT_FALSE(d[0].tau_sensitive);
  EXPECT_FALSE(d[1].tau_sensitive);
  EXPECT_TRUE(d[2].tau_sensitive);

  KinematicSummary s;
  s.delays_model = path;
  s.held_delays.push_back({"tau_alpha", 0.0339, true, 0.0002, 0.0007, false});
  s.held_delays.push_back({"tau_beta", 0.0424, true, 0.0001, 0.0002, true});
  const std::string report = s.Report(false);
  EXPECT_NE(report.find("WARNING: tau_beta tau-sensitive"), std::string::npos) << report;
  EXPECT_EQ(report.find("tau_alpha tau-sensitive"), std::string::npos) << report;
}

TEST_F(DelaysFromModel, AModelFittedWithTheSensorsAtTheCgIsRefusedSayingWhy) {
  ModelArtifact a;
  a.aircraft_name = "twin-jet";
  EstimateOptions eo;
  eo.sensor_model = "cg";
  const std::string path = *dir_ + "/model_cg.h5";
  WriteModelArtifact(path, a, Provenance{"estimate", {}, ResultOptions(OptionFields(eo))});
  try {
    ModelAirDataDelays(path);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("model_cg.h5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sensor_model = \"cg\""), std::string::npos) << e.what();
  }
}

TEST_F(DelaysFromModel, KinematicStageRefusesAModelThatIsNotOneBeforeAnyWorkNamingIt) {
  const std::string bad = *dir_ + "/not_a_model.h5";
  { std::ofstream(bad) << "not hdf5"; }
  KinematicOptions o;
  o.inputs = archive_->maneuvers;
  o.output = *dir_ + "/refused.h5";
  o.delays_from_model = bad;
  try {
    RunKinematic(o);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not_a_model.h5"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(o.output));
}

}  // namespace
}  // namespace aeroid
