// Trim: the angle of attack, controls and power (and, in turns and
// sideslips, bank, aileron, rudder and sideslip) for which every acceleration
// of the 6-DOF equations vanishes at a given altitude and true airspeed.
//
//   TrimOptions o;  o.altitude_m = 3000;  o.airspeed_mps = 150;  o.turn_rate_rad_s = 0.05;
//   TrimResult t = Trim(f16, o);     // t.converged, t.state, t.inputs
//   std::cout << t.BriefReport();
//
// Unknowns: alpha, phi, theta, the elevator, aileron, rudder and power
// channels, plus beta in a coordinated turn. Equations: udot = vdot = wdot =
// pdot = qdot = rdot = 0 and hdot = 0 (level flight), plus zero lateral
// specific force in a coordinated turn. A steady turn at psidot has body rates
// psidot (-sin theta, sin phi cos theta, cos phi cos theta). Solved by
// Levenberg-Marquardt with the exact Jacobian of the equations of motion.
#pragma once

#include <string>

#include "model/aircraft.h"
#include "model/equations_of_motion.h"
#include "model/rigid_body_state.h"

namespace aeroid {

struct TrimOptions {
  double altitude_m = 3000.0;    // geometric altitude, m, in [-500, 30000]
  double airspeed_mps = 150.0;   // true airspeed, m/s, > 0
  double turn_rate_rad_s = 0.0;  // heading rate psidot, rad/s, |.| <= 0.5 (0 = straight)
  double sideslip_rad = 0.0;     // held sideslip, rad, |.| <= 0.5 (ignored when coordinated)
  // In a turn, solve for the sideslip that zeroes the lateral specific force
  // (a coordinated turn) instead of holding sideslip_rad.
  bool coordinated = true;
  std::string elevator = "delta_e";   // input channel trimmed for pitch
  std::string aileron = "delta_a";    // for roll
  std::string rudder = "delta_r";     // for yaw
  std::string power = "power_lever";  // for speed (or "thrust" for a measured-thrust engine)
  double initial_alpha_rad = 0.05;    // starting guess, rad
  double initial_power = 0.3;         // starting guess of the power channel (its SI unit)
  int max_iterations = 100;           // Levenberg-Marquardt iterations, >= 1
  double tolerance = 1e-10;           // max |residual| (m/s^2, rad/s^2, m/s) to stop, > 0

  template <typename V>
  void VisitFields(V& v) {
    v("altitude_m", altitude_m, "geometric altitude", "m");
    v("airspeed_mps", airspeed_mps, "true airspeed", "m/s");
    v("turn_rate_rad_s", turn_rate_rad_s, "heading rate, 0 = straight flight", "rad/s");
    v("sideslip_rad", sideslip_rad, "held sideslip angle", "rad");
    v("coordinated", coordinated, "in a turn, zero lateral specific force instead", "");
    v("elevator", elevator, "input channel trimmed for pitch", "");
    v("aileron", aileron, "input channel trimmed for roll", "");
    v("rudder", rudder, "input channel trimmed for yaw", "");
    v("power", power, "input channel trimmed for speed", "");
    v("initial_alpha_rad", initial_alpha_rad, "starting angle of attack", "rad");
    v("initial_power", initial_power, "starting value of the power channel", "");
    v("max_iterations", max_iterations, "Levenberg-Marquardt iterations", "");
    v("tolerance", tolerance, "largest residual acceleration accepted", "");
  }
  bool IsValid(std::string* error) const;
};

struct TrimResult {
  bool converged = false;
  int iterations = 0;
  double max_residual = 0.0;  // largest |acceleration| left (m/s^2, rad/s^2) or |hdot| (m/s)
  std::string message;        // why it stopped, and any control outside its limits
  bool within_limits = true;  // every trimmed input inside the aircraft's input_limits
  double alpha = 0.0, beta = 0.0, phi = 0.0, theta = 0.0;  // rad
  RigidBodyState state;
  InputVector inputs;
  StateVector state_derivative = StateVector::Zero();
  DynamicsOutputs outputs;
  std::string BriefReport(const Aircraft& aircraft) const;
};

// Throws InputError if an option is invalid or names a channel the aircraft
// does not have.
TrimResult Trim(const Aircraft& aircraft, const TrimOptions& options);

}  // namespace aeroid
