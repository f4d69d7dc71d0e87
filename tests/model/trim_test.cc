// Trim of the analytic test aircraft: straight and level, steady turns and
// steady sideslips. Every residual acceleration must vanish, and the
// independent checks of a steady flight hold: |specific force| = g straight
// and g sqrt(1 + (V psidot / g)^2) in a level turn; a symmetric aircraft
// trims wings level with its lateral controls at zero.
#include "model/trim.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/units.h"
#include "model/test_aircraft.h"

namespace aeroid {
namespace {

void ExpectSteady(const Aircraft& ac, const TrimResult& t, const TrimOptions& o) {
  ASSERT_TRUE(t.converged) << t.BriefReport(ac);
  for (int i = kStateU; i <= kStateR; ++i) EXPECT_LT(std::abs(t.state_derivative[i]), 1e-8) << i;
  EXPECT_LT(std::abs(t.state_derivative[kStateDown]), 1e-8);
  EXPECT_NEAR(t.state_derivative[kStatePsi], o.turn_rate_rad_s, 1e-12);
  EXPECT_NEAR(t.state_derivative[kStatePhi], 0.0, 1e-12);
  EXPECT_NEAR(t.state_derivative[kStateTheta], 0.0, 1e-12);
  EXPECT_NEAR(t.outputs.flight_condition[FlightVariable::kAirspeed], o.airspeed_mps, 1e-9);
  const double g = ac.gravity_mps2, n = std::hypot(1.0, o.airspeed_mps * o.turn_rate_rad_s / g);
  EXPECT_NEAR(t.outputs.specific_force_body.norm(), g * n, 1e-7);
}

TEST(Trim, FindsStraightLevelFlightWingsLevelWithLateralControlsAtZero) {
  const Aircraft ac = testing::MakeTestAircraft();
  for (double h : {0.0, 3000.0, 8000.0}) {
    for (double v : {120.0, 160.0, 220.0}) {
      TrimOptions o;
      o.altitude_m = h;
      o.airspeed_mps = v;
      const TrimResult t = Trim(ac, o);
      ExpectSteady(ac, t, o);
      EXPECT_NEAR(t.phi, 0.0, 1e-9);
      EXPECT_NEAR(t.inputs[ac.InputIndex("delta_a")], 0.0, 1e-9);
      EXPECT_NEAR(t.inputs[ac.InputIndex("delta_r")], 0.0, 1e-9);
      EXPECT_NEAR(t.theta, t.alpha, 1e-9);  // level: flight path angle zero
      EXPECT_GT(t.inputs[ac.InputIndex("power_lever")], 0.0);
    }
  }
}

TEST(Trim, LowerSpeedNeedsMoreAngleOfAttack) {
  const Aircraft ac = testing::MakeTestAircraft();
  TrimOptions slow, fast;
  slow.airspeed_mps = 120.0;
  fast.airspeed_mps = 200.0;
  EXPECT_GT(Trim(ac, slow).alpha, Trim(ac, fast).alpha);
}

TEST(Trim, FindsACoordinatedSteadyTurn) {
  const Aircraft ac = testing::MakeTestAircraft();
  TrimOptions o;
  o.airspeed_mps = 150.0;
  o.turn_rate_rad_s = 5.0 * kDegToRad;
  const TrimResult t = Trim(ac, o);
  ExpectSteady(ac, t, o);
  EXPECT_NEAR(t.outputs.specific_force_body.y(), 0.0, 1e-9);
  // Coordinated: bank close to atan(V psidot / g).
  EXPECT_NEAR(t.phi, std::atan(150.0 * o.turn_rate_rad_s / ac.gravity_mps2), 0.02);
}

TEST(Trim, HoldsAGivenSideslipWithBankAndCrossControls) {
  const Aircraft ac = testing::MakeTestAircraft();
  TrimOptions o;
  o.sideslip_rad = 3.0 * kDegToRad;
  const TrimResult t = Trim(ac, o);
  ExpectSteady(ac, t, o);
  EXPECT_NEAR(t.outputs.flight_condition[FlightVariable::kBeta], o.sideslip_rad, 1e-12);
  EXPECT_GT(std::abs(t.phi), 1e-3);
  EXPECT_GT(std::abs(t.inputs[ac.InputIndex("delta_r")]), 1e-4);
}

TEST(Trim, RefusesAnUnknownControlChannel) {
  const Aircraft ac = testing::MakeTestAircraft();
  TrimOptions o;
  o.power = "thrust";
  EXPECT_THROW(Trim(ac, o), InputError);
  o = TrimOptions();
  o.airspeed_mps = -3.0;
  EXPECT_THROW(Trim(ac, o), InputError);
}

TEST(Trim, ReportsAControlOutsideItsLimits) {
  Aircraft ac = testing::MakeTestAircraft();
  const int pl = ac.InputIndex("power_lever");
  ac.input_min[pl] = 0.0;
  ac.input_max[pl] = 0.01;
  TrimOptions o;
  const TrimResult t = Trim(ac, o);
  EXPECT_FALSE(t.within_limits);
  EXPECT_NE(t.message.find("power_lever"), std::string::npos);
}

}  // namespace
}  // namespace aeroid
