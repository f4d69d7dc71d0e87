// Tests of the sensor-position measurement equations (model/sensor_model.h)
// against closed-form rigid-body cases, a finite-difference trajectory of a
// point on a tumbling body, and Jet automatic differentiation.
#include "model/sensor_model.h"

#include <cmath>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "core/numeric_diff.h"

namespace aeroid {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

TEST(SensorModel, BoomAheadOfTheCgSeesLessAlphaWhenPitchingUp) {
  const Vector3d vel(100.0, 0.0, 10.0);
  const Vector3d omega(0.0, 0.2, 0.0);
  const Vector3d boom(5.0, 0.0, 0.0);
  const AirAngles<double> a = AirDataAtSensor(vel, omega, boom);
  // omega x r = (0, 0, -q x): w at the boom is 10 - 0.2 * 5 = 9.
  EXPECT_NEAR(a.alpha, std::atan2(9.0, 100.0), 1e-15);
  EXPECT_NEAR(a.airspeed, std::hypot(100.0, 9.0), 1e-12);
  EXPECT_NEAR(a.beta, 0.0, 1e-15);
}

TEST(SensorModel, YawRateAtAForwardBoomInducesSideslip) {
  const Vector3d vel(100.0, 0.0, 0.0);
  const Vector3d omega(0.0, 0.0, 0.1);
  const Vector3d boom(6.0, 0.0, 0.0);
  const AirAngles<double> a = AirDataAtSensor(vel, omega, boom);
  // omega x r = (0, r x, 0) = (0, 0.6, 0).
  EXPECT_NEAR(a.beta, std::asin(0.6 / std::hypot(100.0, 0.6)), 1e-15);
}

TEST(SensorModel, AtTheCgTheSensorSeesTheCgValues) {
  const Vector3d vel(80.0, -3.0, 7.0), omega(0.3, -0.2, 0.1), f(1.0, 2.0, -9.0);
  const AirAngles<double> a = AirDataAtSensor(vel, omega, Vector3d(0, 0, 0));
  const AirAngles<double> b = AirAnglesFromVelocity(vel);
  EXPECT_DOUBLE_EQ(a.alpha, b.alpha);
  EXPECT_DOUBLE_EQ(a.beta, b.beta);
  EXPECT_DOUBLE_EQ(a.airspeed, b.airspeed);
  EXPECT_EQ(SpecificForceAtSensor(f, omega, Vector3d(1, 2, 3), Vector3d::Zero()), f);
}

TEST(SensorModel, SteadySpinGivesCentripetalAcceleration) {
  const double r = 0.5, x = 4.0;
  const Vector3d a = SpecificForceAtSensor(Vector3d(0, 0, 0), Vector3d(0, 0, r), Vector3d(0, 0, 0),
                                           Vector3d(x, 0, 0));
  EXPECT_NEAR(a.x(), -r * r * x, 1e-15);
  EXPECT_NEAR(a.y(), 0.0, 1e-15);
  EXPECT_NEAR(a.z(), 0.0, 1e-15);
}

TEST(SensorModel, AngularAccelerationGivesTangentialAcceleration) {
  const Vector3d a = SpecificForceAtSensor(Vector3d(0, 0, 0), Vector3d(0, 0, 0),
                                           Vector3d(0, 0, 2.0), Vector3d(3.0, 0, 0));
  EXPECT_NEAR(a.y(), 6.0, 1e-15);
  EXPECT_NEAR(a.x(), 0.0, 1e-15);
}

TEST(SensorModel, SpecificForceAtCgInvertsSpecificForceAtSensor) {
  const Vector3d f(0.5, -1.0, -9.5), omega(0.4, 0.3, -0.2), omegadot(1.0, -2.0, 0.5),
      r(2.0, -0.5, 0.8);
  const Vector3d at_sensor = SpecificForceAtSensor(f, omega, omegadot, r);
  EXPECT_LT((SpecificForceAtCg(at_sensor, omega, omegadot, r) - f).norm(), 1e-14);
}

// Euler angles of a tumbling body as smooth functions of time.
Vector3d EulerAt(double t) {
  return Vector3d(0.3 * std::sin(1.1 * t) + 0.1, 0.2 * std::cos(0.7 * t) - 0.05, 0.4 * t * t);
}
Vector3d CgPositionNed(double t) { return Vector3d(50 * t + t * t, 3 * t * t * t, -2 * t * t); }
Matrix3d NedFromBody(double t) {
  const Vector3d e = EulerAt(t);
  return BodyFromNed(e[0], e[1], e[2]).transpose();
}
// Body rates from Euler-angle rates (inverse of EulerRates), by differencing.
Vector3d OmegaBody(double t) {
  const double h = 1e-5;
  const Vector3d e = EulerAt(t), ed = (EulerAt(t + h) - EulerAt(t - h)) / (2 * h);
  const double sf = std::sin(e[0]), cf = std::cos(e[0]), st = std::sin(e[1]), ct = std::cos(e[1]);
  return Vector3d(ed[0] - ed[2] * st, ed[1] * cf + ed[2] * sf * ct, -ed[1] * sf + ed[2] * cf * ct);
}

TEST(SensorModel, MatchesTheSecondDerivativeOfAPointOnATumblingBody) {
  const Vector3d r(3.0, -1.2, 0.7);
  const double t = 0.8, h = 1e-3;
  auto sensor_pos = [&](double s) { return Vector3d(CgPositionNed(s) + NedFromBody(s) * r); };
  const Vector3d acc_sensor_ned =
      (sensor_pos(t + h) - 2 * sensor_pos(t) + sensor_pos(t - h)) / (h * h);
  const Vector3d acc_cg_ned =
      (CgPositionNed(t + h) - 2 * CgPositionNed(t) + CgPositionNed(t - h)) / (h * h);
  const Matrix3d body_from_ned = NedFromBody(t).transpose();
  const Vector3d omega = OmegaBody(t);
  const Vector3d omegadot = (OmegaBody(t + h) - OmegaBody(t - h)) / (2 * h);
  // No gravity here: the specific force is the inertial acceleration.
  const Vector3d predicted =
      SpecificForceAtSensor(Vector3d(body_from_ned * acc_cg_ned), omega, omegadot, r);
  EXPECT_LT((predicted - body_from_ned * acc_sensor_ned).norm(), 1e-4);
  // And the omega x r term is the sensor's velocity relative to the CG.
  const Vector3d vel_rel_ned = (NedFromBody(t + h) * r - NedFromBody(t - h) * r) / (2 * h);
  EXPECT_LT((body_from_ned * vel_rel_ned - omega.cross(r)).norm(), 1e-5);
}

TEST(SensorModel, JetDerivativesOfAirDataMatchCentralDifferences) {
  using Jet = ceres::Jet<double, 6>;
  const Vector3d r(5.0, 0.4, -0.6);
  Eigen::VectorXd x0(6);
  x0 << 120.0, -4.0, 11.0, 0.3, -0.25, 0.15;
  Eigen::Matrix<Jet, 3, 1> v, w;
  for (int i = 0; i < 3; ++i) {
    v[i] = Jet(x0[i], i);
    w[i] = Jet(x0[3 + i], 3 + i);
  }
  const AirAngles<Jet> a = AirDataAtSensor(v, w, r);
  Eigen::MatrixXd jet_jac(3, 6);
  jet_jac.row(0) = a.airspeed.v.transpose();
  jet_jac.row(1) = a.alpha.v.transpose();
  jet_jac.row(2) = a.beta.v.transpose();
  auto f = [&](const Eigen::VectorXd& x) {
    const AirAngles<double> b = AirDataAtSensor(Vector3d(x.head<3>()), Vector3d(x.tail<3>()), r);
    return Eigen::VectorXd(Eigen::Vector3d(b.airspeed, b.alpha, b.beta));
  };
  EXPECT_LT(MaxRelativeError(jet_jac, CentralDifferenceJacobian(f, x0)), 1e-7);
}

TEST(SensorModel, JetDerivativesOfSpecificForceMatchCentralDifferences) {
  using Jet = ceres::Jet<double, 9>;
  const Vector3d r(2.0, -0.3, 0.5);
  Eigen::VectorXd x0(9);
  x0 << 0.3, -0.2, -9.7, 0.5, -0.4, 0.2, 1.5, -0.7, 0.9;
  Eigen::Matrix<Jet, 3, 1> f, w, wd;
  for (int i = 0; i < 3; ++i) {
    f[i] = Jet(x0[i], i);
    w[i] = Jet(x0[3 + i], 3 + i);
    wd[i] = Jet(x0[6 + i], 6 + i);
  }
  const Eigen::Matrix<Jet, 3, 1> a = SpecificForceAtSensor(f, w, wd, r);
  Eigen::MatrixXd jet_jac(3, 9);
  for (int i = 0; i < 3; ++i) jet_jac.row(i) = a[i].v.transpose();
  auto fn = [&](const Eigen::VectorXd& x) {
    return Eigen::VectorXd(SpecificForceAtSensor(
        Vector3d(x.segment<3>(0)), Vector3d(x.segment<3>(3)), Vector3d(x.segment<3>(6)), r));
  };
  EXPECT_LT(MaxRelativeError(jet_jac, CentralDifferenceJacobian(fn, x0)), 1e-7);
}

}  // namespace
}  // namespace aeroid
