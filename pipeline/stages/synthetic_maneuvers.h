// The flight-test maneuvers of the paper's test blocks (Table 3, integrated
// test block; Table 4, high angle-of-attack block) as recipes the synthetic
// archive generator flies: pilot inputs on each axis, the pilot/stabiliser
// loops that keep the aircraft in a sane envelope meanwhile, and the duration.
// Amplitudes are the paper's (about +-5 deg symmetric tail, +-10 deg rudder,
// 45-90 deg bank, power steps) scaled by `amplitude_scale`.
//   for (const ManeuverRecipe& r : TestBlockRecipes()) ...  // 15 types
//   ManeuverRecipe r = RecipeFor("swept_sine_longitudinal");
#pragma once

#include <string>
#include <vector>

#include "model/input_signals.h"

namespace aeroid {

// What the pilot/stabiliser loop holds during a maneuver. Each loop acts on
// one axis only when that axis is not the one being excited open-loop.
struct PilotLoops {
  bool hold_pitch = true;      // elevator holds pitch attitude (trim theta + pitch_cmd)
  bool hold_alpha = false;     // elevator tracks angle of attack (trim alpha + alpha_cmd),
                               // limited to the normal load factor nz_max
  bool hold_bank = true;       // ailerons hold bank angle (bank_cmd)
  bool yaw_damper = true;      // rudder damps yaw rate (and holds sideslip_cmd)
  bool hold_sideslip = false;  // rudder holds sideslip at sideslip_cmd instead
};

struct ManeuverRecipe {
  std::string type;         // e.g. "bank_to_bank_roll"; the manifest's maneuver_type
  std::string block;        // "integrated" (Table 3) or "high_alpha" (Table 4)
  std::string description;  // one line, after the paper
  double duration_s = 30.0;
  // Open-loop pilot inputs added to the trim (rad; power_lever as a fraction).
  InputSignal delta_e, delta_a, delta_r, power_lever, delta_sb;
  // Commands of the loops: bank angle (rad), pitch attitude change (rad),
  // sideslip (rad), angle-of-attack change (rad), as functions of time.
  InputSignal bank_cmd, pitch_cmd, sideslip_cmd, alpha_cmd;
  PilotLoops loops;
  // Power: when set, the lever moves to this absolute position (fraction)
  // following `power_lever` as a 0..1 blend (1 = at target).
  double power_target = -1.0;
};

// All 15 recipes, Table 3 then Table 4, with amplitudes times amplitude_scale.
std::vector<ManeuverRecipe> TestBlockRecipes(double amplitude_scale = 1.0);

// The recipe of a type; InputError listing the known types if unknown.
ManeuverRecipe RecipeFor(const std::string& type, double amplitude_scale = 1.0);

}  // namespace aeroid
