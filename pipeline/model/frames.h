// Reference frames and their rotations, templated on the scalar so that
// automatic differentiation (ceres::Jet) passes through.
//
// Frames: NED = local north-east-down (flat earth, inertial here); body = x
// forward, y right wing, z down; stability = body rotated by -alpha about y
// (x along the projection of the airspeed vector on the symmetry plane); wind
// = x along the airspeed vector. Euler angles (phi, theta, psi) are the 3-2-1
// sequence from NED to body. Names say which frame a vector is expressed in:
// vel_body, omega_body, vel_ned.
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace aeroid {

// Rotation taking NED-expressed vectors into body axes: v_body = R * v_ned,
// from the sines and cosines of phi, theta, psi, and from the angles.
template <typename T>
Eigen::Matrix<T, 3, 3> BodyFromNedFromTrig(const T& sf, const T& cf, const T& st, const T& ct,
                                           const T& sp, const T& cp) {
  // Entry by entry: the comma initializer cost several times the stores.
  Eigen::Matrix<T, 3, 3> r;
  r(0, 0) = ct * cp, r(0, 1) = ct * sp, r(0, 2) = -st;
  r(1, 0) = sf * st * cp - cf * sp, r(1, 1) = sf * st * sp + cf * cp, r(1, 2) = sf * ct;
  r(2, 0) = cf * st * cp + sf * sp, r(2, 1) = cf * st * sp - sf * cp, r(2, 2) = cf * ct;
  return r;
}
template <typename T>
Eigen::Matrix<T, 3, 3> BodyFromNed(const T& phi, const T& theta, const T& psi) {
  using std::cos;
  using std::sin;
  return BodyFromNedFromTrig<T>(sin(phi), cos(phi), sin(theta), cos(theta), sin(psi), cos(psi));
}

// Gravity (NED (0,0,g)) expressed in body axes, from the sines and cosines
// of phi and theta (for callers that have them at hand), and from the angles.
template <typename T>
Eigen::Matrix<T, 3, 1> GravityInBodyFromTrig(const T& sf, const T& cf, const T& st, const T& ct,
                                             double g) {
  return Eigen::Matrix<T, 3, 1>(-g * st, g * sf * ct, g * cf * ct);
}
template <typename T>
Eigen::Matrix<T, 3, 1> GravityInBody(const T& phi, const T& theta, double g) {
  using std::cos;
  using std::sin;
  return GravityInBodyFromTrig<T>(sin(phi), cos(phi), sin(theta), cos(theta), g);
}

// Euler angle rates (phidot, thetadot, psidot) from body rates, from sin and
// cos of phi and tan and cos of theta, and from the angles.
template <typename T>
Eigen::Matrix<T, 3, 1> EulerRatesFromTrig(const T& sf, const T& cf, const T& tt, const T& ct,
                                          const Eigen::Matrix<T, 3, 1>& omega_body) {
  const T p = omega_body[0], q = omega_body[1], r = omega_body[2];
  return Eigen::Matrix<T, 3, 1>(p + (q * sf + r * cf) * tt, q * cf - r * sf,
                                (q * sf + r * cf) / ct);
}
template <typename T>
Eigen::Matrix<T, 3, 1> EulerRates(const T& phi, const T& theta,
                                  const Eigen::Matrix<T, 3, 1>& omega_body) {
  using std::cos;
  using std::sin;
  using std::tan;
  return EulerRatesFromTrig<T>(sin(phi), cos(phi), tan(theta), cos(theta), omega_body);
}

// Airspeed, angle of attack and sideslip of an air-relative velocity in body axes.
template <typename T>
struct AirAngles {
  T airspeed, alpha, beta;
};
template <typename T>
AirAngles<T> AirAnglesFromVelocity(const Eigen::Matrix<T, 3, 1>& vel_body) {
  using std::asin;
  using std::atan2;
  using std::sqrt;
  const T v = sqrt(vel_body.squaredNorm());
  return {v, atan2(vel_body[2], vel_body[0]), asin(vel_body[1] / v)};
}

// Body-axes velocity of airspeed v at (alpha, beta).
template <typename T>
Eigen::Matrix<T, 3, 1> VelocityFromAirAngles(const T& v, const T& alpha, const T& beta) {
  using std::cos;
  using std::sin;
  return Eigen::Matrix<T, 3, 1>(v * cos(alpha) * cos(beta), v * sin(beta),
                                v * sin(alpha) * cos(beta));
}

// Rotation taking body-expressed vectors into stability axes.
template <typename T>
Eigen::Matrix<T, 3, 3> StabilityFromBody(const T& alpha) {
  using std::cos;
  using std::sin;
  const T ca = cos(alpha), sa = sin(alpha);
  Eigen::Matrix<T, 3, 3> r;
  r << ca, T(0), sa, T(0), T(1), T(0), -sa, T(0), ca;
  return r;
}

// Euler angles (phi, theta, psi) of a body-from-NED rotation.
Eigen::Vector3d EulerFromBodyFromNed(const Eigen::Matrix3d& body_from_ned);

}  // namespace aeroid
