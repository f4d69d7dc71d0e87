// Options validation and the brief report of the kinematic stage (see kinematic.h).
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "estimation/calibration.h"
#include "estimation/extended_kalman_filter.h"
#include "estimation/kinematic_model.h"
#include "stages/kinematic.h"

namespace aeroid {

bool KinematicOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  for (const auto& o : outputs) {
    bool known = false;
    for (const char* c : kKinOutputChannels) known |= o == c;
    if (!known)
      return fail("outputs: '" + o + "' is not one of airspeed alpha beta phi theta psi altitude");
  }
  for (const auto& f : free)
    if (FindKinematicGlobal(f) < 0)
      return fail("free: unknown instrument parameter '" + f +
                  "' (e.g. b_ax, k_alpha, tau_beta, dx_air)");
  for (const auto& f : free_local)
    if (FindKinematicLocal(f) < 0)
      return fail("free_local: unknown per-maneuver parameter '" + f +
                  "' (u0 .. h0, wind_n, wind_e, wind_d)");
  for (const auto& v : values) {
    const size_t eq = v.find('=');
    if (eq == std::string::npos) return fail("values: '" + v + "' is not name=value");
    const std::string name = v.substr(0, eq);
    if (FindKinematicGlobal(name) < 0) return fail("values: unknown parameter '" + name + "'");
    try {
      size_t used = 0;
      const double x = std::stod(v.substr(eq + 1), &used);
      if (!std::isfinite(x) || used != v.size() - eq - 1) throw std::invalid_argument("");
    } catch (const std::exception&) {
      return fail("values: '" + v + "' has no finite number after '='");
    }
  }
  if (!(max_delay > 0) || !std::isfinite(max_delay)) return fail("max_delay must be > 0 (s)");
  if (noise_cycles < 0) return fail("noise_cycles must be >= 0");
  if (noise_sweeps < 1) return fail("noise_sweeps must be >= 1");
  if (noise_cycle_maneuvers < 0) return fail("noise_cycle_maneuvers must be >= 0 (0 = all)");
  if (!(initial_velocity_sigma > 0) || !(initial_angle_sigma > 0) || !(initial_altitude_sigma > 0))
    return fail("initial_*_sigma must be > 0");
  if (!(flag_ratio > 1.0)) return fail("flag_ratio must be > 1");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(continuation_tolerance > 0.0 && continuation_tolerance < 1.0))
    return fail("continuation_tolerance must be in (0, 1)");
  if (!(gust_scale_length > 0) || !std::isfinite(gust_scale_length))
    return fail("gust_scale_length must be > 0 (m)");
  if (!(gust_rms > 0) || !std::isfinite(gust_rms)) return fail("gust_rms must be > 0 (m/s)");
  if (prediction != "heun" && prediction != "rk4")
    return fail("prediction must be \"heun\" or \"rk4\", not \"" + prediction + "\"");
  if (!(force_walk > 0) || !std::isfinite(force_walk))
    return fail("force_walk must be > 0 (m/s^2 per sqrt(s))");
  if (force_states && !gust_states)
    return fail("force_states needs gust_states = true (the force informs the gust states)");
  return true;
}

KinematicPrediction KinematicOptions::Prediction() const {
  return prediction == "rk4" ? KinematicPrediction::kRk4 : KinematicPrediction::kHeun;
}

std::string KinematicSummary::Report(bool console) const {
  std::string s = fmt::format(
      "kinematic consistency: {} maneuvers used ({} loaded, {} failed), {} free instrument "
      "parameters, {} per maneuver, rank {}\n",
      maneuvers_used, outcome.items, outcome.failures.size(), num_free_global, num_free_local,
      rank);
  if (noise_cycle_maneuvers > 0)
    s += fmt::format("noise cycles on {} of the {} maneuvers (a fixed subset), the last fit on all\n",
                     noise_cycle_maneuvers, maneuvers_used);
  if (!start_calibration.empty())
    s += fmt::format("fits started from the calibration {}\n", start_calibration);
  s += fmt::format("cost {:.6g} -> {:.6g} ({}{}{}){}\n", initial_cost, final_cost,
                   lm.message.empty() ? "no fit" : lm.message,
                   fit_iterations.empty()
                       ? std::string()
                       : fmt::format("; LM iterations per fit {}", fmt::join(fit_iterations, ", ")),
                   noise_evaluations.empty()
                       ? std::string()
                       : fmt::format("; filter runs per noise update {}",
                                     fmt::join(noise_evaluations, ", ")),
                   console ? fmt::format(", {:.2f} s", seconds) : "");
  s += "estimates (SI) +- Cramer-Rao bounds: colored = corrected for coloured residuals "
       "(Morelli-Klein), white = assuming white residuals, scaled by the fit's residual "
       "variance:\n";
  s += fmt::format("  {:<10} {:>13} {:>11} {:>11}\n", "", "value", "colored", "white");
  // In turbulence the air-data delays are biased late (MarkKnownBiases; see below).
  bool late = false;
  for (const auto& e : estimates) {
    const bool biased = e.biased;
    late |= biased;
    s += fmt::format("  {:<10} {:>13.6g} {:>11.4g} {:>11.4g} {:<6}{}\n", e.name, e.value,
                     e.crlb_colored, e.crlb_white, e.unit,
                     !e.identifiable ? "  NOT IDENTIFIABLE (held at start value)"
                     : biased        ? "  BIASED LATE in turbulence (see below)"
                                     : "");
  }
  if (!held_delays.empty()) {
    s += "air-data delays held at the aerodynamic mode's (" +
         std::filesystem::path(delays_model).filename().string() + "):";
    std::string sensitive;
    for (const KinematicHeldDelay& h : held_delays) {
      s += h.estimated ? fmt::format(" {} {:.4g} +- {:.2g} s", h.name, h.value, h.crlb_colored)
                       : fmt::format(" {} {:.4g} s (held there too)", h.name, h.value);
      if (h.tau_sensitive) sensitive += (sensitive.empty() ? "" : ", ") + h.name;
    }
    s += "\n";
    if (!sensitive.empty())
      s += "  WARNING: " + sensitive +
           " tau-sensitive in that model (moved by more than the bound between its last two "
           "tau cases): the held value may be off by more than its bound, and so may the vanes' "
           "scale factors and biases fitted with it held (k_alpha, k_beta, b_alpha, b_beta)\n";
  }
  s += "innovation rms per channel, before -> after:\n";
  for (int j = 0; j < kKinOutputs; ++j) {
    if (!std::isfinite(rms_before[j])) continue;
    s += fmt::format("  {:<9} {:>11.4g} -> {:<11.4g} {}\n", kKinOutputChannels[j], rms_before[j],
                     rms_after[j], KinematicGlobalUnit(kin::kBiasOut + j));
  }
  if (std::isfinite(gust_rms[0]))
    s += fmt::format("gust rms (body u v w): {:.3g} {:.3g} {:.3g} m/s\n", gust_rms[0], gust_rms[1],
                     gust_rms[2]);
  if (std::isfinite(force_rms[0]) || std::isfinite(force_rms[1]))
    s += fmt::format("force pseudo-measurement rms (normal side): {:.3g} {:.3g} m/s^2\n",
                     force_rms[0], force_rms[1]);
  if (late)
    s += "air-data delays: in turbulence the aircraft's response to a gust (accelerometers, "
         "rates) is correlated with the gust the vanes see, which the kinematic mode's gust "
         "states cannot model, so it takes the air data for late (demo's light turbulence: "
         "0.052 s for a true 0.04 s, 5 bounds); estimate them in the aerodynamic mode: "
         "aeroid-estimate instrument_delays = [\"alpha\", \"beta\"] (or [\"air_data\"]: one "
         "delay of airspeed, alpha and beta), then calibrate again with that model's delays "
         "held: aeroid-kinematic --delays_from_model MODEL (a workflow: recalibrate = true)\n";
  if (flagged.empty()) s += "flagged maneuvers: none\n";
  for (const auto& f : flagged) s += "flagged: " + f.item + ": " + f.reason + "\n";
  if (console && !outcome.ok())
    s += outcome.Counts() + "\n";
  else
    s += outcome.FailureLines();
  return s;
}

}  // namespace aeroid
