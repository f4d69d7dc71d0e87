// Batch outcome report (see batch.h).
#include "stages/batch.h"

#include <fmt/format.h>

namespace aeroid {

std::string BatchOutcome::Report() const {
  std::string s = fmt::format("{} of {} succeeded", succeeded, items);
  if (failures.empty()) return s;
  s += fmt::format("; {} failed:", failures.size());
  for (const auto& f : failures) s += fmt::format("\n  {}: {}", f.item, f.reason);
  return s;
}

}  // namespace aeroid
