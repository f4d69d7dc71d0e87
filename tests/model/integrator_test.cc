// Euler and RK4 against closed-form solutions: a constant force (exact for
// RK4), the torque-free precession of an axisymmetric body, and a linear
// short-period model against its matrix exponential; the observed orders of
// accuracy are 1 and 4.
#include "model/integrator.h"

#include <cmath>

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "model/equations_of_motion.h"
#include "model/test_aircraft.h"

namespace aeroid {
namespace {

using Vec2 = Eigen::Vector2d;

// Zero aerodynamic coefficients.
const auto kNoAero = [](const auto* x, auto* y) {
  for (int i = 0; i < 6; ++i) y[i] = 0.0 * x[0];
};

template <typename Step>
double ShortPeriodError(int steps, Step step) {
  // Short period of a fighter: alpha, q (rad, rad/s).
  Eigen::Matrix2d a;
  a << -1.2, 0.98, -6.5, -1.6;
  const Vec2 x0(0.05, 0.0);
  const double t_end = 2.0, dt = t_end / steps;
  auto f = [&](double, const Vec2& x) { return Vec2(a * x); };
  Vec2 x = x0;
  for (int i = 0; i < steps; ++i) x = step(f, i * dt, x, dt);
  const Vec2 exact = (a * t_end).exp() * x0;
  return (x - exact).norm();
}

TEST(Integrator, EulerIsFirstOrderOnTheShortPeriod) {
  auto euler = [](auto f, double t, const Vec2& x, double dt) { return EulerStep(f, t, x, dt); };
  const double e1 = ShortPeriodError(200, euler), e2 = ShortPeriodError(400, euler);
  EXPECT_NEAR(std::log2(e1 / e2), 1.0, 0.05);
}

TEST(Integrator, Rk4IsFourthOrderOnTheShortPeriod) {
  auto rk4 = [](auto f, double t, const Vec2& x, double dt) { return Rk4Step(f, t, x, dt); };
  const double e1 = ShortPeriodError(80, rk4), e2 = ShortPeriodError(160, rk4);
  EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.15);
  EXPECT_LT(ShortPeriodError(80, rk4), 1e-7);
}

TEST(Integrator, Rk4IsExactForAConstantForceAndEulerMissesByHalfADtSquaredTerm) {
  // Falling body with pitch 0: u constant, w grows with g, down = w t + g t^2 / 2.
  Aircraft ac = testing::MakeTestAircraft();
  ac.engine.kind = EngineModel::Kind::kNone;
  const std::vector<std::string> out = {"a", "b", "c", "d", "e", "f"};
  ac.baseline = BindModel(testing::MakeAnalyticModel({"alpha"}, out, kNoAero), {}, out, "0", &ac);
  RigidBodyState s;
  s.vel_body = {100.0, 0.0, 2.0};
  s.pos_ned.z() = -5000.0;
  const InputVector u = ac.DefaultInputs();
  const double g = ac.gravity_mps2, dt = 0.05;
  StateVector x_rk = s.ToVector(), x_eu = s.ToVector();
  const int n = 40;
  for (int i = 0; i < n; ++i) {
    x_rk = Rk4Step(ac, x_rk, u, u, dt);
    x_eu = EulerStep(ac, x_eu, u, dt);
  }
  const double t = n * dt;
  EXPECT_NEAR(x_rk[kStateW], 2.0 + g * t, 1e-10);
  EXPECT_NEAR(x_rk[kStateDown], -5000.0 + 2.0 * t + 0.5 * g * t * t, 1e-9);
  EXPECT_NEAR(x_rk[kStateNorth], 100.0 * t, 1e-9);
  // Euler's position lags by g t dt / 2.
  EXPECT_NEAR(x_eu[kStateDown], -5000.0 + 2.0 * t + 0.5 * g * t * t - 0.5 * g * t * dt, 1e-9);
}

TEST(Integrator, TorqueFreeAxisymmetricBodyPrecessesAtTheClosedFormRate) {
  // Ixx = Iyy = 5000, Izz = 2000, no products: p, q rotate at
  // lambda = (Izz - Ixx) / Ixx * r with r constant.
  Aircraft ac = testing::MakeTestAircraft();
  ac.mass = MassProperties::FromComponents(1000.0, 5000.0, 5000.0, 2000.0, 0.0);
  ac.engine.kind = EngineModel::Kind::kNone;
  const std::vector<std::string> out = {"a", "b", "c", "d", "e", "f"};
  ac.baseline = BindModel(testing::MakeAnalyticModel({"alpha"}, out, kNoAero), {}, out, "0", &ac);
  RigidBodyState s;
  s.vel_body = {100.0, 0.0, 0.0};
  s.omega_body = {0.3, 0.0, 1.5};
  s.pos_ned.z() = -3000.0;
  const InputVector u = ac.DefaultInputs();
  const double lambda = (2000.0 - 5000.0) / 5000.0 * 1.5, dt = 0.01;
  StateVector x = s.ToVector();
  const int n = 200;
  for (int i = 0; i < n; ++i) x = Rk4Step(ac, x, u, u, dt);
  const double t = n * dt;
  // p + i q = 0.3 exp(-i lambda t)... with pdot = -lambda q, qdot = lambda p.
  EXPECT_NEAR(x[kStateP], 0.3 * std::cos(lambda * t), 1e-9);
  EXPECT_NEAR(x[kStateQ], 0.3 * std::sin(lambda * t), 1e-9);
  EXPECT_NEAR(x[kStateR], 1.5, 1e-12);
}

}  // namespace
}  // namespace aeroid
