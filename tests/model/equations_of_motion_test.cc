// The 6-DOF equations against closed-form rigid-body cases, and their exact
// Jacobian against central differences, on the analytic test aircraft.
#include "model/equations_of_motion.h"

#include <array>
#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "core/numeric_diff.h"
#include "model/test_aircraft.h"

namespace aeroid {
namespace {

using testing::MakeAnalyticModel;
using testing::MakeTestAircraft;

// Six constant outputs, whatever the input.
struct ConstFn {
  std::array<double, 6> c{};
  template <typename T>
  void operator()(const T* x, T* y) const {
    for (int i = 0; i < 6; ++i) y[i] = T(c[i]) + T(0.0) * x[0];
  }
};
const std::vector<std::string> kOut = {"a", "b", "c", "d", "e", "f"};

// An aircraft with no forces at all (aero coefficients identically zero).
Aircraft MakeForceFreeAircraft(double ixz) {
  Aircraft ac;
  ac.geometry = {20.0, 10.0, 2.0, Eigen::Vector3d::Zero()};
  ac.mass = MassProperties::FromComponents(1000.0, 2000.0, 5000.0, 6000.0, ixz);
  ac.baseline = BindModel(MakeAnalyticModel({"alpha"}, kOut, ConstFn{}), {}, kOut, "zero", &ac);
  return ac;
}

StateVector GeneralState() {
  RigidBodyState s;
  s.vel_body = {140.0, 6.0, 12.0};
  s.omega_body = {0.12, -0.05, 0.08};
  s.euler = {0.3, 0.1, 1.2};
  s.pos_ned = {100.0, -50.0, -3200.0};
  return s.ToVector();
}

TEST(EquationsOfMotion, ForceFreeBodyFallsWithGravityAndMovesAlongItsVelocity) {
  const Aircraft ac = MakeForceFreeAircraft(0.0);
  RigidBodyState s;
  s.vel_body = {100.0, 0.0, 0.0};
  s.euler = {0.2, 0.3, 0.4};
  s.pos_ned.z() = -1000.0;
  const StateVector xdot = StateDerivative(ac, s.ToVector(), InputVector());
  const double g = kAtmosphereG0;
  EXPECT_NEAR(xdot[kStateU], -g * std::sin(0.3), 1e-12);
  EXPECT_NEAR(xdot[kStateV], g * std::sin(0.2) * std::cos(0.3), 1e-12);
  EXPECT_NEAR(xdot[kStateW], g * std::cos(0.2) * std::cos(0.3), 1e-12);
  // Body x axis in NED: (cos th cos psi, cos th sin psi, -sin th).
  EXPECT_NEAR(xdot[kStateNorth], 100.0 * std::cos(0.3) * std::cos(0.4), 1e-12);
  EXPECT_NEAR(xdot[kStateEast], 100.0 * std::cos(0.3) * std::sin(0.4), 1e-12);
  EXPECT_NEAR(xdot[kStateDown], -100.0 * std::sin(0.3), 1e-12);  // climbing
}

TEST(EquationsOfMotion, TorqueFreeRatesFollowEulersEquations) {
  const Aircraft ac = MakeForceFreeAircraft(0.0);
  RigidBodyState s;
  s.vel_body = {100.0, 0.0, 0.0};
  s.omega_body = {0.3, -0.2, 0.5};
  const StateVector xdot = StateDerivative(ac, s.ToVector(), InputVector());
  const double p = 0.3, q = -0.2, r = 0.5, ixx = 2000, iyy = 5000, izz = 6000;
  EXPECT_NEAR(xdot[kStateP], (iyy - izz) * q * r / ixx, 1e-12);
  EXPECT_NEAR(xdot[kStateQ], (izz - ixx) * r * p / iyy, 1e-12);
  EXPECT_NEAR(xdot[kStateR], (ixx - iyy) * p * q / izz, 1e-12);
}

TEST(EquationsOfMotion, ProductOfInertiaCouplesRollAndYaw) {
  const Aircraft ac = MakeForceFreeAircraft(400.0);
  RigidBodyState s;
  s.vel_body = {100.0, 0.0, 0.0};
  s.omega_body = {0.0, 0.4, 0.0};  // pure pitch: omega x I omega = (Ixz q^2 ... )
  const StateVector xdot = StateDerivative(ac, s.ToVector(), InputVector());
  // I omega = (-Ixz*0, Iyy q, 0) -> omega x I omega = 0 for pure q: no coupling.
  EXPECT_NEAR(xdot[kStateP], 0.0, 1e-14);
  s.omega_body = {0.2, 0.0, 0.0};  // pure roll: I w = (Ixx p, 0, -Ixz p); w x Iw = (0, Ixz p^2, 0)
  const StateVector xdot2 = StateDerivative(ac, s.ToVector(), InputVector());
  EXPECT_NEAR(xdot2[kStateQ], -400.0 * 0.04 / 5000.0, 1e-14);
  EXPECT_NEAR(xdot2[kStateR], 0.0, 1e-14);
}

TEST(EquationsOfMotion, StabilityAxisLiftActsPerpendicularToTheAirspeed) {
  Aircraft ac = MakeForceFreeAircraft(0.0);
  const ConstFn lift{{0.0, 0.0, 0.8, 0.05, 0.0, 0.0}};  // CL = 0.8, Cl_stab = 0.05
  ac.baseline = BindModel(MakeAnalyticModel({"alpha"}, kOut, lift), {}, kOut, "lift", &ac);
  ac.baseline_axes = CoefficientAxes::kStability;
  const double alpha = 0.2, v = 120.0;
  RigidBodyState s;
  s.vel_body = VelocityFromAirAngles(v, alpha, 0.0);
  s.pos_ned.z() = -2000.0;
  DynamicsOutputs out_values;
  StateDerivative(ac, s.ToVector(), InputVector(), &out_values);
  const double qs = 0.5 * StandardAtmosphere(2000.0).density * v * v * 20.0;
  EXPECT_NEAR(out_values.aero_force_body.x(), qs * 0.8 * std::sin(alpha), 1e-9);
  EXPECT_NEAR(out_values.aero_force_body.z(), -qs * 0.8 * std::cos(alpha), 1e-9);
  EXPECT_NEAR(out_values.aero_force_body.dot(s.vel_body), 0.0, 1e-6);
  EXPECT_NEAR(out_values.aero_moment_body.x(), qs * 10.0 * 0.05 * std::cos(alpha), 1e-9);
  EXPECT_NEAR(out_values.aero_moment_body.z(), qs * 10.0 * 0.05 * std::sin(alpha), 1e-9);
}

TEST(EquationsOfMotion, MomentReferenceOffsetTransfersTheForce) {
  Aircraft ac = MakeForceFreeAircraft(0.0);
  const ConstFn normal_force{{0.0, 0.0, -0.5, 0.0, 0.0, 0.0}};
  ac.baseline = BindModel(MakeAnalyticModel({"alpha"}, kOut, normal_force), {}, kOut, "n", &ac);
  ac.geometry.aero_reference_rel_cg_m = {1.5, 0.0, 0.0};  // reference ahead of the CG
  RigidBodyState s;
  s.vel_body = {100.0, 0.0, 0.0};
  DynamicsOutputs o;
  const StateVector xdot = StateDerivative(ac, s.ToVector(), InputVector(), &o);
  // Upward force ahead of the CG pitches the nose up: M = -x Fz > 0.
  EXPECT_GT(o.aero_moment_body.y(), 0.0);
  EXPECT_NEAR(o.aero_moment_body.y(), -1.5 * o.aero_force_body.z(), 1e-9);
  EXPECT_NEAR(xdot[kStateQ], o.aero_moment_body.y() / 5000.0, 1e-12);
  EXPECT_NEAR(o.specific_force_body.z(), o.aero_force_body.z() / 1000.0, 1e-12);
}

TEST(EquationsOfMotion, MeasuredThrustActsAlongTheEngineAxisScaledByKe) {
  Aircraft ac = MakeForceFreeAircraft(0.0);
  ac.engine.kind = EngineModel::Kind::kMeasuredThrust;
  ac.engine.thrust_input = ac.AddInput("thrust", 0.0);
  ac.engine.thrust_axis_body = Eigen::Vector3d(std::cos(0.05), 0.0, -std::sin(0.05));
  ac.engine.thrust_point_rel_cg_m = {-5.0, 0.0, 0.2};
  ac.engine_scale = 0.9;
  RigidBodyState s;
  s.vel_body = {100.0, 0.0, 0.0};
  InputVector u(1);
  u << 20000.0;
  DynamicsOutputs o;
  StateDerivative(ac, s.ToVector(), u, &o);
  EXPECT_NEAR(o.specific_force_body.x(), 0.9 * 20000.0 * std::cos(0.05) / 1000.0, 1e-12);
  const Eigen::Vector3d f = 20000.0 * ac.engine.thrust_axis_body;
  EXPECT_LT((o.engine_moment_body - Eigen::Vector3d(-5.0, 0.0, 0.2).cross(f)).norm(), 1e-9);
}

TEST(EquationsOfMotion, JacobianMatchesCentralDifferencesInEveryColumn) {
  Aircraft ac = MakeTestAircraft();
  ac.wind_ned = {5.0, -3.0, 0.5};
  ac.AddInput("temperature", 0.0);
  ac.engine_scale = 0.85;
  const StateVector x0 = GeneralState();
  InputVector u0(ac.num_inputs());
  u0 << -0.04, 0.02, -0.01, 0.6, 265.0;
  const int nu = ac.num_inputs();
  DynamicsJacobian jac;
  const StateVector xdot = StateDerivativeWithJacobian(ac, x0, u0, &jac);
  EXPECT_LT((xdot - StateDerivative(ac, x0, u0)).norm(), 1e-12 * xdot.norm());

  Eigen::VectorXd z0(kStateSize + nu + 7);
  z0 << x0, u0, ac.engine_scale, Eigen::VectorXd::Zero(6);
  auto f = [&](const Eigen::VectorXd& z) {
    Aircraft a = ac;
    a.engine_scale = z[kStateSize + nu];
    // The coefficient offsets enter as a constant increment model.
    ConstFn dc;
    for (int i = 0; i < 6; ++i) dc.c[i] = z[kStateSize + nu + 1 + i];
    a.increment = BindModel(MakeAnalyticModel({"alpha"}, kOut, dc), {}, kOut, "dc", &a);
    DynamicsOutputs o;
    const StateVector d = StateDerivative(a, z.head<kStateSize>(), z.segment(kStateSize, nu), &o);
    Eigen::VectorXd r(DynamicsJacobian::kRows);
    r << d, o.specific_force_body;
    return r;
  };
  const Eigen::MatrixXd numeric = CentralDifferenceJacobian(f, z0);
  EXPECT_LT(MaxRelativeError(jac.matrix, numeric), 2e-6) << "analytic:\n"
                                                         << jac.matrix << "\nnumeric:\n"
                                                         << numeric;
  // The blocks address the columns they name.
  EXPECT_EQ(jac.d_inputs().cols(), nu);
  EXPECT_NEAR(jac.d_engine_scale()(kStateU, 0), numeric(kStateU, kStateSize + nu), 1e-5);
}

}  // namespace
}  // namespace aeroid
