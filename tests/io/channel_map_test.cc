// Channel maps: parsing, unit checks with file/line/channel, derived channels,
// time files, and applying a map to an in-memory raw file.
#include "io/channel_map.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/units.h"
#include "io/delimited_reader.h"
#include "io/map_channels.h"

namespace aeroid {
namespace {

const char* kMap = R"(aircraft = "Test"
sentinels = [-999.0]
[configuration]
flaps = "up"
[sensors.accelerometer]
position_body = [10.0, 0.0, -5.0]
unit = "in"
[time]
column = "t"
unit = "ms"
[[channel]]
name = "alpha"
column = 2
unit = "deg"
required = true
[[channel]]
name = "delta_a"
terms = [{column = "ar", weight = 0.5}, {column = "al", weight = -0.5}]
unit = "deg"
[[channel]]
name = "az"
column = "an"
unit = "g"
sign = -1
[[channel]]
name = "altitude"
column = "h"
unit = "ft"
scale = 2.0
offset = 100.0
)";

std::string ErrorOf(const std::string& text) {
  try {
    ParseChannelMap(text, "map.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

RawFile TextFile(const std::string& text) {
  RawFile f;
  f.path = "data.csv";
  f.variables.emplace("", ParseDelimited(text, "data.csv", {}));
  return f;
}

TEST(ChannelMap, ReadsChannelsUnitsSensorsAndConfiguration) {
  ChannelMap m = ParseChannelMap(kMap, "map.toml");
  EXPECT_EQ(m.aircraft, "Test");
  EXPECT_EQ(m.configuration.at("flaps"), "up");
  EXPECT_NEAR(m.sensors.at("accelerometer").position_body.x(), 0.254, 1e-12);
  EXPECT_NEAR(m.sensors.at("accelerometer").position_body.z(), -0.127, 1e-12);
  ASSERT_EQ(m.channels.size(), 4u);
  EXPECT_EQ(m.channels[0].channel, "alpha");
  EXPECT_EQ(m.channels[0].terms[0].column.index, 1);
  EXPECT_NEAR(m.channels[0].to_si.scale, kDegToRad, 1e-15);
  EXPECT_TRUE(m.channels[0].required);
  EXPECT_EQ(m.channels[1].terms.size(), 2u);
  EXPECT_EQ(m.channels[0].sentinels, (std::vector<double>{-999.0}));
}

TEST(ChannelMap, AppliesScaleOffsetSignUnitsAndWeightedSums) {
  ChannelMap m = ParseChannelMap(kMap, "map.toml");
  RawFile f = TextFile("t,alpha,al,ar,an,h\n0,2,-1,3,1,10\n50,4,0,0,-999,20\n");
  RawSeries s = ApplyChannelMap(m, f, nullptr);
  ASSERT_EQ(s.size(), 2);
  EXPECT_DOUBLE_EQ(s.time[1], 0.05);  // ms -> s
  EXPECT_NEAR(s.channels.at("alpha")[0], 2 * kDegToRad, 1e-15);
  EXPECT_NEAR(s.channels.at("delta_a")[0], 2 * kDegToRad, 1e-15);  // (3 - (-1)) / 2
  EXPECT_NEAR(s.channels.at("az")[0], -kStandardGravity, 1e-12);
  EXPECT_TRUE(std::isnan(s.channels.at("az")[1]));  // the sentinel
  EXPECT_NEAR(s.channels.at("altitude")[0], (2 * 10 + 100) * kFtToM, 1e-12);
  bool reported = false;
  for (const auto& q : s.issues)
    reported |= q.check == "sentinel" && q.channel == "az" && q.samples == 1;
  EXPECT_TRUE(reported);
}

TEST(ChannelMap, RefusesAWrongDimensionUnitNamingFileLineAndChannel) {
  std::string text = kMap;
  text.replace(text.find("unit = \"deg\""), 12, "unit = \"m/s\"");
  const std::string msg = ErrorOf(text);
  EXPECT_NE(msg.find("map.toml:14"), std::string::npos) << msg;
  EXPECT_NE(msg.find("channel 'alpha'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("m/s"), std::string::npos) << msg;
}

TEST(ChannelMap, RefusesUnknownChannelsKeysSensorsAndBadSigns) {
  EXPECT_NE(ErrorOf("aircraft='x'\n[time]\ncolumn=1\nunit='s'\n[[channel]]\nname='alfa'\ncolumn="
                    "2\nunit='deg'\n")
                .find("not a canonical channel"),
            std::string::npos);
  EXPECT_NE(ErrorOf("aircraft='x'\ncolour='red'\n[time]\ncolumn=1\nunit='s'\n").find("map.toml:2"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf("aircraft='x'\n[sensors.nose]\nposition_body=[0,0,0]\n[time]\ncolumn=1\nunit='s'\n")
          .find("unknown sensor 'nose'"),
      std::string::npos);
  EXPECT_NE(ErrorOf("aircraft='x'\n[time]\ncolumn=1\nunit='s'\n[[channel]]\nname='q'\ncolumn="
                    "2\nunit='deg/s'\nsign=2\n")
                .find("sign must be 1 or -1"),
            std::string::npos);
  EXPECT_NE(ErrorOf("aircraft='x'\nrequired=['beta']\n[time]\ncolumn=1\nunit='s'\n").find("'beta'"),
            std::string::npos);
}

TEST(ChannelMap, NamesTheFileAndChannelWhenARequiredColumnIsMissing) {
  ChannelMap m = ParseChannelMap(kMap, "map.toml");
  m.channels[0].terms[0].column = ColumnRef{"", -1, "ALPHA_X"};
  RawFile f = TextFile("t,alpha,al,ar,an,h\n0,2,-1,3,1,10\n50,4,0,0,1,20\n");
  try {
    ApplyChannelMap(m, f, nullptr);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("data.csv"), std::string::npos) << msg;
    EXPECT_NE(msg.find("channel 'alpha'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("ALPHA_X"), std::string::npos) << msg;
  }
}

TEST(ChannelMap, LeavesOutAMissingOptionalColumnWithAWarning) {
  ChannelMap m = ParseChannelMap(kMap, "map.toml");
  RawFile f = TextFile("t,alpha,al,ar,an\n0,2,-1,3,1\n50,4,0,0,1\n");
  RawSeries s = ApplyChannelMap(m, f, nullptr);
  EXPECT_FALSE(s.channels.count("altitude"));
  ASSERT_FALSE(s.issues.empty());
  EXPECT_EQ(s.issues[0].check, "missing_channel");
}

TEST(ChannelMap, DerivesTheTimeFileNameAndMatVariables) {
  ChannelMap m = ParseChannelMap(
      "aircraft='x'\nvariable='{stem}'\n[time]\nfile_match='^(.*)_fdata_.*$'\nfile_replace='$1_t."
      "asc'\n"
      "column=1\nunit='s'\n[[channel]]\nname='q'\ncolumn=2\nunit='deg/s'\n",
      "map.toml");
  EXPECT_EQ(m.TimeFileFor("/d/harv_lon_fdata_250h.asc"), "/d/harv_lon_t.asc");
  EXPECT_EQ(m.MatVariablesFor("/d/fAttasElv1.mat"), (std::vector<std::string>{"fAttasElv1"}));
  EXPECT_TRUE(GlobMatch("harv_*_fdata_*.asc", "harv_lat_fdata_342l.asc"));
  EXPECT_FALSE(GlobMatch("harv_*_fdata_*.asc", "harv_lat_t.asc"));
}

}  // namespace
}  // namespace aeroid
