// `aeroid model trim --aircraft CONFIG.toml --altitude-m H --airspeed-mps V
//  [--turn-rate-dps R] [--sideslip-deg B] [--uncoordinated]`: trims the aircraft
// (model/trim.h) for steady level flight, a steady turn or a steady sideslip
// and prints the trimmed state and inputs. Exit 0 when trimmed within the
// input limits, 1 when converged outside them or not converged, 3 on a bad
// config.
#pragma once

#include <CLI/CLI.hpp>

namespace aeroid {

// Adds the `trim` subcommand to the `model` command; the run's exit code is
// stored in *exit_code.
void AddModelTrimCommand(CLI::App& model_command, int* exit_code);

}  // namespace aeroid
