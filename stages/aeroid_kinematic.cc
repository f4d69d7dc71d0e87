// aeroid-kinematic: maneuver artifacts -> calibration artifact (instrument
// biases, scale factors, delays, sensor offsets with their Cramer-Rao bounds;
// noise levels; per-maneuver fits and flags).
//   aeroid-kinematic -o out/calibration.h5 out/maneuvers/fAttasElv1.h5 out/maneuvers/fAttasAil1.h5
//   aeroid-kinematic --config workflows/kinematic/attas.toml   # options from its [kinematic] table
// Every KinematicOptions field is a flag of its own name (stage_cli.h); flags
// override the config. Exit codes: 0 all maneuvers used, 1 some failed,
// 2 bad usage, 3 bad input (nothing usable).
#include <cstdio>

#include "stage_cli.h"
#include "stages/kinematic.h"

int main(int argc, char** argv) {
  using namespace aeroid;
  StageCli<KinematicOptions> cli(
      {"kinematic",
       "aeroid kinematic: data-compatibility check of many maneuvers at once; estimates the "
       "instrument errors and writes the calibration artifact",
       "maneuvers",
       false,
       {{"output", "-o"}, {"values", "--value"}, {"num_threads", "-j"}, {"num_threads", "--threads"}}});
  if (int code; !cli.Parse(argc, argv, &code)) return code;
  return StageMain("aeroid-kinematic", [&] {
    const KinematicOptions options = cli.Resolve();
    const KinematicSummary summary = RunKinematic(options);
    std::printf("%s", summary.BriefReport().c_str());
    if (!options.output.empty() && summary.maneuvers_used > 0 &&
        summary.outcome.output_failures.empty())
      std::printf("calibration written to %s\n", options.output.c_str());
    std::fflush(stdout);
    std::fputs(summary.outcome.FailureLines().c_str(), stderr);
    if (summary.maneuvers_used == 0) return static_cast<int>(kExitNothingDone);
    return static_cast<int>(summary.outcome.ok() ? kExitOk : kExitSomeFailed);
  });
}
