// Implementation of the tests' synthetic archives (see simulated_archive.h).
#include "support/simulated_archive.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/progress.h"
#include "io/maneuver_artifact.h"
#include "io/options_toml.h"
#include "support/test_support.h"

namespace aeroid::testing {
namespace fs = std::filesystem;

namespace {

// The twin-jet archive of workflows/simulate/twinjet.toml, smaller, with a
// true-airspeed data system and the demo's light turbulence. Paths are
// filled in by TwinJetSimulateConfig.
constexpr const char* kTwinJet = R"(
[archive]
maneuvers = 4
seed = 1
output_rate_hz = 20
substeps = 4
mach = [0.35, 0.6]
altitude = [{value = 10000, unit = "ft"}, {value = 25000, unit = "ft"}]
types = ["three_axis_doublets", "swept_sine_longitudinal", "swept_sine_lateral",
         "bank_to_bank_roll_rudder"]

[truth]
engine_scale = 0.95

[sensors]
alpha_vane = [6.0, -1.2, 0.4]
beta_vane = [6.0, 0.0, -1.1]
airspeed_probe = [5.5, 1.2, 0.3]
accelerometer = [0.3, 0.0, 0.1]
air_data_delay = 0.0

[bias]
alpha = {value = 0.3, unit = "deg"}
beta = {value = -0.2, unit = "deg"}
ax = 0.03
ay = -0.02
az = -0.05
p = {value = 0.05, unit = "deg/s"}
q = {value = -0.08, unit = "deg/s"}
r = {value = 0.04, unit = "deg/s"}

[scale_factor]
alpha = 0.05

[noise]
airspeed = 0.25
alpha = {value = 0.05, unit = "deg"}
beta = {value = 0.05, unit = "deg"}
p = {value = 0.05, unit = "deg/s"}
q = {value = 0.05, unit = "deg/s"}
r = {value = 0.05, unit = "deg/s"}
phi = {value = 0.05, unit = "deg"}
theta = {value = 0.05, unit = "deg"}
psi = {value = 0.05, unit = "deg"}
ax = 0.02
ay = 0.02
az = 0.03
altitude = 1.0
mach = 0.0005
qbar = 10.0
temperature = 0.1
delta_e = {value = 0.02, unit = "deg"}
delta_a = {value = 0.02, unit = "deg"}
delta_r = {value = 0.02, unit = "deg"}
power_lever = 0.001

[turbulence]
enabled = true
sigma_high = 0.8
wind_speed_20ft = 5.0
)";

std::string Absolute(const std::string& relative_to_checkout) {
  return fs::path(SourcePath(relative_to_checkout)).lexically_normal().string();
}

}  // namespace

std::string FreshTemporaryFolder() {
  static std::atomic<int> counter{0};
  const char* base_env = std::getenv("AEROID_TEST_TMP");
  const fs::path base = base_env ? fs::path(base_env) : fs::temp_directory_path() / "aeroid-tests";
  const fs::path dir =
      base / ("simulated-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

toml::table TwinJetSimulateConfig() {
  toml::table t = ParseTomlString(kTwinJet, "TwinJetSimulateConfig");
  SetConfig(&t, "truth", "aircraft", toml::value<std::string>(Absolute("workflows/aircraft/twinjet.toml")));
  SetConfig(&t, "truth", "increment",
            toml::value<std::string>(Absolute("workflows/simulate/twinjet_truth_increment.toml")));
  return t;
}

toml::table DemoSimulateConfig() {
  const std::string path = Absolute("workflows/simulate/f16_demo.toml");
  toml::table t = ParseTomlFile(path);
  const fs::path dir = fs::path(path).parent_path();
  for (const char* k : {"aircraft", "increment"})
    if (auto p = t["truth"][k].value<std::string>())
      SetConfig(&t, "truth", k, toml::value<std::string>((dir / *p).lexically_normal().string()));
  return t;
}

bool DemoAircraftPresent() { return fs::exists(SharedPath("data/daveml/F16_aero.dml")); }

void SetConfig(toml::table* config, const std::string& section, const std::string& key,
               toml::node&& value) {
  if (!config->get(section)) config->insert(section, toml::table{});
  toml::table* s = (*config)[section].as_table();
  if (!s) {
    ADD_FAILURE() << "[" << section << "] is not a table";
    return;
  }
  s->insert_or_assign(key, std::move(value));
}

void ClearConfig(toml::table* config, const std::string& section) { config->erase(section); }

void SetTruthIncrement(toml::table* config, const std::string& structure_toml,
                       const std::string& dir) {
  fs::create_directories(dir);
  const std::string path = (fs::path(dir) / "truth_increment.toml").string();
  std::ofstream(path) << structure_toml;
  SetConfig(config, "truth", "increment", toml::value<std::string>(path));
}

TestArchive SimulateTestArchive(const toml::table& config, const std::string& dir,
                                int num_threads) {
  const ProgressSink old = SetProgressSink({});
  TestArchive a;
  a.dir = dir;
  a.archive = (fs::path(dir) / "archive").string();
  a.truth_dir = (fs::path(dir) / "archive" / "truth").string();
  fs::create_directories(dir);
  const std::string config_path = (fs::path(dir) / "simulate.toml").string();
  std::ofstream(config_path) << config << "\n";
  SimulateOptions so;
  so.config = config_path;
  so.output = a.archive;
  so.num_threads = num_threads;
  a.simulate = RunSimulate(so);
  if (!a.simulate.outcome.ok()) ADD_FAILURE() << a.simulate.BriefReport();
  IngestOptions io;
  io.inputs = {a.archive + "/raw"};
  io.channel_map = a.archive + "/channel_map.toml";
  io.manifest = a.archive + "/manifest.csv";
  io.output = (fs::path(dir) / "maneuvers").string();
  io.num_threads = num_threads;
  a.ingest = RunIngest(io);
  if (!a.ingest.outcome.ok()) ADD_FAILURE() << a.ingest.BriefReport();
  for (const IngestedManeuver& m : a.ingest.written) a.maneuvers.push_back(m.artifact);
  std::sort(a.maneuvers.begin(), a.maneuvers.end());
  SetProgressSink(old);
  return a;
}

Maneuver FirstSamples(const Maneuver& m, Eigen::Index samples) {
  Maneuver out = m;
  const Eigen::Index n = std::min<Eigen::Index>(samples, m.time.size());
  out.time = m.time.head(n).eval();
  for (auto& [name, v] : out.channels) v = m.channels.at(name).head(n).eval();
  out.quality.clear();
  return out;
}

std::vector<Maneuver> LoadManeuvers(const TestArchive& archive, double max_duration_s) {
  std::vector<Maneuver> out;
  for (const std::string& path : archive.maneuvers) {
    Maneuver m = ReadManeuverArtifact(path);
    if (max_duration_s > 0.0 && m.info.sample_rate > 0.0)
      m = FirstSamples(m, static_cast<Eigen::Index>(max_duration_s * m.info.sample_rate) + 1);
    out.push_back(std::move(m));
  }
  return out;
}

std::vector<Maneuver> SimulateManeuvers(const toml::table& config, double max_duration_s) {
  const std::string dir = FreshTemporaryFolder();
  const TestArchive a = SimulateTestArchive(config, dir);
  std::vector<Maneuver> out = LoadManeuvers(a, max_duration_s);
  fs::remove_all(dir);
  return out;
}

}  // namespace aeroid::testing
