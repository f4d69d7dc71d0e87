// aeroid: the umbrella executable. Each subcommand lives in its own file under
// stages/ as an Add<Name>Command(CLI::App&, int* exit_code) function that
// registers itself onto the app and stores its exit code; main only wires them:
//   aeroid model check F16_aero.dml --verbose
// (`aeroid model trim`, `aeroid simulate`, `aeroid ingest` ... are added the
// same way.)
#include <CLI/CLI.hpp>

#include "grade_command.h"
#include "model_check_command.h"
#include "model_trim_command.h"
#include "models_command.h"
#include "run_command.h"
#include "simulate_command.h"
#include "core/version.h"
#include "stages/batch.h"

int main(int argc, char** argv) {
  CLI::App app{"aeroid: identification of nonlinear aircraft aerodynamic models"};
  app.require_subcommand(1);
  app.set_version_flag("--version", aeroid::kAeroidVersion);
  int exit_code = aeroid::kExitOk;

  CLI::App* model = app.add_subcommand("model", "DAVE-ML aircraft models");
  model->require_subcommand(1);
  aeroid::AddModelCheckCommand(*model, &exit_code);
  aeroid::AddModelTrimCommand(*model, &exit_code);
  aeroid::AddSimulateCommand(app, &exit_code);
  aeroid::AddGradeCommand(app, &exit_code);
  aeroid::AddModelsCommand(app, &exit_code);
  aeroid::AddRunCommand(app, &exit_code);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? aeroid::kExitOk : aeroid::kExitBadUsage;
  }
  return exit_code;
}
