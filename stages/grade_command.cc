// The `aeroid grade` subcommand (see grade_command.h).
#include "grade_command.h"

#include <iostream>
#include <memory>

#include "core/error.h"
#include "stages/batch.h"
#include "stages/truth_grading.h"

namespace aeroid {

void AddGradeCommand(CLI::App& app, int* exit_code) {
  struct Flags {
    std::string truth, model, calibration;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* cmd = app.add_subcommand(
      "grade", "compare identified values with a synthetic archive's truth, in bounds");
  cmd->add_option("--truth", flags->truth, "the archive's truth folder (aeroid simulate)")
      ->required();
  cmd->add_option("--model", flags->model, "model artifact of aeroid-estimate");
  cmd->add_option("--calibration", flags->calibration, "calibration artifact of aeroid-kinematic");
  cmd->callback([flags, exit_code] {
    try {
      if (flags->model.empty() && flags->calibration.empty())
        throw InputError("aeroid grade", "nothing to grade", "Give --model and/or --calibration");
      if (!flags->calibration.empty())
        std::cout << GradingReport("calibration (" + flags->calibration + ")",
                                   GradeCalibrationAgainstTruth(flags->calibration, flags->truth));
      if (!flags->model.empty()) {
        std::vector<std::string> no_truth;
        const std::vector<GradedEstimate> graded =
            GradeModelAgainstTruth(flags->model, flags->truth, flags->calibration, &no_truth);
        std::cout << GradingReport("estimates (" + flags->model + ")", graded, no_truth);
      }
      *exit_code = kExitOk;
    } catch (const InputError& e) {
      std::cerr << "aeroid grade: " << e.what() << "\n";
      *exit_code = kExitNothingDone;
    }
  });
}

}  // namespace aeroid
