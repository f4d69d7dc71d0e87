// aeroid-estimate: maneuver artifacts + aircraft (a priori model) + model
// structure -> model artifact, by the paper's tau-scheduled filter-error
// estimation (RunEstimate, pipeline/stages/estimate.h).
//   aeroid-estimate --aircraft workflows/aircraft/f16.toml
//       --structure workflows/structures/subsonic_general.toml
//       --calibration out/calibration.h5 -o out/model.h5 out/maneuvers/*.h5   (one line)
//   aeroid-estimate --config workflows/estimate/hfb320.toml
// A config holds `aircraft = "..."` and an [estimate] table; every
// EstimateOptions field is a flag of its own name (stage_cli.h) and flags
// override the config. Paths in a config are relative to the folder
// aeroid-estimate runs in. Exit codes: 0 all maneuvers used, 1 some failed,
// 2 bad usage, 3 bad input (nothing done).
#include <iostream>

#include "archive/registration.h"
#include "model/aircraft_config.h"
#include "stage_cli.h"
#include "stages/estimate.h"

int main(int argc, char** argv) {
  using namespace aeroid;
  StageCli<EstimateOptions> cli(
      {"estimate",
       "aeroid estimate: tau-scheduled filter-error estimation of the aerodynamic increment",
       "maneuvers",
       true,
       {{"output", "-o"},
        {"taus_s", "--taus"},
        {"num_threads", "-j"},
        {"num_threads", "--threads"}}});
  RegistrationOptions archive;
  cli.app().add_option(
      "--archive", archive.archive,
      "model archive to register the model in (default: aeroid-archive beside --output)");
  cli.app().add_flag("!--no-archive", archive.enabled, "do not register the model in an archive");
  if (int code; !cli.Parse(argc, argv, &code)) return code;
  return StageMain("aeroid-estimate", [&] {
    const EstimateOptions options = cli.Resolve();
    if (cli.aircraft().empty())
      throw InputError("aeroid-estimate", "no aircraft config",
                       "Give --aircraft or aircraft = \"...\" in the --config file");
    if (options.output.empty())
      throw InputError("aeroid-estimate", "no output artifact",
                       "Give -o/--output or output = \"...\" in the [estimate] table");
    const Aircraft aircraft = LoadAircraftConfig(cli.aircraft());
    const EstimateSummary summary = RunEstimate(options, aircraft);
    std::cout << summary.BriefReport() << std::endl;
    bool archived = true;
    if (summary.written) {  // what was written, registered without reading it back
      const WrittenModel written{*summary.written, summary.written_provenance};
      archived = RegisterStageOutput(summary.artifact, archive, std::cout, std::cerr, &written);
    } else if (!summary.artifact.empty()) {
      archived = RegisterStageOutput(summary.artifact, archive, std::cout, std::cerr);
    }
    std::cerr << summary.outcome.FailureLines();
    if (summary.maneuvers == 0) return static_cast<int>(kExitNothingDone);
    return static_cast<int>(summary.outcome.ok() && archived ? kExitOk : kExitSomeFailed);
  });
}
