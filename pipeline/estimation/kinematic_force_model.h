// Aerodynamic-force pseudo-measurements of the kinematic filter: the
// accelerometers' normal and side specific force read as a local linear model
// of the air-relative flow at the same instant,
//   f_z = s (V/V0)^2 (a0 + a_alpha alpha + a_de delta_e) + s (V/V0) a_q q
//   f_y = s (V/V0)^2 (b0 + b_beta beta + b_dr delta_r) + s (V/V0) b_r r
// (s = density ratio to the maneuver's start and V the airspeed, both as
// measured; alpha and beta of the filter's air-relative velocity at the CG,
// gusts included), with
// the coefficients states of the filter, started from a least-squares fit
// of the maneuver's own channels; the constant terms walk (force_walk), the
// others are constant over a maneuver.
//
// Why: in turbulence the aircraft answers a gust at once in its specific
// force, and from then on in the rates and accelerations the kinematics
// integrate. Gust states that know only the vanes cannot tell that answer
// from the gust, and the vanes' delays and scale factors took it up (every
// free air-data delay 0 of 20 seeds within 2 bounds in the demo's light
// turbulence, late by about a third). The force says when the flow changed,
// without the vanes' delay, so the gust is observed at its own time.
//
// The pseudo-measurement y is the corrected input force (b_az, k_az apply);
// its noise (force_rms, one per axis: model error and accelerometer noise) is
// estimated with the other noise levels. No absolute aerodynamic knowledge
// enters: the coefficients are free per maneuver.
#pragma once

#include <array>
#include <cmath>

#include <Eigen/Core>

#include "estimation/kinematic_model.h"

namespace aeroid {

// Four coefficient slots per axis: constant, angle, control, rate.
inline constexpr int kKinForceSlots = 4;
inline constexpr int kKinForceStates = 2 * kKinForceSlots;

// Density ratio of the 1976 standard troposphere, rho(h) / rho(0).
template <typename T>
T TroposphereDensityRatio(const T& h) {
  using std::pow;
  return pow(T(1.0) - T(2.25577e-5) * h, T(4.255876));
}

// The force model's value and gradient for one axis (0 = z, 1 = y) at sample
// i: the air-relative CG velocity va (body, m/s) sets the flow angle, the
// measured airspeed and altitude the dynamic-pressure factors (so the force
// informs the flow angle and the gust, not the speed: with V from the state
// a force model error moved the airspeed by metres per second); c the axis's
// four coefficient slots; rate is q or r. Returns f (NaN factors: no
// pseudo-measurement at i); grad_va = df/dva (3), grad_c = df/dc (4).
template <typename T>
T ForceModel(const KinematicData& d, int axis, int i, const Vec3<T>& va, const T* c,
             const T& rate, Vec3<T>* grad_va, Eigen::Matrix<T, kKinForceSlots, 1>* grad_c) {
  using std::asin;
  using std::atan2;
  using std::sqrt;
  const T v2 = va.squaredNorm(), v = sqrt(v2), uw2 = va[0] * va[0] + va[2] * va[2];
  const double q2 = d.force_scale(i, 0), q1 = d.force_scale(i, 1);
  const double control = d.controls(i, axis);
  Vec3<T> dangle;
  T angle;
  if (axis == 0) {
    angle = atan2(va[2], va[0]);
    dangle << -va[2] / uw2, T(0.0), va[0] / uw2;
  } else {
    angle = asin(va[1] / v);
    const T den = v2 * sqrt(uw2);
    dangle << -va[1] * va[0] / den, (v2 - va[1] * va[1]) / den, -va[1] * va[2] / den;
  }
  const T f = T(q2) * (c[0] + c[1] * angle + c[2] * T(control)) + T(q1) * c[3] * rate;
  if (grad_va) *grad_va = T(q2) * c[1] * dangle;
  if (grad_c) *grad_c << T(q2), T(q2) * angle, T(q2 * control), T(q1) * rate;
  return f;
}

}  // namespace aeroid
