// `aeroid run WORKFLOW [--dry-run] [--force STAGE]... [--only STAGE]
// [--maneuver STEM]... [--list] [-j N]`: runs a whole-archive workflow
// (schemas/workflow.md) make-style, skipping what is up to date by content
// (RunWorkflow, pipeline/workflow/run_workflow.h). Progress lines on stdout,
// one per event with the UTC time; the closing summary last.
// Exit codes: 0 done, 1 some inputs failed, 2 bad usage, 3 bad input.
#pragma once

#include <CLI/CLI.hpp>

namespace aeroid {

void AddRunCommand(CLI::App& app, int* exit_code);

}  // namespace aeroid
