// Outcome of a stage over a batch of items (files, maneuvers): one bad item
// fails alone with its reason, the rest go on, and the stage's exit code says
// whether anything failed.
#pragma once

#include <string>
#include <vector>

namespace aeroid {

struct ItemFailure {
  std::string item;    // file or maneuver id
  std::string reason;  // the InputError message: where, what, what to do
};

struct BatchOutcome {
  int items = 0;
  int succeeded = 0;
  std::vector<ItemFailure> failures;  // in item order, whatever the thread count
  bool ok() const { return failures.empty(); }
  // "12 of 13 succeeded; 1 failed:\n  m007.csv: ..." (each reason on its own line).
  std::string Report() const;
};

// Process exit codes of every stage executable.
enum ExitCode : int { kExitOk = 0, kExitSomeFailed = 1, kExitBadUsage = 2, kExitNothingDone = 3 };

}  // namespace aeroid
