// FindUnmodelledControls and its note (see unmodelled_controls.h).
#include "estimation/unmodelled_controls.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace aeroid {

std::vector<UnmodelledControl> FindUnmodelledControls(const IncrementModel& model,
                                                      const Aircraft& apriori,
                                                      const std::vector<Maneuver>& maneuvers) {
  std::vector<UnmodelledControl> out;
  for (const IncrementVariableInfo& info : IncrementVariableTable()) {
    // The controls: bound to the channel of their name (increment_binding.cc).
    if (info.derived || static_cast<int>(info.id) <= static_cast<int>(IncrementVariable::kR))
      continue;
    if (model.UsesVariable(info.id)) continue;
    const std::string name(info.name);
    UnmodelledControl c;
    c.channel = name;
    c.in_apriori = apriori.InputIndex(name) >= 0;
    for (const Maneuver& m : maneuvers) {
      const auto it = m.channels.find(name);
      if (it == m.channels.end()) continue;
      ++c.maneuvers_with_channel;
      double lo = INFINITY, hi = -INFINITY;
      for (const double x : it->second) {
        if (!std::isfinite(x)) continue;
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
      if (!(hi >= lo)) continue;
      const double span = hi - lo;
      if (span > kControlMovesAbove) ++c.maneuvers_moving;
      c.largest_span = std::max(c.largest_span, span);
    }
    if (c.maneuvers_moving > 0) out.push_back(c);
  }
  return out;
}

std::string UnmodelledControlsNote(const std::vector<UnmodelledControl>& controls,
                                   const std::string& indent) {
  std::string s, apriori_only;
  for (const UnmodelledControl& c : controls) {
    const bool angle = c.channel != "gear";
    const std::string moves = fmt::format(
        "moves in {} of {} maneuvers, by up to {:.3g}{}", c.maneuvers_moving,
        c.maneuvers_with_channel, angle ? c.largest_span * 180.0 / M_PI : c.largest_span,
        angle ? " deg" : "");
    if (c.in_apriori) {
      apriori_only += fmt::format("{}{} ({})", apriori_only.empty() ? "" : ", ", c.channel, moves);
      continue;
    }
    s += fmt::format(
        "{}UNMODELLED: {} {}; neither the a priori model nor any increment term uses it: "
        "what it does to the aircraft goes into the other estimates, and their bounds do not "
        "cover that. Add a term with multiplier = \"{}\" (e.g. on CD, CL and Cm) to the "
        "structure\n",
        indent, c.channel, moves, c.channel);
  }
  if (!apriori_only.empty())
    s += fmt::format("{}taken as exact from the a priori model (no increment term): {}\n", indent,
                     apriori_only);
  return s;
}

}  // namespace aeroid
