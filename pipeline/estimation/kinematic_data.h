// Builds the kinematic model's view of a canonical maneuver (KinematicData):
// the inertial input channels, the angular accelerations (recorded, or the
// rate channels differentiated), the output channels asked for, and the
// nominal sensor positions of the maneuver (alpha_vane, beta_vane,
// airspeed_probe, accelerometer; absent = at the CG).
//   KinematicData d = KinematicDataFromManeuver(maneuver, {"airspeed", "alpha", "theta"}, true);
#pragma once

#include <string>
#include <vector>

#include "core/maneuver.h"
#include "estimation/kinematic_model.h"

namespace aeroid {

// `outputs`: canonical output channels to fit (subset of kKinOutputChannels);
// those the maneuver lacks are left out (has_output false). Throws InputError
// for a missing or non-finite input channel, a too-short or non-uniform time
// grid, or an unknown output channel name.
KinematicData KinematicDataFromManeuver(const Maneuver& maneuver,
                                        const std::vector<std::string>& outputs,
                                        bool use_angular_accelerations);

// Central-difference derivative of a uniformly sampled signal (one-sided at
// the ends), per unit time.
Eigen::VectorXd DifferentiateUniform(const Eigen::VectorXd& y, double dt);

}  // namespace aeroid
