// Synthetic flight data for the tests, from the one truth generator,
// `aeroid simulate` (stages/simulate.h: a continuous-time aircraft integrated
// finely, sampled at the data rate, with turbulence and instrument errors).
// A test takes a small simulate config (the in-repo twin-jet, or the README
// demo's F-16 when ../shared is there), changes what it needs, and gets the
// archive through RunSimulate and RunIngest, as a user's data would come:
//   toml::table c = testing::TwinJetSimulateConfig();   // 4 maneuvers, light turbulence
//   c["turbulence"].as_table()->insert_or_assign("enabled", false);
//   testing::TestArchive a = testing::SimulateTestArchive(c, dir);   // a.maneuvers: artifacts
//   std::vector<Maneuver> ms = testing::SimulateManeuvers(c, 10.0);  // in memory, first 10 s
#pragma once

#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/maneuver.h"
#include "stages/ingest.h"
#include "stages/simulate.h"

namespace aeroid::testing {

// The twin-jet (workflows/aircraft/twinjet.toml, no ../shared needed) with
// the twin-jet archive's truth increment (K_e 0.95), sensor positions,
// biases, scale factor and noise (workflows/simulate/twinjet.toml), a true
// airspeed data system, no air-data delay, and the README demo's light
// turbulence (workflows/simulate/f16_demo.toml: sigma 0.8 m/s, W20 5 m/s).
// 4 maneuvers (three-axis doublets, longitudinal and lateral swept sines, a
// bank-to-bank roll with rudder), 30 s each at 20 Hz, seed 1. Paths absolute.
toml::table TwinJetSimulateConfig();

// The README demo's config (workflows/simulate/f16_demo.toml) with its paths
// made absolute. Its F-16 needs ../shared/data/daveml: see DemoAircraftPresent.
toml::table DemoSimulateConfig();
bool DemoAircraftPresent();

// Sets [section] key = value, creating the table if needed.
void SetConfig(toml::table* config, const std::string& section, const std::string& key,
               toml::node&& value);
// Removes a whole table ([bias], [scale_factor], [noise] ...), if there.
void ClearConfig(toml::table* config, const std::string& section);
// A truth increment given as model-structure TOML text (`initial` = the
// truth): written to `dir`/truth_increment.toml and named in [truth].
void SetTruthIncrement(toml::table* config, const std::string& structure_toml,
                       const std::string& dir);

struct TestArchive {
  std::string dir;                      // where everything is
  std::string archive;                  // the simulate output folder
  std::string truth_dir;                // archive/truth (truth.toml, increment.toml)
  std::vector<std::string> maneuvers;   // ingested maneuver artifacts, sorted
  SimulateSummary simulate;
  IngestSummary ingest;
};

// Writes `config` to dir/simulate.toml, runs RunSimulate into dir/archive and
// RunIngest (the archive's own channel map and manifest) into dir/maneuvers.
// Fails the test (ADD_FAILURE) if a maneuver could not be flown or ingested.
TestArchive SimulateTestArchive(const toml::table& config, const std::string& dir,
                                int num_threads = 2);

// The ingested maneuvers, each cut to its first `max_duration_s` seconds
// when that is > 0 (every channel; the sensors and info kept).
std::vector<Maneuver> LoadManeuvers(const TestArchive& archive, double max_duration_s = 0.0);

// SimulateTestArchive in a temporary folder of its own (removed after), then
// LoadManeuvers: synthetic maneuvers in memory.
std::vector<Maneuver> SimulateManeuvers(const toml::table& config, double max_duration_s = 0.0);

// An empty folder under the tests' temporary base, unique in this process
// (the caller removes it).
std::string FreshTemporaryFolder();

// The first `samples` samples of a maneuver (every channel).
Maneuver FirstSamples(const Maneuver& m, Eigen::Index samples);

}  // namespace aeroid::testing
