// `aeroid models`: the model archive (pipeline/archive/model_archive.h).
//   aeroid models list [--aircraft NAME] [--tag TAG]
//   aeroid models show ID
//   aeroid models diff ID ID
//   aeroid models tag ID NAME
//   aeroid models export ID --format daveml|c|structure --output PATH [--aircraft A.toml]
//   aeroid models register MODEL.h5          (a model written before, or elsewhere)
//   aeroid models metrics VALIDATION.h5      (attach a validation's metrics to its model)
// Every subcommand takes --archive DIR (default: $AEROID_ARCHIVE, else
// ./aeroid-archive). ID is a full id, a unique prefix of 4+ hex digits, or a tag.
#pragma once

#include <CLI/CLI.hpp>

namespace aeroid {

void AddModelsCommand(CLI::App& app, int* exit_code);

}  // namespace aeroid
