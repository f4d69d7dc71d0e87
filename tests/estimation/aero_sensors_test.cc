// The aerodynamic mode's sensor equations against the model layer's
// rigid-body sensor kinematics (model/sensor_model.h, an independent
// implementation) and against central differences.
#include "estimation/aero_sensors.h"

#include <cmath>
#include <limits>
#include <random>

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

TEST(AeroSensors, CalmAirOutputsAreTheJetsBitForBit) {
  // The closed form EvaluateStateOutputs takes in calm air against the
  // forward-mode reference, over states of every sign and size the filter
  // meets (slow, fast, side-slipping, flying backwards in a spin).
  std::mt19937 rng(20261217);
  std::uniform_real_distribution<double> speed(-300.0, 300.0), small(-2.0, 2.0),
      angle(-1.5, 1.5);
  const Eigen::Vector3d calm = Eigen::Vector3d::Zero();
  int compared = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    StateVector x;
    for (int i = 0; i < kStateSize; ++i) x[i] = angle(rng);
    const int kind = trial % 3;
    x[kStateU] = kind == 0 ? speed(rng) : (kind == 1 ? small(rng) : 100.0 + speed(rng));
    x[kStateV] = kind == 2 ? small(rng) : speed(rng);
    x[kStateW] = kind == 1 ? speed(rng) : small(rng) * 10.0;
    x[kStateDown] = -3000.0 + speed(rng);
    const StateOutputs fast = EvaluateStateOutputs(x, calm);
    const StateOutputs jets = internal::EvaluateStateOutputsByJets(x, calm);
    for (int r = 0; r < kStateOutputCount; ++r) {
      ASSERT_EQ(fast.value[r], jets.value[r]) << "output " << r << " trial " << trial;
      for (int c = 0; c < kStateSize; ++c)
        ASSERT_EQ(fast.d_state(r, c), jets.d_state(r, c))
            << "output " << r << " state " << c << " trial " << trial;
    }
    ++compared;
  }
  EXPECT_EQ(compared, 20000);
  // In a wind both paths are the one Jet evaluation.
  const Eigen::Vector3d wind(5.0, -3.0, 0.5);
  const StateOutputs a = EvaluateStateOutputs(TestState(), wind);
  const StateOutputs b = internal::EvaluateStateOutputsByJets(TestState(), wind);
  EXPECT_EQ(a.value, b.value);
  EXPECT_EQ(a.d_state, b.d_state);
  EXPECT_NE(a.value, EvaluateStateOutputs(TestState(), calm).value);
}

TEST(AeroSensors, CalmAirMeasuredStateIsTheJetsBitForBit) {
  // x_meas = h^-1(z) in closed form against the forward-mode reference, with
  // and without beta (v then not measured) and with missing attitude.
  std::mt19937 rng(20261218);
  std::uniform_real_distribution<double> speed(1.0, 300.0), angle(-3.0, 3.0);
  const Eigen::Vector3d calm = Eigen::Vector3d::Zero();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int trial = 0; trial < 20000; ++trial) {
    Eigen::Matrix<double, kStateOutputCount, 1> z;
    for (int i = 0; i < kStateOutputCount; ++i) z[i] = angle(rng);
    z[0] = speed(rng);
    if (trial % 4 == 1) z[2] = nan;
    if (trial % 4 == 2) z[7] = nan;
    const MeasuredState fast = MeasuredStateFromOutputs(z, calm);
    const MeasuredState jets = internal::MeasuredStateFromOutputsByJets(z, calm);
    for (int s = 0; s < kStateSize; ++s) {
      ASSERT_EQ(fast.measured[s], jets.measured[s]) << "state " << s << " trial " << trial;
      ASSERT_EQ(fast.x[s], jets.x[s]) << "state " << s << " trial " << trial;
      for (int o = 0; o < kStateOutputCount; ++o)
        ASSERT_EQ(fast.d_outputs(s, o), jets.d_outputs(s, o))
            << "state " << s << " output " << o << " trial " << trial;
    }
  }
  // Its Jacobian against central differences (the velocity rows).
  Eigen::Matrix<double, kStateOutputCount, 1> z0;
  z0 << 120.0, 0.12, -0.05, 0.1, -0.2, 0.05, 0.3, 0.08, 1.2, 2500.0;
  auto f = [&](const Eigen::VectorXd& z) {
    return Eigen::VectorXd(MeasuredStateFromOutputs(z, calm).x);
  };
  const Eigen::MatrixXd numeric = CentralDifferenceJacobian(f, Eigen::VectorXd(z0));
  const MeasuredState m = MeasuredStateFromOutputs(z0, calm);
  EXPECT_LT(MaxRelativeError(Eigen::MatrixXd(m.d_outputs), numeric), 1e-7);
}

TEST(AeroSensors, CalmAirJacobianMatchesCentralDifferences) {
  const Eigen::Vector3d calm = Eigen::Vector3d::Zero();
  const AeroSensors s = TestSensors();
  StateOutputs h = EvaluateStateOutputs(TestState(), calm);
  AirDataAtSensors(TestState(), calm, s, &h);
  auto f = [&](const Eigen::VectorXd& x) {
    StateOutputs o = EvaluateStateOutputs(x, calm);
    AirDataAtSensors(x, calm, s, &o);
    return Eigen::VectorXd(o.value);
  };
  const Eigen::MatrixXd numeric = CentralDifferenceJacobian(f, Eigen::VectorXd(TestState()));
  EXPECT_LT(MaxRelativeError(Eigen::MatrixXd(h.d_state), numeric), 1e-7);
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
