// StructureSummary::BriefReport and FullReport.
#include <fmt/format.h>

#include "stages/structure.h"

namespace aeroid {

std::string StructureSummary::Report(bool console) const {
  std::string s = fmt::format(
      "structure: {} maneuvers, {} samples, {} candidates, linearised at the {} (cost {:.6g}){}\n",
      maneuvers, samples, candidates, linearisation_point, cost,
      console ? fmt::format(", {:.1f} s", seconds) : "");
  for (const EquationSelection& e : selection.equations) {
    const int k = e.choice.recommended_size;
    s += fmt::format("  {:<8} size {} of {} ({}): {}\n", e.name, k, e.search.candidates.size(),
                     e.choice.criterion, e.choice.reason);
    s += fmt::format("           proven optimal at {} of {} sizes, {} nodes\n",
                     e.search.num_proven(), e.search.sizes.size(), e.search.nodes_expanded);
    if (!e.choice.disagreement.empty())
      s += "           criteria disagree: " + e.choice.disagreement + "\n";
  }
  s += fmt::format("  {} parameters selected:", selected.size());
  for (const std::string& n : selected) s += " " + n;
  s += "\n";
  if (!kept_beyond_envelope.empty()) {
    s += fmt::format(
        "  {} of them kept with their terms beyond the flown envelope ({}): the search left them "
        "out, but held at zero they would bend their splines inside the envelope; their values "
        "are the splines' extrapolation of the data:",
        kept_beyond_envelope.size(), envelope);
    for (size_t i = 0; i < kept_beyond_envelope.size() && i < 12; ++i)
      s += " " + kept_beyond_envelope[i];
    if (kept_beyond_envelope.size() > 12)
      s += fmt::format(" and {} more", kept_beyond_envelope.size() - 12);
    s += "\n";
  }
  s += UnmodelledControlsNote(unmodelled_controls, "  ");
  if (!selection.all_proven)
    s += "  some sizes are only the best found within the time budget (see the tables)\n";
  if (!outcome.ok()) s += "  " + (console ? outcome.Counts() : outcome.Report()) + "\n";
  if (!artifact.empty()) s += "  wrote " + artifact + "\n";
  return s;
}

std::string StructureSummary::FullReport() const {
  std::string s = BriefReport();
  for (const EquationSelection& e : selection.equations) s += "\n" + e.Table();
  return s;
}

}  // namespace aeroid
