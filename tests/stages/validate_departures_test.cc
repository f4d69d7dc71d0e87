// The validation stage's departures (stages/validate_totals.cc): a maneuver
// whose identified simulation leaves the flown trajectory (alpha or beta more
// than 5 deg off, the airspeed more than 10 %) is listed with the channel and
// time it first left, that channel's largest error and what is known about
// why; one that stays inside is not. Hand-made histories, so every figure is
// known exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "core/units.h"
#include "stages/validate_internal.h"

namespace aeroid {
namespace {

// Channels airspeed, alpha, q; 11 samples at 1 s; measured constant.
ManeuverValidation Case(const std::string& id, bool held_out, double mach) {
  ManeuverValidation m;
  m.id = id;
  m.type = "doublet";
  m.held_out = held_out;
  m.mach = mach;
  m.altitude = 3000.0;
  m.mach_bin = mach < 0.5 ? "0.3-0.5" : "0.5-0.7";
  m.altitude_bin = "3000-6000 m";
  m.alpha_min = 0.0;
  m.alpha_max = 0.1;
  m.time = Eigen::VectorXd::LinSpaced(11, 0.0, 10.0);
  m.measured.resize(3, 11);
  m.measured.row(0).setConstant(150.0);
  m.measured.row(1).setConstant(0.05);
  m.measured.row(2).setZero();
  m.runs.resize(2);
  for (ModelRun& r : m.runs) r.simulated = m.measured;
  return m;
}

ValidateSummary Summary() {
  ValidateSummary s;
  s.models = {"a priori", "identified"};
  s.channels = {"airspeed", "alpha", "q"};
  s.units = {"m/s", "rad", "rad/s"};
  s.weights = {0.25, 0.001, 0.001};
  return s;
}

TEST(ValidateDepartures, ListWhereAndWhenTheIdentifiedSimulationLeftTheTrajectoryAndWhy) {
  ValidateSummary s = Summary();
  // Training, stays inside: alpha 4.9 deg off, airspeed 9.9 % off, q far off
  // (q is not watched).
  ManeuverValidation inside = Case("m1_inside", false, 0.4);
  inside.runs[1].simulated.row(1).array() += 4.9 * kDegToRad;
  inside.runs[1].simulated.row(0).array() *= 1.099;
  inside.runs[1].simulated.row(2).setConstant(1.0);
  // Held out at an untrained condition: alpha 4.8 deg off at t = 6 s, 5.6 at 7 s
  // (it leaves there) and 8 at the end;
  // the a priori simulation diverged.
  ManeuverValidation left = Case("m2_left", true, 0.6);
  for (int i = 6; i < 11; ++i) left.runs[1].simulated(1, i) += (4.0 + 0.8 * (i - 5)) * kDegToRad;
  left.runs[0].diverged = true;
  left.runs[0].simulated.resize(0, 0);
  // Held out at a trained condition: the airspeed leaves first (t = 3 s,
  // 20 m/s), the a priori one stays on the trajectory.
  ManeuverValidation speed = Case("m3_speed", true, 0.4);
  speed.runs[1].simulated(0, 3) += 20.0;
  speed.runs[1].simulated(1, 4) += 6.0 * kDegToRad;
  s.maneuvers = {inside, left, speed};
  s.held_out = 2, s.training = 1;

  FindDepartures(&s);
  ASSERT_EQ(s.departures.size(), 2u);
  const Departure& a = s.departures[0];
  EXPECT_EQ(a.maneuver, "m2_left");
  EXPECT_TRUE(a.held_out);
  EXPECT_EQ(a.channel, "alpha");
  EXPECT_DOUBLE_EQ(a.time_s, 7.0);
  EXPECT_NEAR(a.largest_error, 8.0 * kDegToRad, 1e-12);
  EXPECT_NE(a.why.find("a priori model's simulation diverged"), std::string::npos) << a.why;
  EXPECT_NE(a.why.find("no training maneuver's bin"), std::string::npos) << a.why;
  const Departure& b = s.departures[1];
  EXPECT_EQ(b.maneuver, "m3_speed");
  EXPECT_EQ(b.channel, "airspeed");
  EXPECT_DOUBLE_EQ(b.time_s, 3.0);
  EXPECT_NEAR(b.largest_error, 20.0, 1e-12);
  EXPECT_NE(b.why.find("a priori model stayed on the trajectory"), std::string::npos) << b.why;
  EXPECT_EQ(b.why.find("bin"), std::string::npos) << b.why;

  const std::string report = s.BriefReport(false);
  EXPECT_NE(report.find("on 2 of 2 held-out and 0 of 1 training maneuvers"), std::string::npos)
      << report;
  EXPECT_NE(report.find("m2_left (held out): alpha from 7.0 s, up to 0.14 rad (8.0 deg)"),
            std::string::npos)
      << report;
}

}  // namespace
}  // namespace aeroid
