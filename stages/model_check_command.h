// `aeroid model check FILE.dml [--verbose]`: evaluates every checkData
// staticShot of a DAVE-ML file (CheckStaticShots, model/daveml_checkcases.h),
// prints each case and the worst error against its tolerance, and exits
// non-zero on any miss (1) or on a file that cannot be read or compiled (3).
#pragma once

#include <CLI/CLI.hpp>

namespace aeroid {

// Adds the `check` subcommand to the `model` command; on success of the run the
// command's exit code is stored in *exit_code.
void AddModelCheckCommand(CLI::App& model_command, int* exit_code);

}  // namespace aeroid
