// `aeroid model trim` as a library function: trims an aircraft a priori
// (its config: DAVE-ML baseline and engine) and, when an increment is given,
// the same aircraft with it, side by side. The increment comes from a model
// artifact of the estimate stage (its identified values and K_e) or from a
// model-structure file (its `initial` values, e.g. the simulator's truth);
// `engine_scale` overrides K_e. With `truth` (a synthetic archive's truth
// folder, `aeroid simulate`'s <archive>/truth) the simulator's truth aircraft
// (its increment.toml and K_e) is trimmed too, and the identified trim is
// compared with it. The flight condition is given as users have
// it: Mach, calibrated or true airspeed, at a pressure altitude (standard
// day, core/standard_air_data.h) or a geometric one.
//
//   ModelTrimOptions o;
//   o.model = "demo-output/model.h5";
//   o.mach = 0.35;  o.pressure_altitude_m = 8000 * kFtToM;
//   ModelTrimSummary s = RunModelTrim(o);
//   std::cout << s.FullReport();   // a priori | identified | difference
#pragma once

#include <limits>
#include <memory>
#include <string>

#include "model/aircraft.h"
#include "model/increment_model.h"
#include "model/trim.h"

namespace aeroid {

struct ModelTrimOptions {
  std::string aircraft;   // aircraft config (TOML); "" = the model artifact's aircraft
  std::string model;      // model artifact (aeroid.model) whose increment and K_e are trimmed
  std::string increment;  // or a model-structure TOML whose initial values are the increment
  double engine_scale = 0.0;  // K_e of the identified aircraft, (0, 1.5]; 0 = the model's (or 1)
  std::string truth;  // truth folder of a synthetic archive (increment.toml, truth.toml), "" = none
  // Speed: exactly one of these > 0.
  double mach = 0.0;                     // Mach number, < 1
  double calibrated_airspeed_mps = 0.0;  // CAS, m/s (subsonic)
  double true_airspeed_mps = 0.0;        // TAS, m/s
  // Altitude: a pressure altitude (m), or, when NaN, the geometric one.
  double pressure_altitude_m = std::numeric_limits<double>::quiet_NaN();
  double altitude_m = std::numeric_limits<double>::quiet_NaN();  // geometric, m
  double turn_rate_rad_s = 0.0;  // heading rate, 0 = straight
  double sideslip_rad = 0.0;     // held sideslip (uncoordinated or straight)
  bool coordinated = true;

  template <typename V>
  void VisitFields(V& v) {
    v("aircraft", aircraft, "aircraft config (\"\" = the model artifact's)", "");
    v("model", model, "model artifact whose increment and K_e are trimmed", "");
    v("increment", increment, "or a model-structure file whose initial values are the increment",
      "");
    v("engine_scale", engine_scale, "K_e of the identified aircraft (0 = the model's)", "1");
    v("truth", truth, "truth folder of a synthetic archive, trimmed too (\"\" = none)", "");
    v("mach", mach, "Mach number (one speed > 0)", "1");
    v("calibrated_airspeed_mps", calibrated_airspeed_mps, "calibrated airspeed", "m/s");
    v("true_airspeed_mps", true_airspeed_mps, "true airspeed", "m/s");
    v("pressure_altitude_m", pressure_altitude_m, "pressure altitude (standard day)", "m");
    v("altitude_m", altitude_m, "geometric altitude (instead)", "m");
    v("turn_rate_rad_s", turn_rate_rad_s, "heading rate, 0 = straight", "rad/s");
    v("sideslip_rad", sideslip_rad, "held sideslip", "rad");
    v("coordinated", coordinated, "in a turn, zero lateral specific force", "");
  }
  bool IsValid(std::string* error) const;
};

struct ModelTrimSummary {
  // "converged" (every trim converged within the limits), "outside_limits",
  // or "not_converged".
  std::string termination;
  std::string condition;  // the flight condition in words
  TrimOptions trim;       // what was trimmed: geometric altitude and true airspeed
  Aircraft a_priori, identified;
  TrimResult a_priori_trim, identified_trim;
  bool has_identified = false;
  // The truth aircraft of a synthetic archive (options.truth), trimmed alike.
  Aircraft truth;
  TrimResult truth_trim;
  bool has_truth = false;
  double truth_engine_scale = 1.0;
  std::string truth_source;
  std::string increment_source;  // model artifact or structure file
  double identified_engine_scale = 1.0;
  // The increment the identified aircraft references (model/WithIncrement).
  std::shared_ptr<const IncrementModel> keep_alive, truth_keep_alive;
  bool ok() const { return termination == "converged"; }
  std::string BriefReport() const;  // the side-by-side table
  std::string FullReport() const;   // and each trim's own report
};

// Throws InputError for bad options or files (naming them).
ModelTrimSummary RunModelTrim(const ModelTrimOptions& options);

// The trim options of a flight condition: geometric altitude and true
// airspeed from the speed and altitude the options give (standard day).
TrimOptions TrimOptionsFor(const ModelTrimOptions& options, std::string* condition);

}  // namespace aeroid
