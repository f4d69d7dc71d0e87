// The synthetic archive generator: its files re-ingest cleanly, it is the
// same for any thread count, the truth increment shows above the noise, and a
// bad config is refused with its file and line.
#include "stages/simulate.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/progress.h"
#include "io/maneuver_artifact.h"
#include "stages/ingest.h"
#include "support/test_support.h"

namespace aeroid {
namespace {
namespace fs = std::filesystem;

class SimulateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    old_sink_ = SetProgressSink({});
    dir_ = testing::ScratchDir();
    config_ = testing::SourcePath("workflows/simulate/f16_demo.toml");
    if (!fs::exists(testing::SharedPath("data/daveml/F16_aero.dml")))
      GTEST_SKIP() << "shared data absent: the F-16 DAVE-ML model (set AEROID_SHARED)";
  }
  void TearDown() override { SetProgressSink(old_sink_); }
  SimulateSummary Simulate(const std::string& out, int maneuvers, int threads,
                           const std::string& config = "") {
    SimulateOptions o;
    o.config = config.empty() ? config_ : config;
    o.output = out;
    o.maneuvers = maneuvers;
    o.num_threads = threads;
    return RunSimulate(o);
  }
  ProgressSink old_sink_;
  std::string dir_, config_;
};

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST_F(SimulateTest, WritesAnArchiveThatReIngestsCleanlyWithItsChannelMapAndManifest) {
  SimulateSummary s = Simulate(dir_ + "/archive", 15, 2);
  ASSERT_TRUE(s.outcome.ok()) << s.BriefReport();
  EXPECT_EQ(s.maneuvers, 15);
  EXPECT_GT(s.flight_hours, 0.1);
  IngestOptions in;
  in.inputs = {dir_ + "/archive/raw"};
  in.channel_map = dir_ + "/archive/channel_map.toml";
  in.manifest = dir_ + "/archive/manifest.csv";
  in.output = dir_ + "/maneuvers";
  IngestSummary is = RunIngest(in);
  EXPECT_EQ(is.outcome.failures.size(), 0u) << is.BriefReport();
  EXPECT_EQ(is.outcome.succeeded, 15);
  Maneuver m = ReadManeuverArtifact(dir_ + "/maneuvers/m0002_swept_sine_longitudinal.h5");
  EXPECT_EQ(m.info.maneuver_type, "swept_sine_longitudinal");
  EXPECT_NEAR(m.info.sample_rate, 20.0, 1e-9);
  ASSERT_TRUE(m.has("az") && m.has("alpha") && m.has("airspeed"));
  // Level flight at the start: specific force about -g, alpha a few degrees.
  EXPECT_NEAR(m.at("az")[0], -9.8, 1.0);
  EXPECT_GT(m.at("alpha")[0], 0.0);
  EXPECT_LT(m.at("alpha")[0], 0.25);
  EXPECT_NEAR(m.at("mach")[0], m.info.mach.value(), 0.01);
}

TEST_F(SimulateTest, GivesByteIdenticalFilesOnOneAndTwoThreads) {
  Simulate(dir_ + "/a", 6, 1);
  Simulate(dir_ + "/b", 6, 2);
  for (const auto& e : fs::directory_iterator(dir_ + "/a/raw"))
    EXPECT_EQ(Read(e.path()), Read(fs::path(dir_) / "b/raw" / e.path().filename())) << e.path();
  EXPECT_EQ(Read(dir_ + "/a/manifest.csv"), Read(dir_ + "/b/manifest.csv"));
}

TEST_F(SimulateTest, ShowsTheTruthIncrementWellAboveTheNoise) {
  // The same archive without the increment (and without noise and
  // turbulence, so only the increment differs): the pitch response to the
  // same elevator sweep must differ by much more than the q noise (0.05 deg/s).
  std::string text = Read(config_);
  const fs::path sim_dir = fs::path(config_).parent_path();
  auto variant = [&](bool increment) {
    std::string t = text;
    auto replace = [&t](const std::string& from, const std::string& to) {
      const size_t at = t.find(from);
      ASSERT_NE(at, std::string::npos) << from;
      t.replace(at, from.size(), to);
    };
    replace("\"../aircraft/f16.toml\"", "\"" + (sim_dir / "../aircraft/f16.toml").string() + "\"");
    replace(
        "increment = \"f16_truth_increment.toml\"",
        increment ? "increment = \"" + (sim_dir / "f16_truth_increment.toml").string() + "\"" : "");
    replace("enabled = true", "enabled = false");
    return t;
  };
  const std::string with = dir_ + "/with.toml", without = dir_ + "/without.toml";
  std::ofstream(with) << variant(true);
  std::ofstream(without) << variant(false);
  Simulate(dir_ + "/with", 2, 2, with);
  Simulate(dir_ + "/without", 2, 2, without);
  IngestOptions in;
  in.channel_map = dir_ + "/with/channel_map.toml";
  in.inputs = {dir_ + "/with/raw/m0002_swept_sine_longitudinal.csv"};
  in.output = dir_ + "/mw";
  RunIngest(in);
  in.inputs = {dir_ + "/without/raw/m0002_swept_sine_longitudinal.csv"};
  in.output = dir_ + "/mo";
  RunIngest(in);
  Maneuver a = ReadManeuverArtifact(dir_ + "/mw/m0002_swept_sine_longitudinal.h5");
  Maneuver b = ReadManeuverArtifact(dir_ + "/mo/m0002_swept_sine_longitudinal.h5");
  ASSERT_EQ(a.num_samples(), b.num_samples());
  const double rms = std::sqrt((a.at("q") - b.at("q")).squaredNorm() / a.num_samples());
  EXPECT_GT(rms, 20 * 0.05 * 3.14159 / 180) << "q differs by " << rms << " rad/s rms";
}

TEST_F(SimulateTest, RefusesABadConfigNamingTheFileAndLine) {
  const std::string bad = dir_ + "/bad.toml";
  std::ofstream(bad) << "[truth]\naircraft = \"nowhere.toml\"\n";
  try {
    Simulate(dir_ + "/x", 1, 1, bad);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.toml:2"), std::string::npos) << e.what();
  }
  std::ofstream(bad) << "[truth]\naircraft = \"x\"\n[archive]\nmaneuvrs = 3\n";
  EXPECT_THROW(Simulate(dir_ + "/x", 1, 1, bad), InputError);
}

}  // namespace
}  // namespace aeroid
