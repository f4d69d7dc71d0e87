// The rigid-body state of the flat-earth 6-DOF model and its fixed vector
// layout, shared by the integrators, the trim solver and the filters.
//
// Frames: NED is the flat-earth inertial frame (north, east, down); body axes
// are x forward, y right wing, z down, origin at the centre of gravity (see
// model/frames.h).
//
//   RigidBodyState s;  s.vel_body = {150, 0, 5};  s.pos_ned.z() = -3000;
//   StateVector x = s.ToVector();   // x[kStateU] == 150
//
// Layout (StateVector, 12 elements): u v w | p q r | phi theta psi | n e d.
#pragma once

#include <Eigen/Core>

namespace aeroid {

inline constexpr int kStateSize = 12;
using StateVector = Eigen::Matrix<double, kStateSize, 1>;
// State-vector indices.
enum StateIndex : int {
  kStateU = 0,  // vel_body.x
  kStateV,      // vel_body.y
  kStateW,      // vel_body.z
  kStateP,      // omega_body.x
  kStateQ,      // omega_body.y
  kStateR,      // omega_body.z
  kStatePhi,    // euler.x
  kStateTheta,  // euler.y
  kStatePsi,    // euler.z
  kStateNorth,  // pos_ned.x
  kStateEast,   // pos_ned.y
  kStateDown,   // pos_ned.z
};

struct RigidBodyState {
  // Velocity of the CG relative to NED (inertial, ground-relative), expressed
  // in body axes: u, v, w (m/s). The air-relative velocity is this minus the
  // wind (see model/air_data.h).
  Eigen::Vector3d vel_body = Eigen::Vector3d::Zero();
  // Angular velocity of the body relative to NED, expressed in body axes:
  // p, q, r (rad/s).
  Eigen::Vector3d omega_body = Eigen::Vector3d::Zero();
  // Euler angles of the 3-2-1 sequence from NED to body: phi (roll), theta
  // (pitch), psi (heading), rad.
  Eigen::Vector3d euler = Eigen::Vector3d::Zero();
  // Position of the CG in NED: north, east, down (m) from an arbitrary origin
  // at mean sea level, so that the geometric altitude is -down.
  Eigen::Vector3d pos_ned = Eigen::Vector3d::Zero();

  double altitude() const { return -pos_ned.z(); }

  StateVector ToVector() const {
    StateVector x;
    x << vel_body, omega_body, euler, pos_ned;
    return x;
  }
  static RigidBodyState FromVector(const StateVector& x) {
    RigidBodyState s;
    s.vel_body = x.segment<3>(kStateU);
    s.omega_body = x.segment<3>(kStateP);
    s.euler = x.segment<3>(kStatePhi);
    s.pos_ned = x.segment<3>(kStateNorth);
    return s;
  }
};

}  // namespace aeroid
