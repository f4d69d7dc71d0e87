// Kinematically exact synthetic maneuvers with known sensor errors, for the
// kinematic stage's tests and benchmark. The trajectory is analytic (Euler
// angles and NED ground velocity are sums of sines, altitude their exact
// integral), so rates, specific force and air data follow in closed form (the
// few time derivatives by a 5-point difference of the analytic functions,
// error ~1e-10). The sensors then read (1 + k) * truth + b + noise, outputs
// with delay tau, air data at their sensor positions, specific force at the
// accelerometer.
//   SyntheticKinematicOptions o;  o.seed = 3;  o.errors[kin::kBiasOut + 1] = 0.01;
//   Maneuver m = SyntheticKinematicManeuver(o);
#pragma once

#include <array>

#include "core/maneuver.h"
#include "estimation/kinematic_model.h"

namespace aeroid {

struct SyntheticKinematicOptions {
  int seed = 1;               // varies the trajectory and the noise
  double duration = 60.0;     // s, > 0
  double sample_rate = 25.0;  // Hz, > 0
  double airspeed = 100.0;    // m/s, nominal
  double altitude = 3000.0;   // m, initial
  double amplitude = 1.0;     // scales the manoeuvre amplitudes (1: +-30 deg bank, +-8 deg pitch)
  Eigen::VectorXd errors = Eigen::VectorXd::Zero(kin::kNumGlobal);  // true instrument errors
  Eigen::Vector3d wind_ned = Eigen::Vector3d::Zero();               // m/s
  std::array<double, kKinOutputs> output_noise = {0.1, 0.001, 0.001, 0.001, 0.001, 0.001, 0.5};
  std::array<double, kKinInputs> input_noise = {0.02, 0.02, 0.02, 0.0005, 0.0005, 0.0005};
  Eigen::Vector3d r_airspeed = Eigen::Vector3d(8.0, 0.0, -0.3);  // m, body axes from the CG
  Eigen::Vector3d r_alpha = Eigen::Vector3d(8.0, 0.0, -0.3);
  Eigen::Vector3d r_beta = Eigen::Vector3d(8.0, 0.0, -0.3);
  Eigen::Vector3d r_acc = Eigen::Vector3d(-1.0, 0.5, 0.1);
  bool record_angular_accelerations = false;  // add pdot, qdot, rdot channels
};

// id "synthetic_<seed>"; channels ax ay az p q r airspeed alpha beta phi theta
// psi altitude (+ pdot qdot rdot); sensors alpha_vane, beta_vane,
// airspeed_probe, accelerometer.
Maneuver SyntheticKinematicManeuver(const SyntheticKinematicOptions& options);

// The true (noise- and error-free) states at the samples of that maneuver.
Eigen::Matrix<double, Eigen::Dynamic, kKinStates> SyntheticKinematicStates(
    const SyntheticKinematicOptions& options);

}  // namespace aeroid
