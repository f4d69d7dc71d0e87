// `aeroid model trim` (see model_trim.h).
#include "stages/model_trim.h"

#include <cmath>
#include <memory>
#include <filesystem>
#include <optional>

#include <fmt/format.h>

#include "core/error.h"
#include "core/standard_air_data.h"
#include "core/units.h"
#include "estimation/increment_binding.h"
#include "estimation/model_artifact.h"
#include "io/options_toml.h"
#include "model/aircraft_config.h"
#include "model/model_structure.h"

namespace aeroid {

bool ModelTrimOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    *error = m;
    return false;
  };
  if (aircraft.empty() && model.empty())
    return fail("give the aircraft config (aircraft), or a model artifact (model) that names it");
  if (!model.empty() && !increment.empty())
    return fail("give a model artifact or an increment file, not both");
  if (!(engine_scale == 0.0 || (engine_scale > 0.0 && engine_scale <= 1.5)))
    return fail("engine_scale must be in (0, 1.5], or 0 for the model's, got " +
                fmt::format("{}", engine_scale));
  const int speeds = (mach > 0.0) + (calibrated_airspeed_mps > 0.0) + (true_airspeed_mps > 0.0);
  if (speeds != 1)
    return fail("give exactly one speed: mach, calibrated airspeed or true airspeed (" +
                std::to_string(speeds) + " given)");
  if (mach < 0.0 || mach >= 1.0) return fail("mach must be in (0, 1) (subsonic relations)");
  if (calibrated_airspeed_mps < 0.0 || true_airspeed_mps < 0.0)
    return fail("airspeeds must be > 0");
  const bool hp = !std::isnan(pressure_altitude_m), z = !std::isnan(altitude_m);
  if (hp == z) return fail("give exactly one altitude: pressure altitude or geometric altitude");
  const double h = hp ? pressure_altitude_m : altitude_m;
  if (!(h >= -500.0 && h <= 20000.0)) return fail("altitude must be in [-500, 20000] m");
  return true;
}

TrimOptions TrimOptionsFor(const ModelTrimOptions& o, std::string* condition) {
  // Standard day: the pressure altitude is the geopotential one, and the
  // model's atmosphere (model/atmosphere.h) at the geometric altitude gives
  // back its pressure and temperature.
  const double hp = !std::isnan(o.pressure_altitude_m)
                        ? o.pressure_altitude_m
                        : o.altitude_m * kIsaEarthRadius / (kIsaEarthRadius + o.altitude_m);
  const double t = StandardTemperatureAtPressureAltitude(hp);
  TrimOptions trim;
  trim.altitude_m = GeometricAltitudeFromPressureAltitude(hp, t);
  double mach = o.mach;
  if (o.calibrated_airspeed_mps > 0.0) {
    mach = MachFromCalibratedAirspeed(o.calibrated_airspeed_mps, hp);
    if (std::isnan(mach))
      throw InputError("model trim", "calibrated airspeed " +
                                         fmt::format("{:.1f} m/s", o.calibrated_airspeed_mps) +
                                         " is supersonic at this altitude",
                       "Give a subsonic speed");
  }
  trim.airspeed_mps =
      o.true_airspeed_mps > 0.0 ? o.true_airspeed_mps : TrueAirspeedFromMach(mach, t);
  if (o.true_airspeed_mps > 0.0) mach = o.true_airspeed_mps / SpeedOfSound(t);
  trim.turn_rate_rad_s = o.turn_rate_rad_s;
  trim.sideslip_rad = o.sideslip_rad;
  trim.coordinated = o.coordinated;
  *condition = fmt::format(
      "Mach {:.4f}, CAS {:.2f} m/s ({:.1f} kn), TAS {:.2f} m/s at pressure altitude {:.1f} m "
      "({:.0f} ft), geometric {:.1f} m, standard day ({:.2f} K)",
      mach, CalibratedAirspeedFromMach(mach, hp), CalibratedAirspeedFromMach(mach, hp) / kKnotToMps,
      trim.airspeed_mps, hp, hp / kFtToM, trim.altitude_m, t);
  return trim;
}

namespace {

std::string Termination(const TrimResult& r) {
  if (!r.converged) return "not_converged";
  return r.within_limits ? "converged" : "outside_limits";
}

}  // namespace

ModelTrimSummary RunModelTrim(const ModelTrimOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("model trim options", error, "Fix the option");
  ModelTrimSummary s;
  s.trim = TrimOptionsFor(options, &s.condition);
  std::optional<ModelArtifact> artifact;
  if (!options.model.empty()) artifact = ReadModelArtifact(options.model);
  std::string aircraft_path = options.aircraft;
  if (aircraft_path.empty()) {
    aircraft_path = artifact->aircraft_source;
    if (aircraft_path.empty())
      throw InputError(options.model, "the model artifact names no aircraft config",
                       "Give --aircraft");
  }
  s.a_priori = LoadAircraftConfig(aircraft_path);
  s.a_priori_trim = Trim(s.a_priori, s.trim);
  s.termination = Termination(s.a_priori_trim);

  // The increment: referenced by the identified aircraft, so it lives as long
  // as the summary (shared pointer held in the bound model's closure).
  std::shared_ptr<IncrementModel> increment;
  Eigen::VectorXd theta;
  if (artifact) {
    increment = std::make_shared<IncrementModel>(
        LoadModelStructureString(artifact->structure_toml, options.model + " structure"));
    theta = artifact->parameter_values;
    if (theta.size() != static_cast<int>(increment->parameter_values().size()))
      throw InputError(options.model,
                       fmt::format("the artifact has {} parameter values for a structure of {}",
                                   theta.size(), increment->parameter_values().size()),
                       "Re-run the estimate stage");
    s.identified_engine_scale = artifact->engine_scale;
    s.increment_source = options.model;
  } else if (!options.increment.empty()) {
    increment = std::make_shared<IncrementModel>(LoadModelStructure(options.increment));
    theta = Eigen::Map<const Eigen::VectorXd>(increment->parameter_values().data(),
                                              increment->parameter_values().size());
    s.identified_engine_scale = s.a_priori.engine_scale;
    s.increment_source = options.increment;
  }
  if (options.engine_scale > 0.0) s.identified_engine_scale = options.engine_scale;
  if (increment || options.engine_scale > 0.0) {
    s.identified = increment ? WithIncrement(s.a_priori, *increment,
                                             std::span<const double>(theta.data(), theta.size()))
                             : s.a_priori;
    s.identified.engine_scale = s.identified_engine_scale;
    s.identified_trim = Trim(s.identified, s.trim);
    s.has_identified = true;
    if (s.termination == "converged") s.termination = Termination(s.identified_trim);
  }
  s.keep_alive = increment;

  if (!options.truth.empty()) {
    // The simulator's truth: the same baseline with truth/increment.toml at
    // its initial values and truth.toml's K_e.
    const std::filesystem::path dir(options.truth);
    const std::string truth_toml = (dir / "truth.toml").string();
    const toml::table t = ParseTomlFile(truth_toml);
    const auto k_e = t["engine_scale"].value<double>();
    if (!k_e || !(*k_e > 0.0 && *k_e <= 1.5))
      throw InputError(truth_toml, "no engine_scale in (0, 1.5]",
                       "Give the truth folder of an aeroid simulate archive");
    const std::string inc_name = t["increment"].value_or(std::string("increment.toml"));
    auto truth_increment =
        std::make_shared<IncrementModel>(LoadModelStructure((dir / inc_name).string()));
    const std::vector<double>& tv = truth_increment->parameter_values();
    s.truth = WithIncrement(s.a_priori, *truth_increment, std::span<const double>(tv.data(), tv.size()));
    s.truth_engine_scale = *k_e;
    s.truth.engine_scale = *k_e;
    s.truth_trim = Trim(s.truth, s.trim);
    s.has_truth = true;
    s.truth_source = options.truth;
    s.truth_keep_alive = truth_increment;
    if (s.termination == "converged") s.termination = Termination(s.truth_trim);
  }
  return s;
}

std::string ModelTrimSummary::BriefReport() const {
  std::string out = fmt::format("Trim of {} at {}\n", a_priori.name, condition);
  if (has_identified)
    out += fmt::format("identified: {} with K_e = {:.4f}\n",
                       increment_source.empty() ? "no increment" : increment_source,
                       identified_engine_scale);
  if (has_truth) out += fmt::format("truth: {} with K_e = {:.4f}\n", truth_source, truth_engine_scale);
  auto row = [&](const std::string& name, double a, double b, double c, const char* unit) {
    if (has_identified && has_truth)
      out += fmt::format("  {:<14} {:>12.5f} {:>12.5f} {:>12.5f} {:>14.5f} {}\n", name, a, b, c, b - c,
                         unit);
    else if (has_identified || has_truth)
      out += fmt::format("  {:<14} {:>12.5f} {:>12.5f} {:>12.5f} {}\n", name, a,
                         has_identified ? b : c, (has_identified ? b : c) - a, unit);
    else
      out += fmt::format("  {:<14} {:>12.5f} {}\n", name, a, unit);
  };
  if (has_identified && has_truth)
    out += fmt::format("  {:<14} {:>12} {:>12} {:>12} {:>14}\n", "", "a priori", "identified",
                       "truth", "ident. - truth");
  else if (has_identified || has_truth)
    out += fmt::format("  {:<14} {:>12} {:>12} {:>12}\n", "", "a priori",
                       has_identified ? "identified" : "truth", "difference");
  else
    out += fmt::format("  {:<14} {:>12}\n", "", "a priori");
  const TrimResult& a = a_priori_trim;
  const TrimResult& b = has_identified ? identified_trim : a_priori_trim;
  const TrimResult& c = has_truth ? truth_trim : a_priori_trim;
  constexpr double d = 1.0 / kDegToRad;
  row("alpha", a.alpha * d, b.alpha * d, c.alpha * d, "deg");
  row("theta", a.theta * d, b.theta * d, c.theta * d, "deg");
  row("beta", a.beta * d, b.beta * d, c.beta * d, "deg");
  row("phi", a.phi * d, b.phi * d, c.phi * d, "deg");
  for (int i = 0; i < a_priori.num_inputs(); ++i) {
    const std::string& name = a_priori.inputs[i];
    const int j = has_identified ? identified.InputIndex(name) : i;
    const int l = has_truth ? truth.InputIndex(name) : i;
    const bool angle = name.rfind("delta_", 0) == 0;
    const double k = angle ? d : 1.0;
    row(name, a.inputs[i] * k, b.inputs[j] * k, c.inputs[l] * k, angle ? "deg" : "");
  }
  std::string terms = fmt::format("  {:<14} {:>12}", "termination", Termination(a));
  std::string residuals = fmt::format("  {:<14} {:>12.3g}", "max residual", a.max_residual);
  for (const auto& [has, r] : {std::pair<bool, const TrimResult*>{has_identified, &b},
                               std::pair<bool, const TrimResult*>{has_truth, &c}})
    if (has) {
      terms += fmt::format(" {:>12}", Termination(*r));
      residuals += fmt::format(" {:>12.3g}", r->max_residual);
    }
  out += terms + "\n" + residuals + "\n";
  return out;
}

std::string ModelTrimSummary::FullReport() const {
  std::string out = BriefReport() + "\na priori:\n" + a_priori_trim.BriefReport(a_priori);
  if (has_identified) out += "\nidentified:\n" + identified_trim.BriefReport(identified);
  if (has_truth) out += "\ntruth:\n" + truth_trim.BriefReport(truth);
  return out;
}

}  // namespace aeroid
