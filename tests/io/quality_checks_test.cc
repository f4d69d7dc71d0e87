// Ingest quality checks: time order, missing values, gaps (split, bridge,
// fail), resampling and range flags, on small hand-made series.
#include "io/quality_checks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.h"
#include "io/maneuver_builder.h"

namespace aeroid {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ChannelMap Map() {
  return ParseChannelMap(
      "aircraft='x'\n[time]\ncolumn=1\nunit='s'\n[[channel]]\nname='q'\ncolumn=2\nunit='rad/s'\n"
      "required=true\n[[channel]]\nname='alpha'\ncolumn=3\nunit='rad'\n",
      "map.toml");
}

RawSeries Series(int n, double dt) {
  RawSeries s;
  s.source = s.time_source = "f.csv";
  for (int i = 0; i < n; ++i) {
    s.time.push_back(i * dt);
    s.time_lines.push_back(i + 2);
    s.channels["q"].push_back(0.01 * i);
    s.channels["alpha"].push_back(0.1);
  }
  return s;
}

bool Has(const std::vector<QualityIssue>& q, const std::string& check) {
  for (const auto& i : q)
    if (i.check == check) return true;
  return false;
}

TEST(QualityChecks, RefusesTimeThatDoesNotIncreaseNamingTheLine) {
  RawSeries s = Series(10, 0.1);
  s.time[6] = s.time[5];
  try {
    CheckTimeIncreasing(s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("f.csv:8 (time)"), std::string::npos) << e.what();
  }
}

TEST(QualityChecks, FillsAShortMissingRunByInterpolationAndReportsIt) {
  RawSeries s = Series(10, 0.1);
  s.channels["q"][4] = s.channels["q"][5] = kNaN;
  RepairMissingValues(Map(), QualityPolicy{}, &s);
  EXPECT_NEAR(s.channels["q"][4], 0.04, 1e-12);
  EXPECT_NEAR(s.channels["q"][5], 0.05, 1e-12);
  EXPECT_TRUE(Has(s.issues, "filled"));
}

TEST(QualityChecks, FailsARequiredChannelWithALongMissingRunAndDropsAnOptionalOne) {
  RawSeries s = Series(20, 0.1);
  for (int i = 3; i < 12; ++i) s.channels["alpha"][i] = kNaN;
  RepairMissingValues(Map(), QualityPolicy{}, &s);
  EXPECT_FALSE(s.channels.count("alpha"));
  EXPECT_TRUE(Has(s.issues, "dropped"));

  RawSeries r = Series(20, 0.1);
  for (int i = 3; i < 12; ++i) r.channels["q"][i] = kNaN;
  try {
    RepairMissingValues(Map(), QualityPolicy{}, &r);
    FAIL();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("channel 'q'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("f.csv:5"), std::string::npos) << msg;
  }
}

TEST(QualityChecks, SplitsAtAGapAndNamesThePieces) {
  RawSeries s = Series(100, 0.05);
  for (int i = 50; i < 100; ++i) s.time[i] += 2.0;
  ManeuverInfo base;
  base.id = "m1";
  std::vector<Maneuver> ms = BuildManeuvers(s, Map(), QualityPolicy{}, base);
  ASSERT_EQ(ms.size(), 2u);
  EXPECT_EQ(ms[0].info.id, "m1_part1");
  EXPECT_EQ(ms[1].info.id, "m1_part2");
  EXPECT_EQ(ms[0].num_samples(), 50);
  EXPECT_NEAR(ms[1].info.start_time, 4.5, 1e-12);
  EXPECT_NEAR(ms[0].info.sample_rate, 20.0, 1e-9);
  EXPECT_TRUE(Has(ms[0].quality, "gap"));
}

TEST(QualityChecks, BridgesAGapWhenAskedAndFailsWhenTold) {
  RawSeries s = Series(100, 0.05);
  for (int i = 50; i < 100; ++i) s.time[i] += 0.5;
  QualityPolicy p;
  p.gap_policy = GapPolicy::kInterpolate;
  std::vector<Maneuver> ms = BuildManeuvers(s, Map(), p, ManeuverInfo{});
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_EQ(ms[0].num_samples(), 110);
  EXPECT_TRUE(Has(ms[0].quality, "resampled"));
  p.gap_policy = GapPolicy::kFail;
  EXPECT_THROW(BuildManeuvers(s, Map(), p, ManeuverInfo{}), InputError);
}

TEST(QualityChecks, ResamplesJitteredTimesOntoTheMeanRate) {
  RawSeries s = Series(401, 0.025);
  for (int i = 1; i < 400; ++i) s.time[i] += (i % 2 ? 1.2e-4 : -1.2e-4);
  for (int i = 0; i < 401; ++i) s.channels["q"][i] = 2.0 * s.time[i];
  std::vector<Maneuver> ms = BuildManeuvers(s, Map(), QualityPolicy{}, ManeuverInfo{});
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_TRUE(Has(ms[0].quality, "resampled"));
  EXPECT_NEAR(ms[0].info.sample_rate, 40.0, 1e-9);
  EXPECT_EQ(ms[0].num_samples(), 401);
  for (int k = 0; k < 401; ++k) EXPECT_NEAR(ms[0].at("q")[k], 2.0 * ms[0].time[k], 1e-12);
}

TEST(QualityChecks, KeepsUniformTimesWithoutResampling) {
  std::vector<Maneuver> ms =
      BuildManeuvers(Series(50, 0.1), Map(), QualityPolicy{}, ManeuverInfo{});
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_FALSE(Has(ms[0].quality, "resampled"));
  EXPECT_DOUBLE_EQ(ms[0].at("q")[7], 0.07);
}

TEST(QualityChecks, FlagsImplausibleValuesWithoutRemovingThem) {
  RawSeries s = Series(50, 0.1);
  s.channels["alpha"][10] = 12.0;  // 12 rad: degrees given as radians
  std::vector<Maneuver> ms = BuildManeuvers(s, Map(), QualityPolicy{}, ManeuverInfo{});
  EXPECT_TRUE(Has(ms[0].quality, "range"));
  EXPECT_DOUBLE_EQ(ms[0].at("alpha")[10], 12.0);
}

}  // namespace
}  // namespace aeroid
