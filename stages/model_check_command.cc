// `aeroid model check` (see model_check_command.h).
#include "model_check_command.h"

#include <iostream>
#include <memory>
#include <string>

#include "core/error.h"
#include "model/daveml_checkcases.h"
#include "model/daveml_model.h"
#include "stages/batch.h"

namespace aeroid {
namespace {

struct ModelCheckFlags {
  std::string file;
  bool verbose = false;
};

int RunModelCheck(const ModelCheckFlags& flags) {
  try {
    const DaveMlModel model = LoadDaveMl(flags.file);
    const StaticShotReport report = CheckStaticShots(model);
    std::cout << model.source() << ": '" << model.title() << "', " << model.num_inputs()
              << " inputs, " << model.num_outputs() << " outputs, "
              << model.plan().instructions.size() << " instructions\n";
    std::cout << (flags.verbose ? report.FullReport() : report.BriefReport());
    if (report.cases.empty()) return kExitNothingDone;
    return report.ok() ? kExitOk : kExitSomeFailed;
  } catch (const InputError& e) {
    std::cerr << "aeroid model check: " << e.what() << "\n";
    return kExitNothingDone;
  }
}

}  // namespace

void AddModelCheckCommand(CLI::App& model_command, int* exit_code) {
  auto flags = std::make_shared<ModelCheckFlags>();
  CLI::App* check = model_command.add_subcommand(
      "check", "Evaluate every checkData staticShot of a DAVE-ML file against its tolerances");
  check->add_option("file", flags->file, "DAVE-ML (.dml) file")->required();
  check->add_flag("--verbose,-v", flags->verbose, "Print every output signal of every case");
  check->callback([flags, exit_code] { *exit_code = RunModelCheck(*flags); });
}

}  // namespace aeroid
