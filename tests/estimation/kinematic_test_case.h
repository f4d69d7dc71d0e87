// Maneuvers for the kinematic-mode tests, from `aeroid simulate`
// (support/simulated_archive.h): the twin-jet test archive, with the
// instrument errors a test asks for. For tests that compare with the truth,
// TrueKinematicStates flies the same maneuvers (same seed: the same flight)
// with perfect instruments at the CG in calm air and returns the true states
// (ground velocity in body axes = air velocity in calm air, Euler angles,
// altitude), independent of the kinematic model's own integration.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/maneuver.h"
#include "estimation/kinematic_model.h"
#include "model/frames.h"
#include "support/simulated_archive.h"

namespace aeroid::testing_kin {

// The twin-jet test config, `count` maneuvers, no instrument errors (a
// test adds its own with testing::SetConfig), noise as configured.
inline toml::table Config(int count) {
  toml::table c = testing::TwinJetSimulateConfig();
  testing::SetConfig(&c, "archive", "maneuvers", toml::value<int64_t>(count));
  testing::ClearConfig(&c, "bias");
  testing::ClearConfig(&c, "scale_factor");
  return c;
}

// The same flight with perfect instruments: sensors at the CG, no delay,
// errors or noise, calm air.
inline toml::table PerfectInstruments(toml::table c) {
  for (const char* s : {"alpha_vane", "beta_vane", "airspeed_probe", "accelerometer"})
    testing::SetConfig(&c, "sensors", s, toml::array{0.0, 0.0, 0.0});
  testing::SetConfig(&c, "sensors", "air_data_delay", toml::value<double>(0.0));
  testing::ClearConfig(&c, "bias");
  testing::ClearConfig(&c, "scale_factor");
  testing::ClearConfig(&c, "noise");
  testing::SetConfig(&c, "turbulence", "enabled", toml::value<bool>(false));
  return c;
}

// Its maneuvers, cut to `duration_s` (0 = whole).
inline std::vector<Maneuver> Maneuvers(const toml::table& c, double duration_s) {
  return testing::SimulateManeuvers(c, duration_s);
}

// The true states at the samples of a maneuver with perfect instruments.
inline Eigen::Matrix<double, Eigen::Dynamic, kKinStates> TrueKinematicStates(const Maneuver& m) {
  const Eigen::Index n = m.num_samples();
  Eigen::Matrix<double, Eigen::Dynamic, kKinStates> x(n, kKinStates);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d v =
        VelocityFromAirAngles(m.at("airspeed")[i], m.at("alpha")[i], m.at("beta")[i]);
    x.row(i) << v.transpose(), m.at("phi")[i], m.at("theta")[i], m.at("psi")[i],
        m.at("altitude")[i];
  }
  return x;
}

}  // namespace aeroid::testing_kin
