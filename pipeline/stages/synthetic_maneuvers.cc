// The test-block maneuver recipes (see synthetic_maneuvers.h).
#include "stages/synthetic_maneuvers.h"

#include "core/error.h"
#include "core/units.h"

namespace aeroid {
namespace {

constexpr double kDeg = kDegToRad;
using S = InputSignal;

ManeuverRecipe Make(std::string type, std::string block, std::string description, double duration) {
  ManeuverRecipe r;
  r.type = std::move(type);
  r.block = std::move(block);
  r.description = std::move(description);
  r.duration_s = duration;
  return r;
}

}  // namespace

std::vector<ManeuverRecipe> TestBlockRecipes(double k) {
  std::vector<ManeuverRecipe> all;
  {
    auto r = Make("bank_to_bank_roll", "integrated",
                  "lateral stick: roll left to 45-90 deg bank, then right by the same", 30.0);
    r.bank_cmd =
        S::RampHold(2.0, 3.0, -60 * kDeg * k, 12.0) + S::RampHold(15.0, 3.0, 60 * kDeg * k, 25.0);
    r.pitch_cmd = S::RampHold(2.0, 3.0, 2 * kDeg * k, 25.0);
    all.push_back(r);
  }
  {
    auto r = Make("swept_sine_longitudinal", "integrated",
                  "swept sine in longitudinal stick, about +-5 deg symmetric tail", 30.0);
    r.delta_e = S::SweptSine(1.0, 27.0, 0.1, 1.5, 5 * kDeg * k, 2.0);
    r.loops.hold_pitch = false;
    all.push_back(r);
  }
  {
    auto r = Make("swept_sine_lateral", "integrated",
                  "swept sine in lateral stick, about +-5 deg differential tail", 30.0);
    r.delta_a = S::SweptSine(1.0, 27.0, 0.1, 1.5, 5 * kDeg * k, 2.0);
    r.loops.hold_bank = false;
    all.push_back(r);
  }
  {
    auto r = Make("swept_sine_directional", "integrated",
                  "swept sine in pedals, about +-10 deg rudder", 30.0);
    r.delta_r = S::SweptSine(1.0, 27.0, 0.1, 1.5, 10 * kDeg * k, 2.0);
    r.loops.yaw_damper = false;
    all.push_back(r);
  }
  {
    auto r = Make("steady_heading_sideslip", "integrated",
                  "rudder and differential tail to about 5 deg left sideslip for 30 s, then right",
                  60.0);
    r.sideslip_cmd =
        S::RampHold(2.0, 4.0, -5 * kDeg * k, 28.0) + S::RampHold(32.0, 4.0, 5 * kDeg * k, 56.0);
    r.loops.yaw_damper = false;
    r.loops.hold_sideslip = true;
    all.push_back(r);
  }
  {
    auto r = Make("military_power_acceleration", "integrated",
                  "throttle to maximum dry power, accelerate", 30.0);
    r.power_target = 0.5;
    r.power_lever = S::RampHold(1.0, 2.0, 1.0);
    all.push_back(r);
  }
  {
    auto r =
        Make("idle_power_deceleration", "integrated", "throttle to flight idle, decelerate", 90.0);
    r.power_target = 0.0;
    r.power_lever = S::RampHold(1.0, 2.0, 1.0);
    all.push_back(r);
  }
  {
    auto r = Make("max_power_acceleration", "integrated",
                  "throttle to maximum with afterburner, accelerate", 20.0);
    r.power_target = 1.0;
    r.power_lever = S::RampHold(1.0, 2.0, 1.0);
    all.push_back(r);
  }
  {
    auto r = Make("idle_deceleration_with_brake", "integrated",
                  "throttle to flight idle, speed brake out, decelerate", 60.0);
    r.power_target = 0.0;
    r.power_lever = S::RampHold(1.0, 2.0, 1.0);
    r.delta_sb = S::RampHold(2.0, 2.0, 45 * kDeg);
    all.push_back(r);
  }
  {
    auto r = Make(
        "large_amplitude_longitudinal", "integrated",
        "two or three 20 s cycles of +-5 deg symmetric tail, about +-20 deg pitch changes", 60.0);
    // The pitch loop stays on: it keeps the slow cycles from diverging into a
    // dive, and the pilot's input still moves pitch by tens of degrees.
    r.delta_e = S::SweptSine(2.0, 56.0, 0.05, 0.05, 5 * kDeg * k, 4.0);
    all.push_back(r);
  }
  {
    auto r = Make("wind_up_turn", "integrated",
                  "roll to about 60-90 deg, slowly raise angle of attack to the allowed Nz", 50.0);
    r.bank_cmd = S::RampHold(1.0, 4.0, 70 * kDeg * k);
    r.alpha_cmd = S::RampHold(5.0, 40.0, 10 * kDeg * k);
    r.loops.hold_pitch = false;
    r.loops.hold_alpha = true;
    all.push_back(r);
  }
  {
    auto r = Make("three_axis_doublets", "high_alpha",
                  "doublets in longitudinal stick, lateral stick and pedals", 30.0);
    r.delta_e = S::Doublet(2.0, 1.0, 4 * kDeg * k);
    r.delta_a = S::Doublet(10.0, 1.0, 5 * kDeg * k);
    r.delta_r = S::Doublet(18.0, 1.0, 8 * kDeg * k);
    r.loops.hold_pitch = false;
    all.push_back(r);
  }
  {
    auto r = Make("pull_to_max_nz", "high_alpha",
                  "roll into a turn, symmetric tail to the maximum allowable Nz", 30.0);
    r.bank_cmd = S::RampHold(1.0, 3.0, 60 * kDeg * k);
    r.alpha_cmd = S::RampHold(5.0, 8.0, 14 * kDeg * k, 20.0);
    r.loops.hold_pitch = false;
    r.loops.hold_alpha = true;
    all.push_back(r);
  }
  {
    auto r = Make("bank_to_bank_roll_rudder", "high_alpha",
                  "bank-to-bank roll with lateral stick and rudder pedal", 30.0);
    r.bank_cmd =
        S::RampHold(2.0, 3.0, -45 * kDeg * k, 12.0) + S::RampHold(15.0, 3.0, 45 * kDeg * k, 25.0);
    r.delta_r = S::Pulse(2.0, 3.0, -5 * kDeg * k) + S::Pulse(15.0, 3.0, 10 * kDeg * k) +
                S::Pulse(25.0, 3.0, -5 * kDeg * k);
    r.loops.yaw_damper = false;
    all.push_back(r);
  }
  {
    auto r = Make("steady_sideslip", "high_alpha",
                  "trim for about 5 deg left sideslip, then release and trim right", 40.0);
    r.sideslip_cmd =
        S::RampHold(2.0, 3.0, -5 * kDeg * k, 18.0) + S::RampHold(22.0, 3.0, 5 * kDeg * k, 37.0);
    r.loops.yaw_damper = false;
    r.loops.hold_sideslip = true;
    all.push_back(r);
  }
  return all;
}

ManeuverRecipe RecipeFor(const std::string& type, double amplitude_scale) {
  std::string known;
  for (const ManeuverRecipe& r : TestBlockRecipes(amplitude_scale)) {
    if (r.type == type) return r;
    known += (known.empty() ? "" : ", ") + r.type;
  }
  throw InputError("maneuver type '" + type + "'", "is not one of the test-block maneuvers",
                   "Use one of: " + known);
}

}  // namespace aeroid
