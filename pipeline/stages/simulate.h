// `aeroid simulate`: writes a realistic raw flight-test archive with a known
// answer. The truth (a DAVE-ML baseline aircraft plus a truth increment in the
// estimator's model-structure format, an engine scale K_e, instrument errors,
// noise and Dryden turbulence) comes from one TOML config (schemas/simulate.md,
// example workflows/simulate/f16_demo.toml). The paper's test blocks (Tables 3
// and 4) are flown at flight conditions spread over the configured envelope.
//
// Output folder:
//   raw/m0001_<type>.csv ...   one file per maneuver, data-system units
//   channel_map.toml           how ingest reads them
//   manifest.csv               maneuver type and flight condition per file
//   truth/truth.toml           every truth value (kept apart for grading)
//   truth/increment.toml       the truth increment, in model-structure format
//
//   SimulateOptions o;  o.config = "workflows/simulate/f16_demo.toml";  o.output = "demo/archive";
//   SimulateSummary s = RunSimulate(o);   // deterministic for a seed, any thread count
#pragma once

#include <string>
#include <vector>

#include "stages/batch.h"

namespace aeroid {

struct SimulateOptions {
  std::string config;   // simulation config (TOML), required
  std::string output;   // output folder, required; created if absent
  int maneuvers = 0;    // number of maneuvers, 0 = the config's
  int seed = -1;        // random seed, -1 = the config's
  int num_threads = 0;  // worker threads, 0 = all cores
  template <typename V>
  void VisitFields(V& v) {
    v("config", config, "simulation config file (TOML)", "");
    v("output", output, "output folder for the archive", "");
    v("maneuvers", maneuvers, "number of maneuvers, 0 = as the config says", "");
    v("seed", seed, "random seed, -1 = as the config says", "");
    v("num_threads", num_threads, "worker threads, 0 = all cores", "");
  }
  bool IsValid(std::string* error) const;
};

struct SimulateSummary {
  int maneuvers = 0;    // written
  int ended_early = 0;  // stopped by the envelope guard (still written)
  double flight_hours = 0.0;
  long long samples = 0;
  double seconds = 0.0;  // wall time
  std::string output;
  BatchOutcome outcome;            // per-maneuver failures (untrimmable points, ...)
  std::vector<std::string> notes;  // one line per early end
  std::string BriefReport() const;
};

SimulateSummary RunSimulate(const SimulateOptions& options);

}  // namespace aeroid
