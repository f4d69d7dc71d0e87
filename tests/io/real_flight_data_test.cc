// Every real data set in ../shared/data/flight read through its example
// channel map (workflows/channel_maps/) into in-memory maneuvers, with checks
// that the values are physically what the data set's README says.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <optional>

#include "core/units.h"
#include "io/channel_map.h"
#include "io/delimited_reader.h"
#include "io/maneuver_builder.h"
#include "io/map_channels.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

std::vector<Maneuver> Read(const std::string& map_name, const std::string& data_path) {
  const ChannelMap map = ReadChannelMap(testing::SourcePath("workflows/channel_maps/" + map_name));
  EXPECT_TRUE(map.Includes(std::filesystem::path(data_path).filename().string()));
  RawFile raw = ReadRawFile(map, data_path);
  std::optional<RawFile> time;
  if (!map.TimeFileFor(data_path).empty())
    time = ReadDelimitedFile(map.TimeFileFor(data_path), map.time_file_format);
  ManeuverInfo base;
  base.id = std::filesystem::path(data_path).stem().string();
  return BuildManeuvers(ApplyChannelMap(map, raw, time ? &*time : nullptr), map, QualityPolicy{},
                        base);
}

int Count(const Maneuver& m, const std::string& check) {
  int n = 0;
  for (const auto& q : m.quality) n += q.check == check;
  return n;
}

TEST(RealFlightData, Hfb320ReadsWithAndWithoutItsHeaderToTheSameValues) {
  AEROID_REQUIRE_SHARED_FILE(plain, "data/flight/hfb320/hfb320_1_10.asc");
  AEROID_REQUIRE_SHARED_FILE(header, "data/flight/hfb320/hfb320_1_10_withHeader.asc");
  auto a = Read("hfb320.toml", plain);
  auto b = Read("hfb320.toml", header);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  const Maneuver& m = a[0];
  EXPECT_EQ(m.num_samples(), 601);
  EXPECT_NEAR(m.info.sample_rate, 10.0, 1e-6);
  EXPECT_NEAR(m.at("airspeed").mean(), 106.0, 5.0);
  EXPECT_NEAR(m.at("az").mean(), -9.8, 0.3);
  EXPECT_NEAR(m.at("airspeed")[0], 106.0321, 1e-9);
  EXPECT_EQ(Count(m, "range"), 0);
  EXPECT_EQ(Count(m, "resampled"), 0);
  for (const auto& [name, x] : m.channels) EXPECT_EQ(x, b[0].at(name)) << name;
}

TEST(RealFlightData, AttasMatManeuversGiveRadiansAndSiAirData) {
  AEROID_REQUIRE_SHARED_FILE(path, "data/flight/attas/fAttasElv1.mat");
  auto ms = Read("attas_mat.toml", path);
  ASSERT_EQ(ms.size(), 1u);
  const Maneuver& m = ms[0];
  EXPECT_EQ(m.num_samples(), 626);
  EXPECT_NEAR(m.info.sample_rate, 25.0, 1e-6);
  // ALCG about 2.3 deg.
  EXPECT_NEAR(m.at("alpha").mean(), 2.33 * kDegToRad, 0.01);
  EXPECT_NEAR(m.at("altitude").mean(), 16007.5 * kFtToM, 1.0);  // HQNH in ft
  EXPECT_NEAR(m.at("static_pressure").mean(), 54921.0, 10.0);   // 549.2 hPa
  EXPECT_NEAR(m.at("calibrated_airspeed").mean(), 196.26 * kKnotToMps, 0.1);
  EXPECT_NEAR(m.at("az").mean(), -9.67, 0.05);
  // delta_a = (DAIL_R - DAIL_L) / 2 at the first sample: (0.48379 + 0.1916) / 2 deg.
  EXPECT_NEAR(m.at("delta_a")[0], 0.5 * (0.48379 + 0.1916) * kDegToRad, 1e-9);
  EXPECT_NEAR(m.sensors.at("alpha_vane").position_body.x(), 13.080, 1e-12);
  EXPECT_NEAR(m.sensors.at("accelerometer").position_body.y(), 0.886, 1e-12);
  EXPECT_EQ(Count(m, "range"), 0);
}

TEST(RealFlightData, AttasAileronRecordKeepsItsMidRecordStartTime) {
  AEROID_REQUIRE_SHARED_FILE(path, "data/flight/attas/fAttasAil1.mat");
  auto ms = Read("attas_mat.toml", path);
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_NEAR(ms[0].info.start_time, 50.08, 1e-9);
  EXPECT_DOUBLE_EQ(ms[0].time[0], 0.0);
  EXPECT_EQ(ms[0].num_samples(), 751);
}

TEST(RealFlightData, AttasStallFilesAgreeDespiteTheirDifferentUnits) {
  AEROID_REQUIRE_SHARED_FILE(q1, "data/flight/attas/fAttas_qst01_withHeader.asc");
  AEROID_REQUIRE_SHARED_FILE(q2, "data/flight/attas/fAttas_qst02.asc");
  auto a = Read("attas_qst01.toml", q1);
  auto b = Read("attas_qst02.toml", q2);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(a[0].num_samples(), 3001);
  EXPECT_EQ(b[0].num_samples(), 2051);
  for (const Maneuver* m : {&a[0], &b[0]}) {
    // A quasi-steady stall: alpha from about 5 to 16 deg, in radians.
    EXPECT_GT(m->at("alpha").maxCoeff(), 14.0 * kDegToRad);
    EXPECT_LT(m->at("alpha").maxCoeff(), 17.0 * kDegToRad);
    EXPECT_NEAR(m->at("altitude").mean(), 5200.0, 300.0);
    EXPECT_NEAR(m->at("static_pressure").mean(), 52500.0, 2500.0);
    EXPECT_LT(m->at("q").cwiseAbs().maxCoeff(), 0.3);  // rad/s: 8.4 deg/s at most
    EXPECT_EQ(Count(*m, "range"), 0) << m->info.id;
  }
}

TEST(RealFlightData, TwinOtterFdataConvertsEnglishUnits) {
  AEROID_REQUIRE_SHARED_FILE(path, "data/flight/sidpac/totter_lon_020213f1_017.mat");
  auto ms = Read("sidpac_totter_fdata.toml", path);
  ASSERT_EQ(ms.size(), 1u);
  const Maneuver& m = ms[0];
  EXPECT_EQ(m.num_samples(), 301);
  EXPECT_NEAR(m.info.sample_rate, 50.0, 0.01);
  EXPECT_NEAR(m.at("airspeed").mean(), 240.325 * kFtToM, 0.01);
  EXPECT_NEAR(m.at("az").mean(), -1.00257 * kStandardGravity, 0.01);
  EXPECT_NEAR(m.at("mass")[0], 339.678 * kSlugToKg, 0.01);
  EXPECT_NEAR(m.at("qbar").mean(), 57.7696 * kLbfToN / (kFtToM * kFtToM), 1.0);
  EXPECT_EQ(Count(m, "range"), 0);
}

TEST(RealFlightData, TwinOtterVectorsFileBroadcastsItsScalarMass) {
  AEROID_REQUIRE_SHARED_FILE(path, "data/flight/sidpac/totter_lon_data.mat");
  auto ms = Read("sidpac_totter_vectors.toml", path);
  ASSERT_EQ(ms.size(), 1u);
  const Maneuver& m = ms[0];
  EXPECT_EQ(m.num_samples(), 1200);
  EXPECT_NEAR(m.info.sample_rate, 100.0, 1e-6);
  EXPECT_NEAR(m.at("mass")[1199], 323.783 * kSlugToKg, 0.01);
  EXPECT_NEAR(m.at("alpha").mean(), 6.84368 * kDegToRad, 1e-4);
  EXPECT_NEAR(*m.info.mach, 0.139457, 1e-5);
}

TEST(RealFlightData, HarvLongitudinalTakesTimeFromItsOwnFileAndReportsTheSentinel) {
  AEROID_REQUIRE_SHARED_FILE(path, "data/flight/sidpac/harv_lon_fdata_250h.asc");
  auto ms = Read("sidpac_harv_asc.toml", path);
  ASSERT_EQ(ms.size(), 1u);
  const Maneuver& m = ms[0];
  EXPECT_EQ(m.num_samples(), 701);
  EXPECT_NEAR(m.info.sample_rate, 50.0, 1e-3);
  EXPECT_DOUBLE_EQ(m.info.start_time, 0.0);  // from harv_lon_t.asc, not the time of day
  EXPECT_NEAR(m.at("alpha").mean(), 20.0553 * kDegToRad, 1e-4);
  EXPECT_NEAR(m.at("mass")[0], 34366.07 * 0.45359237, 0.01);
  bool sentinel_reported = false;
  for (const auto& q : m.quality)
    sentinel_reported |= q.check == "sentinel" && q.samples == 701 &&
                         q.message.find("column 47") != std::string::npos;
  EXPECT_TRUE(sentinel_reported);
  // Not silently used: no channel holds a value anywhere near the sentinel.
  for (const auto& [name, x] : m.channels) EXPECT_LT(x.cwiseAbs().maxCoeff(), 1e30) << name;
}

TEST(RealFlightData, HarvSentinelColumnMappedToAChannelIsDroppedNotUsed) {
  AEROID_REQUIRE_SHARED_FILE(path, "data/flight/sidpac/harv_lon_fdata_250h.asc");
  ChannelMap map =
      ReadChannelMap(testing::SourcePath("workflows/channel_maps/sidpac_harv_asc.toml"));
  for (auto& c : map.channels)
    if (c.channel == "thrust") c.terms = {{ColumnRef{"", 46, ""}, 1.0}};  // column 47
  RawFile raw = ReadRawFile(map, path);
  RawFile time = ReadDelimitedFile(map.TimeFileFor(path), map.time_file_format);
  auto ms = BuildManeuvers(ApplyChannelMap(map, raw, &time), map, QualityPolicy{}, ManeuverInfo{});
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_FALSE(ms[0].has("thrust"));
  EXPECT_EQ(Count(ms[0], "dropped"), 1);
}

TEST(RealFlightData, HarvLateralJitteredIntervalsAreResampledAndSaidSo) {
  AEROID_REQUIRE_SHARED_FILE(path, "data/flight/sidpac/harv_lat_fdata_342l.asc");
  auto ms = Read("sidpac_harv_asc.toml", path);
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_EQ(Count(ms[0], "resampled"), 1);
  EXPECT_NEAR(ms[0].info.sample_rate, 40.0, 0.1);
  EXPECT_NEAR(ms[0].time[ms[0].num_samples() - 1], 27.9, 0.2);
}

TEST(RealFlightData, HarvMatFileReadsTheSameLayout) {
  AEROID_REQUIRE_SHARED_FILE(path, "data/flight/sidpac/dcmp_lon_example.mat");
  auto ms = Read("sidpac_harv_mat.toml", path);
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_EQ(ms[0].num_samples(), 701);
  EXPECT_NEAR(ms[0].at("alpha").mean(), 18.8614 * kDegToRad, 1e-4);
  EXPECT_NEAR(ms[0].at("az").mean(), -0.901887 * kStandardGravity, 1e-3);
}

}  // namespace
}  // namespace aeroid
