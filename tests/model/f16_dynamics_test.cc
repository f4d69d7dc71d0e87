// The F-16 of workflows/aircraft/f16.toml on NASA's DAVE-ML files: the config
// loads with the file's mass properties, the exact Jacobian of the 6-DOF
// equations matches central differences, and trim finds steady flight across
// the subsonic envelope with every residual acceleration below 1e-8.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/numeric_diff.h"
#include "core/units.h"
#include "model/aircraft_config.h"
#include "model/equations_of_motion.h"
#include "model/trim.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

constexpr double kSlugFt2ToKgM2 = kSlugToKg * kFtToM * kFtToM;

Aircraft LoadF16() {
  return LoadAircraftConfig(testing::SourcePath("workflows/aircraft/f16.toml"));
}

TEST(F16Dynamics, ConfigLoadsTheInertiaFileAndBindsEveryModelInput) {
  AEROID_REQUIRE_SHARED_FILE(aero, "data/daveml/F16_aero.dml");
  const Aircraft f16 = LoadF16();
  EXPECT_NEAR(f16.mass.mass_kg, 637.1595 * kSlugToKg, 1e-6);
  EXPECT_NEAR(f16.mass.inertia_body(0, 0), 9496.0 * kSlugFt2ToKgM2, 1e-6);
  EXPECT_NEAR(f16.mass.inertia_body(1, 1), 55814.0 * kSlugFt2ToKgM2, 1e-6);
  EXPECT_NEAR(f16.mass.inertia_body(2, 2), 63100.0 * kSlugFt2ToKgM2, 1e-6);
  EXPECT_NEAR(f16.mass.inertia_body(0, 2), -982.0 * kSlugFt2ToKgM2, 1e-6);
  EXPECT_NEAR(f16.geometry.wing_area_m2, 300.0 * kFtToM * kFtToM, 1e-4);
  EXPECT_LT(f16.geometry.aero_reference_rel_cg_m.norm(), 1e-12);  // CG at the 35 % reference
  EXPECT_EQ(f16.num_inputs(), 4);
  EXPECT_GE(f16.InputIndex("power_lever"), 0);
  EXPECT_EQ(f16.engine.kind, EngineModel::Kind::kModel);
}

TEST(F16Dynamics, JacobianMatchesCentralDifferences) {
  AEROID_REQUIRE_SHARED_FILE(aero, "data/daveml/F16_aero.dml");
  const Aircraft f16 = LoadF16();
  RigidBodyState s;
  s.vel_body = {170.0, 4.0, 15.0};
  s.omega_body = {0.1, 0.05, -0.03};
  s.euler = {0.2, 0.08, 0.5};
  s.pos_ned.z() = -4200.0;
  InputVector u(4);
  u << -0.03, 0.02, 0.015, 0.42;  // inside table cells, away from breakpoints
  DynamicsJacobian jac;
  StateDerivativeWithJacobian(f16, s.ToVector(), u, &jac);
  const int nu = f16.num_inputs();
  auto f = [&](const Eigen::VectorXd& z) {
    Aircraft a = f16;
    a.engine_scale = z[kStateSize + nu];
    DynamicsOutputs o;
    const StateVector d = StateDerivative(a, z.head<kStateSize>(), z.segment(kStateSize, nu), &o);
    Eigen::VectorXd r(DynamicsJacobian::kRows);
    r << d, o.specific_force_body;
    return r;
  };
  Eigen::VectorXd z0(kStateSize + nu + 1);
  z0 << s.ToVector(), u, 1.0;
  const Eigen::MatrixXd numeric = CentralDifferenceJacobian(f, z0, 1e-7);
  EXPECT_LT(MaxRelativeError(jac.matrix.leftCols(kStateSize + nu + 1), numeric), 1e-5)
      << "analytic:\n"
      << jac.matrix << "\nnumeric:\n"
      << numeric;
}

TEST(F16Dynamics, TrimsLevelFlightAcrossTheSubsonicEnvelope) {
  AEROID_REQUIRE_SHARED_FILE(aero, "data/daveml/F16_aero.dml");
  const Aircraft f16 = LoadF16();
  struct Point {
    double h, v;
  };
  const Point points[] = {{0, 100},    {0, 150},    {0, 250},    {3000, 120}, {3000, 150},
                          {3000, 250}, {6000, 150}, {6000, 250}, {9000, 180}, {9000, 250}};
  for (const Point& p : points) {
    TrimOptions o;
    o.altitude_m = p.h;
    o.airspeed_mps = p.v;
    const TrimResult t = Trim(f16, o);
    SCOPED_TRACE(t.BriefReport(f16));
    ASSERT_TRUE(t.converged);
    EXPECT_TRUE(t.within_limits);
    for (int i = kStateU; i <= kStateR; ++i) EXPECT_LT(std::abs(t.state_derivative[i]), 1e-8);
    EXPECT_LT(std::abs(t.state_derivative[kStateDown]), 1e-8);
    EXPECT_GT(t.alpha, -5.0 * kDegToRad);
    EXPECT_LT(t.alpha, 30.0 * kDegToRad);
    EXPECT_NEAR(t.outputs.specific_force_body.norm(), f16.gravity_mps2, 1e-7);
  }
}

TEST(F16Dynamics, TrimMatchesStevensAndLewisAt502FeetPerSecond) {
  // Stevens & Lewis (2003), Table 3.6-3: sea level, 502 ft/s, CG at 0.35 cbar:
  // alpha 2.1 deg, elevator -0.76 deg (their engine differs; thrust does not
  // enter these two much).
  AEROID_REQUIRE_SHARED_FILE(aero, "data/daveml/F16_aero.dml");
  const Aircraft f16 = LoadF16();
  TrimOptions o;
  o.altitude_m = 0.0;
  o.airspeed_mps = 502.0 * kFtToM;
  const TrimResult t = Trim(f16, o);
  ASSERT_TRUE(t.converged) << t.BriefReport(f16);
  EXPECT_NEAR(t.alpha / kDegToRad, 2.1, 0.3) << t.BriefReport(f16);
  EXPECT_NEAR(t.inputs[f16.InputIndex("delta_e")] / kDegToRad, -0.76, 0.5) << t.BriefReport(f16);
}

TEST(F16Dynamics, TrimsACoordinatedTurnAndASteadySideslip) {
  AEROID_REQUIRE_SHARED_FILE(aero, "data/daveml/F16_aero.dml");
  const Aircraft f16 = LoadF16();
  TrimOptions turn;
  turn.altitude_m = 3000.0;
  turn.airspeed_mps = 180.0;
  turn.turn_rate_rad_s = 5.0 * kDegToRad;
  const TrimResult t = Trim(f16, turn);
  ASSERT_TRUE(t.converged) << t.BriefReport(f16);
  EXPECT_NEAR(t.state_derivative[kStatePsi], turn.turn_rate_rad_s, 1e-12);
  EXPECT_NEAR(t.outputs.specific_force_body.y(), 0.0, 1e-8);
  const double n = std::hypot(1.0, 180.0 * turn.turn_rate_rad_s / f16.gravity_mps2);
  EXPECT_NEAR(t.outputs.specific_force_body.norm(), f16.gravity_mps2 * n, 1e-7);

  TrimOptions slip;
  slip.sideslip_rad = 3.0 * kDegToRad;
  const TrimResult s = Trim(f16, slip);
  ASSERT_TRUE(s.converged) << s.BriefReport(f16);
  EXPECT_TRUE(s.within_limits) << s.BriefReport(f16);
  for (int i = kStateU; i <= kStateR; ++i) EXPECT_LT(std::abs(s.state_derivative[i]), 1e-8);
}

TEST(F16Dynamics, ConfigErrorsNameTheFileAndTheProblem) {
  AEROID_REQUIRE_SHARED_FILE(aero, "data/daveml/F16_aero.dml");
  const std::string dir = testing::ScratchDir();
  auto write = [&](const std::string& text) {
    const std::string p = dir + "/bad.toml";
    std::ofstream(p) << text;
    return p;
  };
  const std::string head =
      "[geometry]\nwing_area_m2 = 27.9\nspan_m = 9.1\nchord_m = 3.45\n"
      "[mass]\nmass_kg = 9000.0\nixx_kg_m2 = 12000.0\niyy_kg_m2 = 75000.0\nizz_kg_m2 = 85000.0\n";
  const std::string outputs =
      "outputs = [\"aeroBodyForceCoefficient_X\", \"aeroBodyForceCoefficient_Y\", "
      "\"aeroBodyForceCoefficient_Z\", \"aeroBodyMomentCoefficient_Roll\", "
      "\"aeroBodyMomentCoefficient_Pitch\", \"aeroBodyMomentCoefficient_Yaw\"]\n";
  const std::string base = "[baseline]\ndaveml = \"" + aero + "\"\n" + outputs;
  try {  // the model's inputs are not named like flight variables: unbound
    LoadAircraftConfig(write(head + base));
    ADD_FAILURE() << "unbound inputs accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unbound"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.toml"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadAircraftConfig(write(head + base +
                                        "[baseline.inputs]\nangleOfAttack = "
                                        "\"alfa\"\n")),
               InputError);
  EXPECT_THROW(LoadAircraftConfig(write(head + "[baseline]\ndaveml = \"missing.dml\"\n" + outputs)),
               InputError);
  EXPECT_THROW(LoadAircraftConfig(write("[geometry]\nwing_area_m2 = -1\n")), InputError);
}

}  // namespace
}  // namespace aeroid
