// `aeroid model trim` (see model_trim_command.h): flags -> ModelTrimOptions ->
// RunModelTrim (pipeline/stages/model_trim.h) -> the side-by-side report.
#include "model_trim_command.h"

#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "core/error.h"
#include "core/units.h"
#include "stages/batch.h"
#include "stages/model_trim.h"

namespace aeroid {
namespace {

struct ModelTrimFlags {
  ModelTrimOptions options;
  double cas_kt = 0.0, altitude_ft = std::nan(""), turn_rate_dps = 0.0, sideslip_deg = 0.0;
  bool uncoordinated = false, full = false;
};

int RunModelTrimCommand(ModelTrimFlags flags) {
  try {
    ModelTrimOptions& o = flags.options;
    if (flags.cas_kt > 0.0) o.calibrated_airspeed_mps = flags.cas_kt * kKnotToMps;
    if (!std::isnan(flags.altitude_ft)) o.pressure_altitude_m = flags.altitude_ft * kFtToM;
    o.turn_rate_rad_s = flags.turn_rate_dps * kDegToRad;
    o.sideslip_rad = flags.sideslip_deg * kDegToRad;
    o.coordinated = !flags.uncoordinated;
    if (o.mach <= 0.0 && o.calibrated_airspeed_mps <= 0.0 && o.true_airspeed_mps <= 0.0)
      o.true_airspeed_mps = 150.0;  // the command's default speed
    if (std::isnan(o.pressure_altitude_m) && std::isnan(o.altitude_m)) o.altitude_m = 3000.0;
    const ModelTrimSummary s = RunModelTrim(o);
    std::cout << (flags.full ? s.FullReport() : s.BriefReport());
    return s.ok() ? kExitOk : kExitSomeFailed;
  } catch (const InputError& e) {
    std::cerr << "aeroid model trim: " << e.what() << "\n";
    return kExitNothingDone;
  }
}

}  // namespace

void AddModelTrimCommand(CLI::App& model_command, int* exit_code) {
  auto flags = std::make_shared<ModelTrimFlags>();
  ModelTrimOptions& o = flags->options;
  CLI::App* trim = model_command.add_subcommand(
      "trim",
      "Trim an aircraft for steady level flight, a steady turn or a steady sideslip; with "
      "--model or --increment, a priori and identified side by side");
  trim->add_option("--aircraft", o.aircraft,
                   "aircraft config (TOML, schemas/aircraft.md); default: the model's");
  trim->add_option("--model", o.model, "model artifact of aeroid-estimate (increment and K_e)");
  trim->add_option("--increment", o.increment,
                   "model-structure TOML whose initial values are the increment (e.g. a truth)");
  trim->add_option("--engine-scale", o.engine_scale,
                   "K_e of the identified aircraft (default: the model's, else the config's)");
  trim->add_option("--truth", o.truth,
                   "truth folder of an aeroid simulate archive: trim its truth aircraft too and "
                   "compare");
  trim->add_option("--mach", o.mach, "Mach number");
  trim->add_option("--cas-kt", flags->cas_kt, "calibrated airspeed, kn");
  trim->add_option("--cas-mps", o.calibrated_airspeed_mps, "calibrated airspeed, m/s");
  trim->add_option("--airspeed-mps", o.true_airspeed_mps, "true airspeed, m/s (default 150)");
  trim->add_option("--pressure-altitude-ft", flags->altitude_ft, "pressure altitude, ft");
  trim->add_option("--pressure-altitude-m", o.pressure_altitude_m, "pressure altitude, m");
  trim->add_option("--altitude-m", o.altitude_m, "geometric altitude, m (default 3000)");
  trim->add_option("--turn-rate-dps", flags->turn_rate_dps, "heading rate, deg/s (0 = straight)")
      ->capture_default_str();
  trim->add_option("--sideslip-deg", flags->sideslip_deg,
                   "held sideslip, deg (in a turn only with --uncoordinated)")
      ->capture_default_str();
  trim->add_flag("--uncoordinated", flags->uncoordinated,
                 "in a turn, hold --sideslip-deg instead of zeroing the lateral acceleration");
  trim->add_flag("--full", flags->full, "also print each trim's own report");
  trim->callback([flags, exit_code] { *exit_code = RunModelTrimCommand(*flags); });
}

}  // namespace aeroid
