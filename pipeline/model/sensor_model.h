// Measurement equations of the air-data and inertial sensors that sit away
// from the centre of gravity, templated on the scalar so that ceres::Jet
// automatic differentiation passes through (the kinematic-consistency and
// aerodynamic modes both use them).
//
//   Eigen::Vector3d r_boom(8.0, 0.0, -0.3);  // boom tip rel. CG, body axes, m
//   AirAngles<double> at_boom = AirDataAtSensor(vel_air_body, omega_body, r_boom);
//   Eigen::Vector3d a_acc = SpecificForceAtSensor(f_cg, omega_body, omegadot_body, r_acc);
//
// Rigid-body kinematics: a point at r (body axes, from the CG) moves relative
// to the air with v + omega x r and has specific force
// f + omegadot x r + omega x (omega x r) (body axes, m/s^2). Specific force is
// what an accelerometer reads: about (0, 0, -9.81) m/s^2 in level flight.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()

#include "model/frames.h"

namespace aeroid {

// Airspeed (m/s), angle of attack and sideslip (rad) seen by a vane or boom at
// position_body (m, body axes, relative to the CG) on an aircraft whose CG
// moves through the air with vel_air_body (m/s, body axes) while rotating at
// omega_body (rad/s, body axes). Includes the rate-induced terms omega x r.
template <typename T>
AirAngles<T> AirDataAtSensor(const Eigen::Matrix<T, 3, 1>& vel_air_body,
                             const Eigen::Matrix<T, 3, 1>& omega_body,
                             const Eigen::Vector3d& position_body) {
  const Eigen::Matrix<T, 3, 1> r = position_body.cast<T>();
  const Eigen::Matrix<T, 3, 1> vel_sensor_body = vel_air_body + omega_body.cross(r);
  return AirAnglesFromVelocity(vel_sensor_body);
}

// Specific force (m/s^2, body axes) at an accelerometer at position_body (m,
// body axes, relative to the CG), given the specific force at the CG, the body
// rates omega_body (rad/s) and the body angular accelerations omega_dot_body
// (rad/s^2): a_sensor = a_cg + omegadot x r + omega x (omega x r).
template <typename T>
Eigen::Matrix<T, 3, 1> SpecificForceAtSensor(const Eigen::Matrix<T, 3, 1>& specific_force_cg,
                                             const Eigen::Matrix<T, 3, 1>& omega_body,
                                             const Eigen::Matrix<T, 3, 1>& omega_dot_body,
                                             const Eigen::Vector3d& position_body) {
  const Eigen::Matrix<T, 3, 1> r = position_body.cast<T>();
  return specific_force_cg + omega_dot_body.cross(r) + omega_body.cross(omega_body.cross(r));
}

// The inverse of SpecificForceAtSensor: the specific force at the CG (m/s^2,
// body axes) from an accelerometer reading at position_body.
template <typename T>
Eigen::Matrix<T, 3, 1> SpecificForceAtCg(const Eigen::Matrix<T, 3, 1>& specific_force_sensor,
                                         const Eigen::Matrix<T, 3, 1>& omega_body,
                                         const Eigen::Matrix<T, 3, 1>& omega_dot_body,
                                         const Eigen::Vector3d& position_body) {
  const Eigen::Matrix<T, 3, 1> r = position_body.cast<T>();
  return specific_force_sensor - omega_dot_body.cross(r) - omega_body.cross(omega_body.cross(r));
}

}  // namespace aeroid
