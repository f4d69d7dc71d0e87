// The maneuver artifact: exact round trip (optional fields absent or present),
// conformance to schemas/maneuver.schema.toml, readable by h5dump, and clear
// errors for channels it does not know.
#include "io/maneuver_artifact.h"

#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

#include "core/channels.h"
#include "core/error.h"
#include "io/artifact.h"
#include "io/schema_check.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

Maneuver FullManeuver() {
  Maneuver m;
  m.info = {"m042",
            "raw/flight 7/m042.csv",
            std::string(64, 'f'),
            "F-14",
            "3211",
            0.62,
            4572.0,
            {{"flaps", "up"}, {"stores", "clean"}},
            20.0,
            1234.5};
  const int n = 50;
  m.time = Eigen::VectorXd::LinSpaced(n, 0.0, (n - 1) / 20.0);
  m.channels["alpha"] = (m.time.array() * 0.3).sin().matrix();
  m.channels["q"] = (m.time.array() * 0.3).cos().matrix() * 0.1;
  m.channels["airspeed"] = Eigen::VectorXd::Constant(n, 180.25);
  m.channels["az"] = Eigen::VectorXd::Constant(n, -9.80665);
  m.sensors["alpha_vane"].position_body = Eigen::Vector3d(5.1, 0.0, -0.3);
  m.sensors["accelerometer"].position_body = Eigen::Vector3d(0.2, -0.1, 0.05);
  m.quality = {{Severity::kWarning, "sentinel", "alpha", "3 samples were -999", 3},
               {Severity::kInfo, "resampled", "", "resampled from 25 Hz to 20 Hz", 0},
               {Severity::kError, "range", "airspeed", "above 700 m/s", 1}};
  return m;
}

Provenance IngestProvenance() {
  return {"ingest",
          {{"raw/m042.csv", std::string(64, 'f'), "raw_data"}},
          {{"sample_rate", "double", "20.0", "Hz", "output rate"}}};
}

void ExpectSame(const Maneuver& a, const Maneuver& b) {
  EXPECT_EQ(a.info.id, b.info.id);
  EXPECT_EQ(a.info.source_file, b.info.source_file);
  EXPECT_EQ(a.info.source_sha256, b.info.source_sha256);
  EXPECT_EQ(a.info.aircraft, b.info.aircraft);
  EXPECT_EQ(a.info.maneuver_type, b.info.maneuver_type);
  EXPECT_EQ(a.info.mach, b.info.mach);
  EXPECT_EQ(a.info.altitude, b.info.altitude);
  EXPECT_EQ(a.info.configuration, b.info.configuration);
  EXPECT_EQ(a.info.sample_rate, b.info.sample_rate);
  EXPECT_EQ(a.info.start_time, b.info.start_time);
  EXPECT_EQ(a.time, b.time);
  ASSERT_EQ(a.channels.size(), b.channels.size());
  for (const auto& [name, v] : a.channels) {
    ASSERT_TRUE(b.has(name)) << name;
    EXPECT_EQ(v, b.at(name)) << name;
  }
  ASSERT_EQ(a.sensors.size(), b.sensors.size());
  for (const auto& [name, s] : a.sensors) {
    ASSERT_TRUE(b.sensors.count(name)) << name;
    EXPECT_EQ(s.position_body, b.sensors.at(name).position_body) << name;
  }
  ASSERT_EQ(a.quality.size(), b.quality.size());
  for (size_t i = 0; i < a.quality.size(); ++i) {
    EXPECT_EQ(a.quality[i].severity, b.quality[i].severity);
    EXPECT_EQ(a.quality[i].check, b.quality[i].check);
    EXPECT_EQ(a.quality[i].channel, b.quality[i].channel);
    EXPECT_EQ(a.quality[i].message, b.quality[i].message);
    EXPECT_EQ(a.quality[i].samples, b.quality[i].samples);
  }
}

TEST(ManeuverArtifact, RoundTripsEveryFieldExactly) {
  const std::string path = testing::ScratchDir() + "/m042.h5";
  const Maneuver m = FullManeuver();
  WriteManeuverArtifact(path, m, IngestProvenance());
  ExpectSame(m, ReadManeuverArtifact(path));
}

TEST(ManeuverArtifact, KeepsOptionalFieldsAbsentWhenTheyWereAbsent) {
  const std::string path = testing::ScratchDir() + "/bare.h5";
  Maneuver m;
  m.info.id = "bare";
  m.info.sample_rate = 10.0;
  m.time = Eigen::VectorXd::LinSpaced(5, 0.0, 0.4);
  WriteManeuverArtifact(path, m, {"ingest", {}, {}});
  const Maneuver back = ReadManeuverArtifact(path);
  EXPECT_FALSE(back.info.mach.has_value());
  EXPECT_FALSE(back.info.altitude.has_value());
  EXPECT_TRUE(back.info.configuration.empty());
  EXPECT_TRUE(back.info.maneuver_type.empty());
  ExpectSame(m, back);
}

TEST(ManeuverArtifact, ConformsToItsMachineReadableSchema) {
  const std::string dir = testing::ScratchDir();
  WriteManeuverArtifact(dir + "/full.h5", FullManeuver(), IngestProvenance());
  Maneuver bare;
  bare.time = Eigen::VectorXd::Zero(1);
  WriteManeuverArtifact(dir + "/bare.h5", bare, {"ingest", {}, {}});
  const std::string schema = testing::SourcePath("schemas/maneuver.schema.toml");
  for (const char* name : {"/full.h5", "/bare.h5"}) {
    const auto problems = CheckArtifactAgainstSchema(dir + name, schema);
    std::string all;
    for (const auto& p : problems) all += p + "\n";
    EXPECT_TRUE(problems.empty()) << all;
  }
}

TEST(ManeuverArtifact, WritesTheSameBytesForTheSameManeuver) {
  const std::string dir = testing::ScratchDir();
  WriteManeuverArtifact(dir + "/a.h5", FullManeuver(), IngestProvenance());
  WriteManeuverArtifact(dir + "/b.h5", FullManeuver(), IngestProvenance());
  EXPECT_TRUE(testing::ReadFileOrEmpty(dir + "/a.h5") == testing::ReadFileOrEmpty(dir + "/b.h5"));
}

TEST(ManeuverArtifact, RefusesAnUnknownChannelNamingIt) {
  const std::string path = testing::ScratchDir() + "/odd.h5";
  {
    ArtifactWriter w(path, kManeuverSchema, kManeuverSchemaVersion, {"ingest", {}, {}});
    w.CreateGroup("/info");
    for (const char* key : {"id", "source_file", "source_sha256", "aircraft", "maneuver_type"})
      w.SetAttribute("/info", key, "x");
    w.SetAttribute("/info", "sample_rate", 1.0);
    w.SetAttribute("/info", "start_time", 0.0);
    w.CreateGroup("/info/configuration");
    w.WriteVector("/time", Eigen::VectorXd::Zero(2), "s");
    w.WriteVector("/channels/alpha_deg", Eigen::VectorXd::Zero(2), "rad");
    w.Commit();
  }
  try {
    ReadManeuverArtifact(path);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":/channels/alpha_deg: unknown channel "
                                                "'alpha_deg'"),
              std::string::npos)
        << e.what();
  }
}

TEST(ManeuverArtifact, RefusesAChannelStoredInTheWrongUnit) {
  const std::string path = testing::ScratchDir() + "/deg.h5";
  {
    ArtifactWriter w(path, kManeuverSchema, kManeuverSchemaVersion, {"ingest", {}, {}});
    w.WriteVector("/time", Eigen::VectorXd::Zero(2), "s");
    w.WriteVector("/channels/alpha", Eigen::VectorXd::Zero(2), "rad/s");
    w.Commit();
  }
  const std::string schema = testing::SourcePath("schemas/maneuver.schema.toml");
  const auto problems = CheckArtifactAgainstSchema(path, schema);
  std::string all;
  for (const auto& p : problems) all += p + "\n";
  EXPECT_NE(all.find(":/channels/alpha: has unit \"rad/s\" but the schema says \"rad\""),
            std::string::npos)
      << all;
  EXPECT_NE(all.find(":/info: missing required group"), std::string::npos) << all;
}

// Output of h5dump with `arguments` on `path`; sets *status to its exit status.
std::string H5dump(const std::string& arguments, const std::string& path, int* status) {
  const std::string command = "h5dump " + arguments + " '" + path + "' 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return "";
  std::string out;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  *status = pclose(pipe);
  return out;
}

bool H5dumpAbsent() { return std::system("h5dump --version > /dev/null 2>&1") != 0; }

TEST(ManeuverArtifact, IsReadableByH5dump) {
  if (H5dumpAbsent()) GTEST_SKIP() << "h5dump not found (install hdf5-tools to run this test)";
  const std::string path = testing::ScratchDir() + "/dump.h5";
  WriteManeuverArtifact(path, FullManeuver(), IngestProvenance());
  int status = -1;
  std::string out = H5dump("", path, &status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("DATASET \"alpha\""), std::string::npos) << out;
  out = H5dump("-a /info/aircraft -d /sensors/alpha_vane/position_body", path, &status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("\"F-14\""), std::string::npos) << out;
  EXPECT_NE(out.find("5.1, 0, -0.3"), std::string::npos) << out;
}

TEST(ArtifactOnDisk, StoresMatricesRowMajorWithTheirShape) {
  if (H5dumpAbsent()) GTEST_SKIP() << "h5dump not found (install hdf5-tools to run this test)";
  const std::string path = testing::ScratchDir() + "/matrix.h5";
  Eigen::MatrixXd m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  ArtifactWriter w(path, "aeroid.test", 1, {});
  w.WriteMatrix("/m", m, "1");
  w.Commit();
  int status = -1;
  const std::string out = H5dump("-d /m", path, &status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("SIMPLE { ( 2, 3 ) / ( 2, 3 ) }"), std::string::npos) << out;
  EXPECT_NE(out.find("(0,0): 1, 2, 3,"), std::string::npos) << out;
  EXPECT_NE(out.find("(1,0): 4, 5, 6"), std::string::npos) << out;
}

}  // namespace
}  // namespace aeroid
