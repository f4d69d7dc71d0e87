// aeroid-structure: maneuver artifacts + aircraft (a priori model) + model
// structure -> structure artifact: the best subsets of every size of each
// coefficient equation's candidate knots, by leaps and bounds on the
// linearised filter-error problem, and the size chosen per equation
// (RunStructure, pipeline/stages/structure.h).
//   aeroid-structure --aircraft workflows/aircraft/f16.toml
//       --structure workflows/simulate/f16_demo_structure.toml
//       --calibration out/calibration.h5 -o out/structure.h5 out/maneuvers/*.h5
//   aeroid-structure --config workflows/structure/f16_demo.toml -o out/structure.h5 out/m*.h5
// Every StructureOptions field is a flag of its own name (stage_cli.h); flags
// override the config. Exit codes: 0 all maneuvers used, 1 some failed,
// 2 bad usage, 3 bad input (nothing done).
#include <iostream>

#include "model/aircraft_config.h"
#include "stage_cli.h"
#include "stages/structure.h"

int main(int argc, char** argv) {
  using namespace aeroid;
  StageCli<StructureOptions> cli(
      {"structure",
       "aeroid structure: best subsets of every size of the candidate spline parameters, per "
       "coefficient equation, and the size chosen for each",
       "maneuvers",
       true,
       {{"output", "-o"},
        {"tau_s", "--tau"},
        {"time_budget_s", "--time-budget"},
        {"num_threads", "-j"},
        {"num_threads", "--threads"}}});
  bool full = false;
  cli.app().add_flag("--tables", full, "print every equation's size table");
  if (int code; !cli.Parse(argc, argv, &code)) return code;
  return StageMain("aeroid-structure", [&] {
    const StructureOptions options = cli.Resolve();
    if (cli.aircraft().empty())
      throw InputError("aeroid-structure", "no aircraft config",
                       "Give --aircraft or aircraft = \"...\" in the --config file");
    const StructureSummary summary = RunStructure(options, LoadAircraftConfig(cli.aircraft()));
    std::cout << (full ? summary.FullReport() : summary.BriefReport()) << std::endl;
    std::cerr << summary.outcome.FailureLines();
    if (summary.maneuvers == 0) return static_cast<int>(kExitNothingDone);
    return static_cast<int>(summary.outcome.ok() ? kExitOk : kExitSomeFailed);
  });
}
