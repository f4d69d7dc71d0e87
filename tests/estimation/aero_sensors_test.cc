// The aerodynamic mode's sensor equations against the model layer's
// rigid-body sensor kinematics (model/sensor_model.h, an independent
// implementation) and against central differences.
#include "estimation/aero_sensors.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/numeric_diff.h"
#include "model/frames.h"
#include "model/sensor_model.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

StateVector TestState() {
  StateVector x = StateVector::Zero();
  x << 150.0, 4.0, 12.0, 0.3, -0.12, 0.08, 0.2, 0.1, 0.5, 0.0, 0.0, -3000.0;
  return x;
}

AeroSensors TestSensors() {
  AeroSensors s;
  s.airspeed_probe = Eigen::Vector3d(5.0, 0.0, -0.3);
  s.alpha_vane = Eigen::Vector3d(4.6, 0.2, -0.3);
  s.beta_vane = Eigen::Vector3d(4.4, 0.0, -0.6);
  return s;
}

TEST(AeroSensors, AirDataAtTheSensorsAreTheRigidBodyKinematicsOfTheModelLayer) {
  const StateVector x = TestState();
  const Eigen::Vector3d wind(5.0, -3.0, 0.5);
  const AeroSensors s = TestSensors();
  StateOutputs h = EvaluateStateOutputs(x, wind);
  AirDataAtSensors(x, wind, s, &h);
  const Eigen::Vector3d vel_air =
      x.segment<3>(kStateU) - BodyFromNed(x[kStatePhi], x[kStateTheta], x[kStatePsi]) * wind;
  const Eigen::Vector3d omega = x.segment<3>(kStateP);
  EXPECT_NEAR(h.value[0], AirDataAtSensor<double>(vel_air, omega, s.airspeed_probe).airspeed, 1e-12);
  EXPECT_NEAR(h.value[1], AirDataAtSensor<double>(vel_air, omega, s.alpha_vane).alpha, 1e-14);
  EXPECT_NEAR(h.value[2], AirDataAtSensor<double>(vel_air, omega, s.beta_vane).beta, 1e-14);
  // And they differ from the CG's (the test has teeth): q x = 0.55 m/s at the boom.
  const StateOutputs cg = EvaluateStateOutputs(x, wind);
  EXPECT_GT(std::abs(h.value[1] - cg.value[1]), 1e-3);
}

TEST(AeroSensors, AirDataJacobianMatchesCentralDifferences) {
  const Eigen::Vector3d wind(5.0, -3.0, 0.5);
  const AeroSensors s = TestSensors();
  StateOutputs h = EvaluateStateOutputs(TestState(), wind);
  AirDataAtSensors(TestState(), wind, s, &h);
  auto f = [&](const Eigen::VectorXd& x) {
    StateOutputs o = EvaluateStateOutputs(x, wind);
    AirDataAtSensors(x, wind, s, &o);
    return Eigen::VectorXd(o.value);
  };
  const Eigen::MatrixXd numeric = CentralDifferenceJacobian(f, Eigen::VectorXd(TestState()));
  EXPECT_LT(MaxRelativeError(Eigen::MatrixXd(h.d_state), numeric), 1e-7);
}

TEST(AeroSensors, AccelerometerReadingIsSpecificForceAtSensorWithExactDerivatives) {
  const Eigen::Vector3d f(1.0, -0.3, -9.5), w(0.3, -0.2, 0.1), wd(1.5, -0.7, 0.4),
      r(0.35, 0.08, 0.12);
  Eigen::Matrix3d dw, dwd;
  const Eigen::Vector3d a = AccelerometerReading(f, w, wd, r, &dw, &dwd);
  EXPECT_LT((a - SpecificForceAtSensor<double>(f, w, wd, r)).norm(), 1e-14);
  auto by_w = [&](const Eigen::VectorXd& v) {
    return Eigen::VectorXd(AccelerometerReading(f, v, wd, r, nullptr, nullptr));
  };
  auto by_wd = [&](const Eigen::VectorXd& v) {
    return Eigen::VectorXd(AccelerometerReading(f, w, v, r, nullptr, nullptr));
  };
  EXPECT_LT(MaxRelativeError(Eigen::MatrixXd(dw),
                                      CentralDifferenceJacobian(by_w, Eigen::VectorXd(w))),
            1e-8);
  EXPECT_LT(MaxRelativeError(Eigen::MatrixXd(dwd),
                                      CentralDifferenceJacobian(by_wd, Eigen::VectorXd(wd))),
            1e-8);
}

TEST(AeroSensors, TheCgCorrectionUndoesDelayAndLeverArmOfNoiseFreeData) {
  // Air data of a steady rotation seen 50 ms late at the boom: the correction
  // gives back the CG's air data at the sample's own time.
  const AeroSensors s = [] {
    AeroSensors a = TestSensors();
    a.air_data_delay_s = {0.05, 0.05, 0.05};
    return a;
  }();
  const int n = 40;
  const double dt = 0.05;
  Eigen::Matrix<double, kAeroOutputCount, Eigen::Dynamic> y(kAeroOutputCount, n);
  y.setConstant(std::numeric_limits<double>::quiet_NaN());
  std::vector<Eigen::Vector3d> cg(n);
  for (int i = 0; i < n; ++i) {
    const double t = i * dt;
    const Eigen::Vector3d omega(0.0, 0.1, 0.0);
    auto vel = [&](double tt) { return Eigen::Vector3d(150.0, 2.0 + 0.5 * tt, 10.0 + 1.0 * tt); };
    const AirAngles<double> at_cg = AirAnglesFromVelocity(Eigen::Vector3d(vel(t)));
    cg[i] = Eigen::Vector3d(at_cg.airspeed, at_cg.alpha, at_cg.beta);
    const Eigen::Vector3d late = vel(t - 0.05);
    y(0, i) = AirDataAtSensor<double>(late, omega, s.airspeed_probe).airspeed;
    y(1, i) = AirDataAtSensor<double>(late, omega, s.alpha_vane).alpha;
    y(2, i) = AirDataAtSensor<double>(late, omega, s.beta_vane).beta;
    y.block<3, 1>(static_cast<int>(AeroOutput::kP), i) = omega;
  }
  const auto c = MeasurementToCgCorrection(y, dt, s);
  for (int i = 0; i + 1 < n; ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(y(k, i) + c(k, i), cg[i][k], k == 0 ? 2e-3 : 2e-5) << i << " " << k;
}


TEST(AirDataDelayLine, CubicWeightsReproduceACubicExactly) {
  // Lagrange weights on nodes 0, 1, 2, 3 samples back: a cubic in the sample
  // offset comes out exact at any s.
  auto cubic = [](double s) { return 0.3 - 1.2 * s + 0.7 * s * s - 0.25 * s * s * s; };
  for (double s : {0.0, 0.37, 0.8, 1.5, 2.9}) {
    const std::array<double, 4> w = CubicLagrangeWeights(s);
    double v = 0.0;
    for (int n = 0; n < 4; ++n) v += w[n] * cubic(n);
    EXPECT_NEAR(v, cubic(s), 1e-13) << s;
  }
}

TEST(AirDataDelayLine, ReadsAOneHertzOscillationLateWithoutShrinkingIt) {
  // alpha = A sin(2 pi t) at 20 Hz, read 0.04 s and 0.13 s late: within
  // 0.05 % of A (linear interpolation between samples errs by 0.7 %), with
  // the Jacobian rows interpolated by the same weights.
  const double dt = 0.05, amplitude = 0.05, w = 2.0 * M_PI;
  for (double delay : {0.04, 0.13}) {
    AeroSensors s;
    s.air_data_delay_s = {0.0, delay, 0.0};
    AirDataDelayLine line(s, dt, 1);
    double worst = 0.0;
    for (int i = 0; i < 80; ++i) {
      const double t = i * dt;
      Eigen::Matrix<double, kStateOutputCount, 1> value =
          Eigen::Matrix<double, kStateOutputCount, 1>::Zero();
      Eigen::Matrix<double, kStateOutputCount, 1> rows =
          Eigen::Matrix<double, kStateOutputCount, 1>::Zero();
      value[1] = amplitude * std::sin(w * t);
      rows(1, 0) = 2.0 * value[1];  // a Jacobian row proportional to the value
      line.Push(value, rows);
      line.Read(&value, &rows);
      EXPECT_NEAR(rows(1, 0), 2.0 * value[1], 1e-15);
      if (i < 8) continue;  // the cubic needs the history
      worst = std::max(worst, std::abs(value[1] - amplitude * std::sin(w * (t - delay))));
    }
    EXPECT_LT(worst, 5e-4 * amplitude) << delay;
    EXPECT_GT(worst, 0.0);
  }
}

}  // namespace
}  // namespace aeroid
