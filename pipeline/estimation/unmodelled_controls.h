// Controls that move in the data but that no term of the model structure
// uses. Whatever such a control does to the aircraft beyond the a priori
// model has nowhere to go but into the other estimates: an F-16 archive with
// speed-brake decelerations, fitted with a structure that has no speed-brake
// term, puts the brake's drag into the engine scale K_e (0.970 for a true
// 0.92 at 1,000 maneuvers, 6.7 bounds off) and the drag splines, and no bound
// covers it. The structure and estimate stages name such controls in their
// summaries so that the user can add a term before trusting the bounds.
//
//   summary += UnmodelledControlsNote(
//       FindUnmodelledControls(model, apriori_aircraft, maneuvers), "  ");
#pragma once

#include <string>
#include <vector>

#include "core/maneuver.h"
#include "model/aircraft.h"
#include "model/increment_model.h"

namespace aeroid {

// A control moves in a maneuver when its samples span more than this
// (radians, or the gear's 0..1): about 1 degree, above any vane or
// potentiometer noise and below a deliberate deflection.
inline constexpr double kControlMovesAbove = 0.0175;

struct UnmodelledControl {
  std::string channel;        // the increment variable's name, e.g. "delta_sb"
  int maneuvers_moving = 0;   // maneuvers in which it spans more than kControlMovesAbove
  int maneuvers_with_channel = 0;  // maneuvers that have its channel
  double largest_span = 0.0;  // its largest max - min in one maneuver (SI)
  bool in_apriori = false;    // an input of the a priori aircraft (its baseline or engine)
};

// Every control increment variable (delta_e ... gear: the maneuver channel of
// its name, increment_binding.h) that moves in at least one of `maneuvers`
// and appears in no term of `model`, neither as a spline input nor as a
// multiplier factor. In the order of the variable table.
std::vector<UnmodelledControl> FindUnmodelledControls(const IncrementModel& model,
                                                      const Aircraft& apriori,
                                                      const std::vector<Maneuver>& maneuvers);

// The summary's lines for `controls` (empty when there are none): one line
// per control, indented by `indent`, saying what it biases and what to add.
std::string UnmodelledControlsNote(const std::vector<UnmodelledControl>& controls,
                                   const std::string& indent);

}  // namespace aeroid
