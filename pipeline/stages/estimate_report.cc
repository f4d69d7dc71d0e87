// EstimateSummary::BriefReport.
#include <fmt/format.h>

#include "stages/estimate.h"

namespace aeroid {

std::string EstimateSummary::BriefReport() const {
  std::string s =
      fmt::format("estimate: {} maneuvers, {} samples, {} cases, {} in {:.1f} s\n", maneuvers,
                  samples, cases.size(), converged ? "converged" : "NOT converged", seconds);
  for (const EstimateCase& c : cases) {
    s += fmt::format("  tau {:>6.3g} s: {:>3} iterations, cost {:.6g};", c.tau_s, c.iterations,
                     c.cost);
    for (const ChannelFit& f : c.fit) s += fmt::format(" {} {:.3g}", f.channel, f.rms);
    s += "\n";
  }
  s += "  estimates (Cramer-Rao bound; * = bound larger than the value):\n";
  for (const EstimateParameter& p : parameters)
    s += fmt::format("    {:<24} {:>13.6g} +- {:<11.3g}{}\n", p.name, p.value, p.std_error,
                     p.flagged ? " *" : "");
  s += fmt::format("  output error (tau = inf) cost: a priori {:.6g}, identified {:.6g}\n",
                   output_error_cost_apriori, output_error_cost_identified);
  if (!outcome.ok()) s += "  " + outcome.Report() + "\n";
  if (!artifact.empty()) s += "  wrote " + artifact + "\n";
  return s;
}

}  // namespace aeroid
