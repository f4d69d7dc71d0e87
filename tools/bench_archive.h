// What the benchmarks that need flight data share: a simulate config (TOML,
// already adjusted by the caller) flown with aeroid simulate into
// work/archive and ingested into work/maneuvers, read back into memory.
//   std::vector<Maneuver> m = SimulateAndIngest(sim, "/tmp/bench", 40, 2);
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/maneuver.h"
#include "io/maneuver_artifact.h"
#include "stages/ingest.h"
#include "stages/simulate.h"

namespace aeroid {

inline std::vector<Maneuver> SimulateAndIngest(const toml::table& simulate_config,
                                               const std::string& work, int maneuvers,
                                               int num_threads) {
  std::ofstream(work + "/simulate.toml") << simulate_config << "\n";
  SimulateOptions so;
  so.config = work + "/simulate.toml";
  so.output = work + "/archive";
  so.maneuvers = maneuvers;
  so.num_threads = num_threads;
  RunSimulate(so);
  IngestOptions io;
  io.inputs = {work + "/archive/raw"};
  io.channel_map = work + "/archive/channel_map.toml";
  io.manifest = work + "/archive/manifest.csv";
  io.output = work + "/maneuvers";
  io.num_threads = num_threads;
  std::vector<Maneuver> out;
  for (const IngestedManeuver& m : RunIngest(io).written)
    out.push_back(ReadManeuverArtifact(m.artifact));
  return out;
}

}  // namespace aeroid
