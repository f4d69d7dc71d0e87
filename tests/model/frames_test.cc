// Frame rotations: orthonormal, consistent with the Euler angles, and the
// Euler-rate relation agrees with differentiating the rotation numerically.
#include "model/frames.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include "core/numeric_diff.h"

namespace aeroid {
namespace {

TEST(BodyFromNed, IsARotationWhoseEulerAnglesRoundTrip) {
  const double phi = 0.4, theta = -0.3, psi = 2.5;
  Eigen::Matrix3d r = BodyFromNed(phi, theta, psi);
  EXPECT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
  Eigen::Vector3d e = EulerFromBodyFromNed(r);
  EXPECT_NEAR(e[0], phi, 1e-14);
  EXPECT_NEAR(e[1], theta, 1e-14);
  EXPECT_NEAR(e[2], psi, 1e-14);
}

TEST(GravityInBody, IsTheNedGravityVectorRotatedIntoBodyAxes) {
  const double phi = -0.7, theta = 0.2, psi = 1.0, g = 9.80665;
  Eigen::Vector3d expected = BodyFromNed(phi, theta, psi) * Eigen::Vector3d(0, 0, g);
  EXPECT_LT((GravityInBody(phi, theta, g) - expected).norm(), 1e-14);
}

TEST(EulerRates, AgreeWithTheKinematicsOfTheRotationMatrix) {
  // d/dt R = -[omega]x R for R = body-from-NED. Check that integrating the
  // Euler rates reproduces this to first order.
  const double phi = 0.3, theta = 0.4, psi = -1.1, dt = 1e-6;
  Eigen::Vector3d omega(0.5, -0.2, 0.8);
  Eigen::Vector3d rates = EulerRates(phi, theta, omega);
  Eigen::Matrix3d r0 = BodyFromNed(phi, theta, psi);
  Eigen::Matrix3d r1 = BodyFromNed(phi + rates[0] * dt, theta + rates[1] * dt, psi + rates[2] * dt);
  Eigen::Matrix3d wx;
  wx << 0, -omega[2], omega[1], omega[2], 0, -omega[0], -omega[1], omega[0], 0;
  Eigen::Matrix3d expected = -wx * r0;
  EXPECT_LT(((r1 - r0) / dt - expected).norm(), 1e-5);
}

TEST(AirAngles, RoundTripThroughTheBodyVelocity) {
  auto a = AirAnglesFromVelocity(VelocityFromAirAngles(150.0, 0.2, -0.05));
  EXPECT_NEAR(a.airspeed, 150.0, 1e-12);
  EXPECT_NEAR(a.alpha, 0.2, 1e-14);
  EXPECT_NEAR(a.beta, -0.05, 1e-14);
}

TEST(StabilityFromBody, PutsTheAirspeedVectorInTheStabilityXzPlaneAlongX) {
  Eigen::Vector3d v = VelocityFromAirAngles(100.0, 0.3, 0.0);
  Eigen::Vector3d vs = StabilityFromBody(0.3) * v;
  EXPECT_NEAR(vs[0], 100.0, 1e-12);
  EXPECT_NEAR(vs[2], 0.0, 1e-12);
}

}  // namespace
}  // namespace aeroid
