// `aeroid model trim` (see model_trim_command.h).
#include "model_trim_command.h"

#include <iostream>
#include <memory>
#include <string>

#include "core/error.h"
#include "core/units.h"
#include "model/aircraft_config.h"
#include "model/trim.h"
#include "stages/batch.h"

namespace aeroid {
namespace {

struct ModelTrimFlags {
  std::string aircraft;
  double altitude_m = 3000.0;
  double airspeed_mps = 150.0;
  double turn_rate_dps = 0.0;
  double sideslip_deg = 0.0;
  bool uncoordinated = false;
};

int RunModelTrim(const ModelTrimFlags& flags) {
  try {
    const Aircraft aircraft = LoadAircraftConfig(flags.aircraft);
    TrimOptions options;
    options.altitude_m = flags.altitude_m;
    options.airspeed_mps = flags.airspeed_mps;
    options.turn_rate_rad_s = flags.turn_rate_dps * kDegToRad;
    options.sideslip_rad = flags.sideslip_deg * kDegToRad;
    options.coordinated = !flags.uncoordinated;
    const TrimResult result = Trim(aircraft, options);
    std::cout << result.BriefReport(aircraft);
    return result.converged && result.within_limits ? kExitOk : kExitSomeFailed;
  } catch (const InputError& e) {
    std::cerr << "aeroid model trim: " << e.what() << "\n";
    return kExitNothingDone;
  }
}

}  // namespace

void AddModelTrimCommand(CLI::App& model_command, int* exit_code) {
  auto flags = std::make_shared<ModelTrimFlags>();
  CLI::App* trim = model_command.add_subcommand(
      "trim", "Trim an aircraft for steady level flight, a steady turn or a steady sideslip");
  trim->add_option("--aircraft", flags->aircraft, "aircraft config (TOML, schemas/aircraft.md)")
      ->required();
  trim->add_option("--altitude-m", flags->altitude_m, "geometric altitude, m")
      ->capture_default_str();
  trim->add_option("--airspeed-mps", flags->airspeed_mps, "true airspeed, m/s")
      ->capture_default_str();
  trim->add_option("--turn-rate-dps", flags->turn_rate_dps, "heading rate, deg/s (0 = straight)")
      ->capture_default_str();
  trim->add_option("--sideslip-deg", flags->sideslip_deg,
                   "held sideslip, deg (in a turn only with --uncoordinated)")
      ->capture_default_str();
  trim->add_flag("--uncoordinated", flags->uncoordinated,
                 "in a turn, hold --sideslip-deg instead of zeroing the lateral acceleration");
  trim->callback([flags, exit_code] { *exit_code = RunModelTrim(*flags); });
}

}  // namespace aeroid
