// `aeroid simulate --config sim.toml --output DIR [--maneuvers N] [--seed S]
// [--threads T]`: writes a synthetic flight-test archive with a known truth
// (RunSimulate, pipeline/stages/simulate.h) and prints its summary.
#pragma once

#include <CLI/CLI.hpp>

namespace aeroid {

void AddSimulateCommand(CLI::App& app, int* exit_code);

}  // namespace aeroid
