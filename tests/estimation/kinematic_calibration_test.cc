// The calibration: applied to a simulated maneuver with known sensor errors
// it gives back what perfect instruments at the CG read in the same flight
// (`aeroid simulate`, same seed); the artifact round-trips and conforms to
// schemas/calibration.schema.toml.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "core/error.h"
#include "estimation/calibration.h"
#include "estimation/kinematic_test_case.h"
#include "io/schema_check.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

struct Worst {
  double alpha = 0, beta = 0, airspeed = 0, theta = 0, altitude = 0;
  bool sensors_left = true;
};

// 20 s of three-axis doublets in calm air without noise, recorded with
// these errors by the twin-jet's sensors away from the CG, air data `delay`
// late; the true calibration applied; the worst difference from what
// perfect instruments at the CG read in the same flight.
Worst ApplyTheTrueErrors(double delay) {
  toml::table c = testing_kin::Config(1);
  testing::ClearConfig(&c, "noise");
  testing::SetConfig(&c, "turbulence", "enabled", toml::value<bool>(false));
  testing::SetConfig(&c, "sensors", "air_data_delay", toml::value<double>(delay));
  const std::vector<std::tuple<const char*, const char*, const char*, double>> e = {
      {"b_q", "bias", "q", 0.002},          {"k_q", "scale_factor", "q", 0.02},
      {"b_V", "bias", "airspeed", 1.2},     {"k_V", "scale_factor", "airspeed", -0.01},
      {"b_alpha", "bias", "alpha", 0.012},  {"k_alpha", "scale_factor", "alpha", 0.05},
      {"b_beta", "bias", "beta", -0.006},   {"b_theta", "bias", "theta", 0.004},
      {"b_h", "bias", "altitude", 30.0}};
  Calibration cal;
  cal.value = Eigen::VectorXd::Zero(kin::kNumGlobal);
  for (const auto& [name, section, channel, v] : e) {
    testing::SetConfig(&c, section, channel, toml::value<double>(v));
    cal.value[FindKinematicGlobal(name)] = v;
  }
  for (const char* tau : {"tau_V", "tau_alpha", "tau_beta"})
    cal.value[FindKinematicGlobal(tau)] = delay;
  Maneuver m = testing_kin::Maneuvers(c, 20.0)[0];
  // The air-data sensors sit 0.5 m further aft than the maneuver says.
  for (const char* s : {"alpha_vane", "beta_vane", "airspeed_probe"})
    m.sensors[s].position_body.x() -= 0.5;
  cal.value[FindKinematicGlobal("dx_air")] = 0.5;
  ApplyCalibration(cal, &m);
  const Maneuver perfect =
      testing_kin::Maneuvers(testing_kin::PerfectInstruments(testing_kin::Config(1)), 20.0)[0];
  Worst w;
  EXPECT_EQ(perfect.num_samples(), m.num_samples());
  // Skip the last samples: the delay correction holds the final value there.
  for (int i = 0; i < std::min(m.num_samples(), perfect.num_samples()) - 3; ++i) {
    w.alpha = std::max(w.alpha, std::abs(m.at("alpha")[i] - perfect.at("alpha")[i]));
    w.beta = std::max(w.beta, std::abs(m.at("beta")[i] - perfect.at("beta")[i]));
    w.airspeed = std::max(w.airspeed, std::abs(m.at("airspeed")[i] - perfect.at("airspeed")[i]));
    w.theta = std::max(w.theta, std::abs(m.at("theta")[i] - perfect.at("theta")[i]));
    w.altitude = std::max(w.altitude, std::abs(m.at("altitude")[i] - perfect.at("altitude")[i]));
  }
  w.sensors_left = m.sensors.count("alpha_vane") || m.sensors.count("accelerometer");
  EXPECT_THROW(ApplyCalibration(cal, &m), InputError);  // applied twice
  return w;
}

TEST(Calibration, ApplyingTheTrueErrorsGivesTheAirDataOfPerfectInstrumentsAtTheCg) {
  const Worst w = ApplyTheTrueErrors(0.0);
  // What is left is the CSV files' rounding (1e-6 deg, 1e-4 kn, 0.01 ft).
  EXPECT_LT(w.alpha, 1e-7);
  EXPECT_LT(w.beta, 1e-7);
  EXPECT_LT(w.airspeed, 1e-4);
  EXPECT_LT(w.theta, 1e-7);
  EXPECT_LT(w.altitude, 5e-3);
  EXPECT_FALSE(w.sensors_left);
}

TEST(Calibration, UndoesAnAirDataDelayToWellBelowTheNoise) {
  // 0.06 s = 1.2 samples at 20 Hz, read back by interpolation between the
  // samples of a doublet maneuver: measured 1.4e-4 rad in alpha (0.008 deg,
  // a sixth of the archive's 0.05 deg noise), 7.5e-5 rad in beta, 7.8e-4
  // m/s in airspeed; without the delay these are 1e-8 (the test above).
  const Worst w = ApplyTheTrueErrors(0.06);
  const double deg = M_PI / 180.0;
  EXPECT_LT(w.alpha, 0.25 * 0.05 * deg);
  EXPECT_LT(w.beta, 0.25 * 0.05 * deg);
  EXPECT_LT(w.airspeed, 0.25 * 0.25);
  EXPECT_LT(w.theta, 1e-7);
  EXPECT_LT(w.altitude, 5e-3);
}

TEST(Calibration, FlagsTheFreeAirDataDelaysAsBiasedOnlyInTurbulence) {
  Calibration cal;
  for (const char* name : {"tau_V", "tau_alpha", "tau_beta", "b_alpha"})
    cal.free[FindKinematicGlobal(name)] = 1;
  cal.identifiable[FindKinematicGlobal("tau_beta")] = 0;  // held: nothing to flag
  auto flagged = [&] {
    std::vector<std::string> out;
    for (int g = 0; g < kin::kNumGlobal; ++g)
      if (cal.biased[g]) out.push_back(KinematicGlobalNames()[g]);
    return out;
  };
  MarkKnownBiases(&cal);  // no gust states: NaN gust rms
  EXPECT_TRUE(flagged().empty());
  cal.gust_rms = {0.05, 0.04, 0.04};  // calm air
  MarkKnownBiases(&cal);
  EXPECT_TRUE(flagged().empty());
  cal.gust_rms = {0.8, 0.7, 0.7};  // the demo's light turbulence
  MarkKnownBiases(&cal);
  EXPECT_EQ(flagged(), (std::vector<std::string>{"tau_V", "tau_alpha"}));
}

TEST(Calibration, TrustsItsAirDataDelaysUnlessItEstimatedThemItselfInTurbulence) {
  Calibration cal;
  for (const char* name : {"tau_V", "tau_alpha", "tau_beta"}) cal.free[FindKinematicGlobal(name)] = 1;
  EXPECT_TRUE(AirDataDelaysTrusted(cal));  // no gust states
  cal.gust_rms = {0.05, 0.04, 0.04};       // calm air
  EXPECT_TRUE(AirDataDelaysTrusted(cal));
  cal.gust_rms = {0.8, 0.7, 0.7};  // the demo's light turbulence: late
  EXPECT_FALSE(AirDataDelaysTrusted(cal));
  for (const char* name : {"tau_V", "tau_alpha", "tau_beta"}) {
    cal.free[FindKinematicGlobal(name)] = 0;  // held at a model's (delays_from_model)
    cal.from_model[FindKinematicGlobal(name)] = 1;
  }
  EXPECT_TRUE(AirDataDelaysTrusted(cal));
  cal.from_model.assign(kin::kNumGlobal, 0);  // or given (values)
  EXPECT_TRUE(AirDataDelaysTrusted(cal));
}

TEST(Calibration, ArtifactRoundTripsAndConformsToItsSchema) {
  Calibration cal;
  for (int i = 0; i < kin::kNumGlobal; ++i) cal.value[i] = 0.001 * i;
  cal.free[kin::kBiasIn] = 1;
  cal.crlb_white[kin::kBiasIn] = 0.008;
  cal.crlb_colored[kin::kBiasIn] = 0.01;
  cal.identifiable[kin::kBiasOut + 5] = 0;
  cal.biased[kin::kDelayOut + 1] = 1;
  cal.from_model[kin::kDelayOut + 2] = 1;
  cal.delays_model = "/tmp/model_first.h5";
  cal.correlation.setIdentity();
  cal.rank = 1;
  cal.output_noise = {0.1, 0.001, 0.001, 0.001, 0.001, 0.001, 0.5};
  cal.input_noise = {0.01, 0.01, 0.01, 1e-4, 1e-4, 1e-4};
  cal.weights = cal.output_noise;
  ManeuverFit f;
  f.id = "m1";
  f.local = Eigen::VectorXd::LinSpaced(kin::kNumLocal, 1.0, 10.0);
  f.rms_before.fill(2.0);
  f.rms_after.fill(1.0);
  f.rms_after[2] = std::nan("");
  f.flagged = true;
  f.flag_reason = "because";
  f.time = Eigen::VectorXd::LinSpaced(5, 0.0, 0.2);
  f.states.setRandom(5, kKinStates);
  cal.maneuvers = {f};
  cal.failed_ids = {"bad.h5"};
  cal.failed_reasons = {"bad.h5: not an HDF5 file"};
  cal.summary = "summary text";
  const std::string path = testing::ScratchDir() + "/cal.h5";
  WriteCalibrationArtifact(path, cal, Provenance{"kinematic", {}, {}});
  for (const auto& p :
       CheckArtifactAgainstSchema(path, testing::SourcePath("schemas/calibration.schema.toml")))
    ADD_FAILURE() << p;
  const Calibration back = ReadCalibrationArtifact(path);
  EXPECT_EQ(back.value, cal.value);
  EXPECT_EQ(back.crlb_white, cal.crlb_white);
  EXPECT_EQ(back.crlb_colored, cal.crlb_colored);
  EXPECT_EQ(back.free, cal.free);
  EXPECT_EQ(back.identifiable, cal.identifiable);
  EXPECT_EQ(back.biased, cal.biased);
  EXPECT_EQ(back.from_model, cal.from_model);
  EXPECT_EQ(back.delays_model, cal.delays_model);
  EXPECT_EQ(back.correlation, cal.correlation);
  EXPECT_EQ(back.output_noise, cal.output_noise);
  EXPECT_EQ(back.input_noise, cal.input_noise);
  ASSERT_EQ(back.maneuvers.size(), 1u);
  EXPECT_EQ(back.maneuvers[0].id, "m1");
  EXPECT_TRUE(back.maneuvers[0].flagged);
  EXPECT_EQ(back.maneuvers[0].flag_reason, "because");
  EXPECT_EQ(back.maneuvers[0].local, f.local);
  EXPECT_TRUE(std::isnan(back.maneuvers[0].rms_after[2]));
  EXPECT_EQ(back.maneuvers[0].states, f.states);
  EXPECT_EQ(back.failed_reasons, cal.failed_reasons);
  EXPECT_EQ(back.summary, cal.summary);
}

}  // namespace
}  // namespace aeroid
