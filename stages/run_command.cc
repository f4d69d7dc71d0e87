// The `aeroid run` subcommand (see run_command.h).
#include "run_command.h"

#include <filesystem>
#include <iostream>
#include <memory>

#include "core/error.h"
#include "stages/batch.h"
#include "workflow/run_workflow.h"

namespace aeroid {
namespace {

// --list: one line per unit, tab-separated: stage, unit, completion record,
// then the files it reads (what workflows/Snakefile builds its jobs from).
void PrintPlan(const Workflow& w) {
  for (const PlannedUnit& u : PlanWorkflow(w)) {
    std::cout << WorkflowStageName(u.stage) << '\t' << u.unit << '\t' << u.record;
    for (const std::string& in : u.inputs) std::cout << '\t' << in;
    std::cout << '\n';
  }
}

}  // namespace

void AddRunCommand(CLI::App& app, int* exit_code) {
  struct Args {
    std::string workflow;
    RunOptions options;
    bool list = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "run", "run a whole-archive workflow (schemas/workflow.md), skipping what is up to date");
  cmd->add_option("workflow", args->workflow, "workflow file (TOML), e.g. workflows/demo.toml")
      ->required();
  cmd->add_flag("--dry-run", args->options.dry_run, "say what would run and why; run nothing");
  cmd->add_option("--force", args->options.force,
                  "rerun this stage and every stage after it (repeatable)");
  cmd->add_option("--only", args->options.only,
                  "run this stage alone: ingest, kinematic, structure, estimate or validate");
  cmd->add_option("--maneuver", args->options.maneuvers,
                  "with --only ingest: just the raw file with this stem; with --only "
                  "validate: just its part of the validation, not the assembly (repeatable)");
  cmd->add_option("-j,--threads", args->options.num_threads,
                  "worker threads of every stage, 0 = all cores (artifacts do not depend on it)")
      ->default_val(0);
  cmd->add_flag("--list", args->list,
                "print the units of work (stage, unit, record, inputs; tab-separated) and exit");
  cmd->callback([args, exit_code] {
    try {
      const Workflow w = ReadWorkflow(args->workflow);
      if (args->list) {
        PrintPlan(w);
        *exit_code = kExitOk;
        return;
      }
      std::string error;
      if (!args->options.IsValid(&error)) {
        std::cerr << "aeroid run: " << error << "\n";
        *exit_code = kExitBadUsage;
        return;
      }
      const RunSummary s = RunWorkflow(w, args->options, [](const std::string& line) {
        std::cout << line << std::endl;
      });
      std::cout << s.BriefReport() << std::endl;
      *exit_code = s.ExitCode();
    } catch (const InputError& e) {
      std::cerr << "aeroid run: " << e.what() << "\n";
      *exit_code = kExitNothingDone;
    } catch (const std::filesystem::filesystem_error& e) {
      std::cerr << "aeroid run: " << e.what()
                << ". Check that the output folder is writable and has free space\n";
      *exit_code = kExitNothingDone;
    }
  });
}

}  // namespace aeroid
