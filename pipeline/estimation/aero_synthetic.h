// Synthetic maneuvers for the aerodynamic mode, made by the library itself:
// a light business jet (HFB-320 size and mass) with a linear-derivative a
// priori baseline and a measured-thrust engine, trimmed in level flight and
// flown through multistep inputs with a known "truth" increment and K_e, with
// Gaussian noise on every output. The stage tests and the estimation
// benchmark use it; the archive generator (`aeroid simulate`) is the
// general tool.
//
//   Aircraft apriori = MakeLinearBaselineJet();
//   IncrementModel truth = LoadModelStructureString(text, "truth");  // truth values
//   Aircraft flown = WithIncrement(apriori, truth, truth.parameter_values());
//   flown.engine_scale = 0.85;
//   Maneuver m = SimulateManeuver(flown, spec);
#pragma once

#include <cstdint>
#include <string>

#include "core/maneuver.h"
#include "model/aircraft.h"

namespace aeroid {

// Baseline in stability axes (CD CY CL Cl_s Cm Cn_s) linear in alpha, beta,
// p_hat, q_hat, r_hat, delta_e, delta_a, delta_r; engine = measured thrust
// along body x. Inputs: delta_e, delta_a, delta_r, thrust (N).
Aircraft MakeLinearBaselineJet();

struct SyntheticManeuverSpec {
  std::string id = "synthetic";
  double airspeed_mps = 110.0;  // trim true airspeed, m/s
  double altitude_m = 3000.0;   // trim altitude, m
  double duration_s = 20.0;     // s
  double sample_rate_hz = 20.0;
  double elevator_rad = 0.02;  // 3-2-1-1 amplitude (0 = none)
  double aileron_rad = 0.0;    // doublet amplitude
  double rudder_rad = 0.0;     // doublet amplitude
  double thrust_step = 0.0;    // pulse, fraction of trim thrust
  double noise_scale = 1.0;    // times DefaultNoiseRms of each channel
  std::uint64_t seed = 1;
  // "rk4": two RK4 sub-steps per sample (close to the continuous dynamics);
  // "heun": one Heun step per sample with the inputs of both ends, exactly
  // the discrete model of the filter's Heun prediction (so an estimator test
  // is free of discretisation bias, which at 20 Hz is several Cramer-Rao
  // bounds for this jet).
  std::string integrator = "rk4";
};

// Trimmed (wings level, zero flight-path angle) and flown with RK4 (two
// sub-steps per sample). Channels: the aircraft inputs, airspeed, alpha,
// beta, p, q, r, ax, ay, az, phi, theta, psi, altitude. Throws InputError if
// the trim fails or the aircraft departs.
Maneuver SimulateManeuver(const Aircraft& aircraft, const SyntheticManeuverSpec& spec);

}  // namespace aeroid
