// aeroid-validate: maneuver artifacts + aircraft (a priori model) + model
// artifact(s) -> validation artifact and HTML report, by output-error
// simulation of the a priori, the identified and any compared model
// (RunValidate, pipeline/stages/validate.h).
//   aeroid-validate --aircraft workflows/aircraft/f16.toml --model out/model.h5
//       --calibration out/calibration.h5 -o out/validation.h5 --report out/report
//       out/maneuvers/*.h5                                           (one line)
//   aeroid-validate --config workflows/validate/f16_demo.toml ...
// A config holds `aircraft = "..."` and a [validate] table; every
// ValidateOptions field is a flag of its own name (stage_cli.h) and flags
// override the config. Exit codes: 0 all maneuvers validated, 1 some failed,
// 2 bad usage, 3 bad input (nothing done).
#include <iostream>

#include "model/aircraft_config.h"
#include "stage_cli.h"
#include "stages/validate.h"

int main(int argc, char** argv) {
  using namespace aeroid;
  StageCli<ValidateOptions> cli(
      {"validate",
       "aeroid validate: output-error simulation of the a priori and identified models",
       "maneuvers",
       true,
       {{"output", "-o"},
        {"compare_models", "--compare"},
        {"num_threads", "-j"},
        {"num_threads", "--threads"}}});
  if (int code; !cli.Parse(argc, argv, &code)) return code;
  return StageMain("aeroid-validate", [&] {
    const ValidateOptions options = cli.Resolve();
    if (cli.aircraft().empty())
      throw InputError("aeroid-validate", "no aircraft config",
                       "Give --aircraft or aircraft = \"...\" in the --config file");
    if (options.output.empty() && options.report.empty())
      throw InputError("aeroid-validate", "nothing to write",
                       "Give -o/--output (artifact) and/or --report (HTML folder)");
    const ValidateSummary summary = RunValidate(options, LoadAircraftConfig(cli.aircraft()));
    std::cout << summary.BriefReport() << "\n";
    if (summary.maneuvers.empty()) return static_cast<int>(kExitNothingDone);
    return static_cast<int>(summary.outcome.ok() ? kExitOk : kExitSomeFailed);
  });
}
