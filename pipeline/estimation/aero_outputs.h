// The outputs of the aerodynamic mode (paper Table 2, aerodynamic column) and
// their two directions: the measurement equations y = h(x) from the
// rigid-body state, and the state computed directly from the measurements,
// x_meas = h^-1(y), that the simple filter blends in and that starts every
// maneuver (METHOD.md "The simple filter").
//
//   StateOutputs h = EvaluateStateOutputs(x, aircraft.wind_ned);   // 10 values + d/dx
//   MeasuredState m = MeasuredStateFromOutputs(z, wind_ned);        // x_meas, mask, d/dz
//
// Outputs are at the centre of gravity (air data and specific force); the
// accelerations (specific force and angular acceleration) come from the
// equations of motion, not from h: their model value is the specific force
// and the xdot of p, q, r at the sample's state and inputs.
#pragma once

#include <array>
#include <optional>
#include <string_view>

#include <Eigen/Core>

#include "model/rigid_body_state.h"

namespace aeroid {

// The fitted channels, canonical names (core/channels.h), SI.
enum class AeroOutput : int {
  kAirspeed,  // "airspeed", m/s, true airspeed at the CG
  kAlpha,     // "alpha", rad
  kBeta,      // "beta", rad
  kP,         // "p", rad/s
  kQ,         // "q"
  kR,         // "r"
  kPhi,       // "phi", rad
  kTheta,     // "theta"
  kPsi,       // "psi"
  kAltitude,  // "altitude", m
  kAx,        // "ax", m/s^2, specific force at the CG, body x
  kAy,        // "ay"
  kAz,        // "az"
  kPdot,      // "pdot", rad/s^2, body angular acceleration, x
  kQdot,      // "qdot"
  kRdot,      // "rdot"
};
inline constexpr int kAeroOutputCount = 16;
// The first ten are functions of the state alone ("state outputs").
inline constexpr int kStateOutputCount = 10;
// Then the three specific-force outputs (ax, ay, az), then the three angular
// accelerations (pdot, qdot, rdot).
inline constexpr int kFirstSpecificForceOutput = 10;
inline constexpr int kFirstAngularAccelerationOutput = 13;

std::string_view AeroOutputChannel(AeroOutput o);
std::optional<AeroOutput> FindAeroOutput(std::string_view channel);
// Typical rms noise of a flight-test channel (SI), the weight W_j used when
// neither the kinematic stage nor the data give one.
double DefaultNoiseRms(AeroOutput o);
inline bool IsStateOutput(AeroOutput o) { return static_cast<int>(o) < kStateOutputCount; }
inline bool IsAngularAcceleration(AeroOutput o) {
  return static_cast<int>(o) >= kFirstAngularAccelerationOutput;
}

struct StateOutputs {
  Eigen::Matrix<double, kStateOutputCount, 1> value;
  Eigen::Matrix<double, kStateOutputCount, kStateSize> d_state;
};
// h(x): air data (relative to the constant wind_ned, m/s), rates, attitude
// and altitude of state x, with the exact Jacobian.
// In calm air (wind_ned zero, the aerodynamic filter's case) in closed form,
// bit for bit the forward-mode result of internal::EvaluateStateOutputsByJets.
StateOutputs EvaluateStateOutputs(const StateVector& x, const Eigen::Vector3d& wind_ned);
namespace internal {
// The same by ceres::Jet over (u, v, w, phi, theta, psi), in any wind: the
// general path and the closed form's reference.
StateOutputs EvaluateStateOutputsByJets(const StateVector& x, const Eigen::Vector3d& wind_ned);
}  // namespace internal

// h^-1: the state from measured state outputs z (NaN where not measured).
// Velocity needs airspeed and alpha (beta absent counts as 0, and v is then
// not measured); the wind is rotated with the measured attitude (0 where
// absent); north and east are never measured.
struct MeasuredState {
  StateVector x = StateVector::Zero();
  std::array<bool, kStateSize> measured{};
  Eigen::Matrix<double, kStateSize, kStateOutputCount> d_outputs;  // d x / d z
};
// In calm air in closed form, bit for bit internal::MeasuredStateFromOutputsByJets.
MeasuredState MeasuredStateFromOutputs(const Eigen::Matrix<double, kStateOutputCount, 1>& z,
                                       const Eigen::Vector3d& wind_ned);
namespace internal {
MeasuredState MeasuredStateFromOutputsByJets(const Eigen::Matrix<double, kStateOutputCount, 1>& z,
                                             const Eigen::Vector3d& wind_ned);
}  // namespace internal

// Names of the state elements, "u v w p q r phi theta psi north east down".
std::string_view StateName(int index);
std::optional<int> FindStateIndex(std::string_view name);

// Angle difference a - b wrapped into [-pi, pi).
double WrapAngle(double a);

}  // namespace aeroid
