// aeroid-estimate: maneuver artifacts + aircraft (a priori model) + model
// structure -> model artifact, by the paper's tau-scheduled filter-error
// estimation (RunEstimate, pipeline/stages/estimate.h).
//   aeroid-estimate --aircraft workflows/aircraft/f16.toml \
//       --structure workflows/structures/subsonic_general.toml \
//       --calibration out/calibration.h5 -o out/model.h5 out/maneuvers/*.h5
// Exit codes: 0 all maneuvers used, 1 some failed, 2 bad usage, 3 nothing done.
#include <CLI/CLI.hpp>

#include <iostream>

#include "core/error.h"
#include "model/aircraft_config.h"
#include "stages/batch.h"
#include "stages/estimate.h"

int main(int argc, char** argv) {
  using namespace aeroid;
  CLI::App app{
      "aeroid estimate: tau-scheduled filter-error estimation of the aerodynamic increment"};
  EstimateOptions options;
  std::string aircraft_config;
  app.add_option("maneuvers", options.maneuvers, "maneuver artifacts (.h5)")->required();
  app.add_option("--aircraft", aircraft_config, "aircraft config (TOML, schemas/aircraft.md)")
      ->required();
  app.add_option("--structure", options.structure, "model structure (TOML, workflows/structures/)")
      ->required();
  app.add_option("--calibration", options.calibration, "calibration artifact of aeroid-kinematic");
  app.add_option("-o,--output", options.output, "model artifact to write (.h5)")->required();
  app.add_option("--taus", options.taus_s, "tau schedule, s (default 0.05 0.5 1 3)");
  app.add_option("--outputs", options.outputs, "fitted channels");
  app.add_option("--free", options.free_parameters,
                 "increment parameters to estimate (default: the structure's)");
  app.add_option("--max-iterations", options.max_iterations, "LM iterations per tau case");
  app.add_option("--prediction", options.prediction,
                 "filter prediction: euler (the paper's) or heun");
  app.add_option("-j,--threads", options.num_threads, "worker threads, 0 = all cores");
  CLI11_PARSE(app, argc, argv);
  try {
    const Aircraft aircraft = LoadAircraftConfig(aircraft_config);
    const EstimateSummary summary = RunEstimate(options, aircraft);
    std::cout << summary.BriefReport() << "\n";
    return summary.maneuvers > 0 ? kExitOk : kExitNothingDone;
  } catch (const InputError& e) {
    std::cerr << "aeroid-estimate: " << e.what() << "\n";
    return kExitNothingDone;
  }
}
