// EstimateSummary::BriefReport.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "stages/estimate.h"

namespace aeroid {

namespace {
// Every case converged by itself: a schedule that is not "converged" then
// failed only by a cost jump, which the header must not call non-convergence.
bool EveryCaseConverged(const std::vector<EstimateCase>& cases) {
  for (const EstimateCase& c : cases)
    if (c.outcome != "converged") return false;
  return !cases.empty();
}
}  // namespace

std::string EstimateSummary::Report(bool console) const {
  const bool jump_only = !converged && EveryCaseConverged(cases);
  std::string s = fmt::format(
      "estimate: {} maneuvers, {} samples, {} cases, {}{}\n", maneuvers, samples, cases.size(),
      converged ? "converged" : jump_only ? "every case converged, but the schedule got worse"
                                          : "NOT converged",
      console ? fmt::format(" in {:.1f} s", seconds) : "");
  for (const EstimateCase& c : cases) {
    s += fmt::format("  tau {:>6.3g} s: {:>3} iterations, cost {:.6g}, {};", c.tau_s,
                     c.iterations, c.cost, c.message);
    for (const ChannelFit& f : c.fit) s += fmt::format(" {} {:.3g}", f.channel, f.rms);
    s += "\n";
  }
  if (!converged && !schedule_message.empty())
    s += (jump_only ? "  the schedule got worse: " : "  NOT converged: ") + schedule_message + "\n";
  s += "  weights W_j (SI):";
  for (const EstimateWeight& w : weights)
    s += fmt::format(" {} {:.3g} ({})", w.channel, w.rms, w.source);
  if (input_noise_draws > 0) {
    s += fmt::format("\n  input noise rms (SI, from the data; {} draws counted in the colored bounds):",
                     input_noise_draws);
    for (const auto& [name, rms] : input_noise) s += fmt::format(" {} {:.3g}", name, rms);
  } else {
    s += "\n  inputs taken as exact (input_noise_draws = 0): the bounds leave out their noise";
  }
  if (noise_bias_pairs > 0) {
    s += fmt::format(
        "\n  noise bias removed: the filter feeds the data's noise back into its states, which "
        "biases the fit; estimated by adding that noise once more ({} antithetic pairs: the inputs' "
        "levels above, the outputs' rms (SI, from the data)",
        noise_bias_pairs);
    for (const auto& [name, rms] : output_noise) s += fmt::format(" {} {:.3g}", name, rms);
    s += ") and subtracted: the noise bias column, in colored bounds";
  } else if (!noise_bias_message.empty()) {
    s += "\n  noise bias not removed: " + noise_bias_message;
  }
  s += std::isinf(velocity_tau_s)
           ? std::string("\n  velocity states: the case's tau (no turbulence estimated)")
           : fmt::format("\n  velocity states: tau {:.3g} s (from the calibration's gust estimate "
                         "or velocity_tau_s), the other states the case's",
                         velocity_tau_s);
  if (!delay_start.empty()) s += "\n  air-data delays: " + delay_start;
  s += calibration_directions > 0
           ? fmt::format("\n  calibration uncertainty counted in the colored bounds ({} directions of "
                         "its covariance)",
                         calibration_directions)
           : std::string("\n  calibration taken as exact (none given, calibration_uncertainty = "
                         "false or sensor_model = cg): the bounds leave out its uncertainty");
  s += "\n  estimates +- Cramer-Rao bounds: colored = corrected for coloured residuals "
       "(Morelli-Klein), for input noise and for the calibration's uncertainty";
  if (noise_bias_pairs > 1) s += ", with the noise bias's own scatter";
  s += ", white = assuming white residuals and exact inputs, "
       "scaled by the fit's residual variance; * = colored bound larger than the value";
  const bool shifts = tau_previous_s > 0.0;
  if (shifts)
    s += fmt::format("; tau move = change from the tau = {:g} s case to the tau = {:g} s case, in "
                     "colored bounds; ~ = more than one bound",
                     tau_previous_s, tau_final_s);
  s += ":\n";
  const bool biases = noise_bias_pairs > 0;
  s += fmt::format("    {:<24} {:>13} {:>13} {:>13}{}{}\n", "", "value", "colored", "white",
                   shifts ? fmt::format(" {:>9}", "tau move") : "",
                   biases ? fmt::format(" {:>10}", "noise bias") : "");
  int held = 0, beyond = 0;
  std::vector<const EstimateParameter*> sensitive;
  for (const EstimateParameter& p : parameters) {
    if (p.not_excited) {
      ++held;
      continue;
    }
    std::string move;
    if (shifts)
      move = std::isfinite(p.tau_shift) ? fmt::format(" {:>9.2f}", p.tau_shift)
                                        : fmt::format(" {:>9}", "-");
    if (biases)
      move += p.crlb_colored > 0.0 && std::isfinite(p.crlb_colored)
                  ? fmt::format(" {:>+10.2f}", p.noise_bias / p.crlb_colored)
                  : fmt::format(" {:>10}", "-");
    std::string marks = std::string(p.flagged ? " *" : "") + (p.tau_sensitive ? " ~" : "") +
                        (p.beyond_envelope ? " e" : "");
    beyond += p.beyond_envelope;
    s += fmt::format("    {:<24} {:>13.6g} {:>13.3g} {:>13.3g}{}{}\n", p.name, p.value,
                     p.crlb_colored, p.crlb_white, move, marks);
    if (p.tau_sensitive) sensitive.push_back(&p);
  }
  if (!sensitive.empty()) {
    // The largest moves first, a few of them: the table has every one.
    std::stable_sort(sensitive.begin(), sensitive.end(),
                     [](const EstimateParameter* a, const EstimateParameter* b) {
                       return a->tau_shift > b->tau_shift;
                     });
    constexpr size_t kShown = 8;
    s += fmt::format(
        "  tau-sensitive: {} of {} estimates moved by more than their colored bound from the tau = "
        "{:g} s case to the last; their bounds do not cover the filter's time constant, and the "
        "error may be larger than they say:",
        sensitive.size(), parameters.size() - held, tau_previous_s);
    for (size_t i = 0; i < sensitive.size() && i < kShown; ++i)
      s += fmt::format("{}{} {:.1f}", i ? ", " : " ", sensitive[i]->name, sensitive[i]->tau_shift);
    if (sensitive.size() > kShown) s += fmt::format(" and {} more (~ above)", sensitive.size() - kShown);
    s += "\n";
  }
  if (beyond > 0)
    s += fmt::format(
        "  beyond the flown envelope ({}): {} estimates (e above) are knots with no data beyond "
        "them; their values are the splines' extrapolation of the data, and their bounds hold only "
        "as far as the splines' shape does\n",
        envelope, beyond);
  if (held > 0) {
    s += fmt::format("  not excited by the data, held at their start value ({}):\n", held);
    for (const EstimateParameter& p : parameters)
      if (p.not_excited)
        s += fmt::format("    {:<24} {:>13.6g} ({} samples in its support)\n", p.name, p.value,
                         p.exciting_samples);
  }
  s += UnmodelledControlsNote(unmodelled_controls, "  ");
  auto oe = [&](double cost, int diverged) {
    if (diverged == 0) return fmt::format("{:.6g}", cost);
    if (diverged >= maneuvers) return fmt::format("diverged in all {} maneuvers", maneuvers);
    return fmt::format("{:.6g} (diverged in {} of {} maneuvers, not counted)", cost, diverged,
                       maneuvers);
  };
  s += fmt::format("  output error (tau = inf) cost: a priori {}, identified {}\n",
                   oe(output_error_cost_apriori, output_error_diverged_apriori),
                   oe(output_error_cost_identified, output_error_diverged_identified));
  if (!maneuver_fits.empty()) s += ManeuverFitTable(maneuver_fits, 10);
  if (!outcome.ok()) s += "  " + (console ? outcome.Counts() : outcome.Report()) + "\n";
  if (!artifact.empty()) s += "  wrote " + artifact + "\n";
  return s;
}

}  // namespace aeroid
