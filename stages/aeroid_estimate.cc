// aeroid-estimate: maneuver artifacts + aircraft (a priori model) + model
// structure -> model artifact, by the paper's tau-scheduled filter-error
// estimation (RunEstimate, pipeline/stages/estimate.h).
//   aeroid-estimate --aircraft workflows/aircraft/f16.toml
//       --structure workflows/structures/subsonic_general.toml
//       --calibration out/calibration.h5 -o out/model.h5 out/maneuvers/*.h5   (one line)
//   aeroid-estimate --config workflows/estimate/hfb320.toml
// A config holds `aircraft = "..."` and an [estimate] table whose keys are the
// EstimateOptions field names; flags given on the command line override it.
// Paths in a config are relative to the folder aeroid-estimate runs in.
// Exit codes: 0 all maneuvers used, 1 some failed, 2 bad usage, 3 nothing done.
#include <CLI/CLI.hpp>

#include <iostream>

#include "archive/registration.h"
#include "core/error.h"
#include "io/options_toml.h"
#include "model/aircraft_config.h"
#include "stages/batch.h"
#include "stages/estimate.h"

int main(int argc, char** argv) {
  using namespace aeroid;
  CLI::App app{
      "aeroid estimate: tau-scheduled filter-error estimation of the aerodynamic increment"};
  EstimateOptions flags;
  std::string aircraft_config, config;
  app.add_option("--config", config,
                 "workflow TOML: aircraft = \"...\" and an [estimate] table of the options");
  app.add_option("maneuvers", flags.maneuvers, "maneuver artifacts (.h5)");
  app.add_option("--aircraft", aircraft_config, "aircraft config (TOML, schemas/aircraft.md)");
  app.add_option("--structure", flags.structure, "model structure (TOML, workflows/structures/)");
  app.add_option("--calibration", flags.calibration, "calibration artifact of aeroid-kinematic");
  app.add_option("-o,--output", flags.output, "model artifact to write (.h5)");
  app.add_option("--taus", flags.taus_s, "tau schedule, s (default 0.05 0.5 1 3)");
  app.add_option("--outputs", flags.outputs, "fitted channels");
  app.add_option("--free", flags.free_parameters,
                 "increment parameters to estimate (default: the structure's)");
  app.add_option("--structure-selection", flags.structure_selection,
                 "structure artifact of aeroid-structure: estimate its selected parameters");
  app.add_option("--max-iterations", flags.max_iterations, "LM iterations per tau case");
  app.add_option("--prediction", flags.prediction,
                 "filter prediction: euler (the paper's), heun or rk4");
  app.add_option("-j,--threads", flags.num_threads, "worker threads, 0 = all cores");
  RegistrationOptions archive;
  app.add_option(
      "--archive", archive.archive,
      "model archive to register the model in (default: aeroid-archive beside --output)");
  app.add_flag("!--no-archive", archive.enabled, "do not register the model in an archive");
  CLI11_PARSE(app, argc, argv);
  try {
    EstimateOptions options;
    if (!config.empty()) {
      const toml::table t = ParseTomlFile(config);
      const toml::table* section = t["estimate"].as_table();
      if (!section)
        throw InputError(config, "no [estimate] table", "Add one, or leave out --config");
      ReadOptionsToml(*section, config + " [estimate]", &options);
      if (const toml::node* a = t.get("aircraft")) {
        if (!a->is_string())
          throw InputError(TomlWhere(config, *a), "'aircraft' must be a string (a TOML path)");
        aircraft_config = aircraft_config.empty() ? *a->value<std::string>() : aircraft_config;
      }
    }
    auto given = [&](const char* name) { return app.count(name) > 0; };
    if (!flags.maneuvers.empty()) options.maneuvers = flags.maneuvers;
    if (given("--structure")) options.structure = flags.structure;
    if (given("--calibration")) options.calibration = flags.calibration;
    if (given("--output")) options.output = flags.output;
    if (given("--taus")) options.taus_s = flags.taus_s;
    if (given("--outputs")) options.outputs = flags.outputs;
    if (given("--free")) options.free_parameters = flags.free_parameters;
    if (given("--structure-selection")) options.structure_selection = flags.structure_selection;
    if (given("--max-iterations")) options.max_iterations = flags.max_iterations;
    if (given("--prediction")) options.prediction = flags.prediction;
    if (given("--threads")) options.num_threads = flags.num_threads;
    if (aircraft_config.empty())
      throw InputError("aeroid-estimate", "no aircraft config",
                       "Give --aircraft or aircraft = \"...\" in the --config file");
    if (options.output.empty())
      throw InputError("aeroid-estimate", "no output artifact",
                       "Give -o/--output or output = \"...\" in the [estimate] table");
    const Aircraft aircraft = LoadAircraftConfig(aircraft_config);
    const EstimateSummary summary = RunEstimate(options, aircraft);
    std::cout << summary.BriefReport() << std::endl;
    const bool archived = summary.artifact.empty() ||
                          RegisterStageOutput(summary.artifact, archive, std::cout, std::cerr);
    std::cerr << summary.outcome.FailureLines();
    if (summary.maneuvers == 0) return kExitNothingDone;
    return summary.outcome.ok() && archived ? kExitOk : kExitSomeFailed;
  } catch (const InputError& e) {
    std::cerr << "aeroid-estimate: " << e.what() << "\n";
    return kExitNothingDone;
  }
}
