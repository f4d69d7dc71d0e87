// Measurement equations of the aerodynamic mode and their inverse; in a wind
// the air data derivatives come from ceres::Jet over (u, v, w, phi, theta,
// psi), in calm air from closed forms that repeat the Jets' operations.
#include "estimation/aero_outputs.h"

#include <cmath>
#include <numbers>

#include <ceres/jet.h>

#include "model/frames.h"

namespace aeroid {
namespace {

using Jet6 = ceres::Jet<double, 6>;

constexpr std::array<std::string_view, kAeroOutputCount> kChannels = {
    "airspeed", "alpha",    "beta", "p",  "q",  "r",    "phi",  "theta",
    "psi",      "altitude", "ax",   "ay", "az", "pdot", "qdot", "rdot"};
constexpr std::array<std::string_view, kStateSize> kStateNames = {
    "u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "north", "east", "down"};

constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace

std::string_view AeroOutputChannel(AeroOutput o) { return kChannels[static_cast<int>(o)]; }

std::optional<AeroOutput> FindAeroOutput(std::string_view channel) {
  for (int i = 0; i < kAeroOutputCount; ++i)
    if (kChannels[i] == channel) return static_cast<AeroOutput>(i);
  return std::nullopt;
}

double DefaultNoiseRms(AeroOutput o) {
  switch (o) {
    case AeroOutput::kAirspeed:
      return 0.3;
    case AeroOutput::kAlpha:
    case AeroOutput::kBeta:
      return 0.1 * kDeg;
    case AeroOutput::kP:
    case AeroOutput::kQ:
    case AeroOutput::kR:
      return 0.1 * kDeg;
    case AeroOutput::kPhi:
    case AeroOutput::kTheta:
    case AeroOutput::kPsi:
      return 0.1 * kDeg;
    case AeroOutput::kAltitude:
      return 1.0;
    case AeroOutput::kAx:
    case AeroOutput::kAy:
    case AeroOutput::kAz:
      return 0.05;
    case AeroOutput::kPdot:
    case AeroOutput::kQdot:
    case AeroOutput::kRdot:
      return 0.5 * kDeg;
  }
  return 1.0;
}

std::string_view StateName(int index) { return kStateNames[index]; }

std::optional<int> FindStateIndex(std::string_view name) {
  for (int i = 0; i < kStateSize; ++i)
    if (kStateNames[i] == name) return i;
  return std::nullopt;
}

double WrapAngle(double a) {
  const double two_pi = 2.0 * std::numbers::pi;
  return a - two_pi * std::floor((a + std::numbers::pi) / two_pi);
}

namespace {

// The outputs that read a state directly (p q r phi theta psi, altitude) and
// their unit derivatives; the caller has zeroed out->d_state.
void DirectStateOutputs(const StateVector& x, StateOutputs* out) {
  for (int i = 0; i < 6; ++i) {  // p q r phi theta psi
    out->value[3 + i] = x[kStateP + i];
    out->d_state(3 + i, kStateP + i) = 1.0;
  }
  out->value[9] = -x[kStateDown];
  out->d_state(9, kStateDown) = -1.0;
}

// EvaluateStateOutputs in calm air, without Jets: the air data of (u, v, w)
// and their gradient, by the very operations ceres::Jet performs on the
// forward-mode path below (a zero wind adds and subtracts only zeros there,
// and nothing depends on the attitude), so values and derivatives are the
// same bits. Jets cost a twelfth of the aerodynamic filter on the F-16 demo
// (the six-lane products, the attitude's sines and the rotation of a zero
// wind), for three gradients of three components.
StateOutputs CalmAirStateOutputs(const StateVector& x) {
  const double u = x[kStateU], v = x[kStateV], w = x[kStateW];
  StateOutputs out;
  out.d_state.setZero();
  // squaredNorm of Jets: u u + (v v + w w); each square's own lane 2 x.
  const double s = u * u + (v * v + w * w);
  const double speed = std::sqrt(s);
  const double two_inv = 1.0 / (2.0 * speed);
  const double dv_du = (u + u) * two_inv, dv_dv = (v + v) * two_inv, dv_dw = (w + w) * two_inv;
  out.value[0] = speed;
  out.d_state(0, kStateU) = dv_du;
  out.d_state(0, kStateV) = dv_dv;
  out.d_state(0, kStateW) = dv_dw;
  // atan2(w, u): tmp (-w du + u dw).
  const double tmp = 1.0 / (u * u + w * w);
  out.value[1] = std::atan2(w, u);
  out.d_state(1, kStateU) = tmp * -w;
  out.d_state(1, kStateW) = tmp * u;
  // asin(v / V), the quotient as Jets form it: q = v (1 / V), dq = (dv - q dV) / V.
  const double inv = 1.0 / speed, q = v * inv;
  const double root = 1.0 / std::sqrt(1.0 - q * q);
  out.value[2] = std::asin(q);
  out.d_state(2, kStateU) = root * ((0.0 - q * dv_du) * inv);
  out.d_state(2, kStateV) = root * ((1.0 - q * dv_dv) * inv);
  out.d_state(2, kStateW) = root * ((0.0 - q * dv_dw) * inv);
  DirectStateOutputs(x, &out);
  return out;
}

}  // namespace

StateOutputs EvaluateStateOutputs(const StateVector& x, const Eigen::Vector3d& wind_ned) {
  if (wind_ned.isZero()) return CalmAirStateOutputs(x);
  return internal::EvaluateStateOutputsByJets(x, wind_ned);
}

namespace internal {

StateOutputs EvaluateStateOutputsByJets(const StateVector& x, const Eigen::Vector3d& wind_ned) {
  // z = (u, v, w, phi, theta, psi) as Jets.
  const int idx[6] = {kStateU, kStateV, kStateW, kStatePhi, kStateTheta, kStatePsi};
  Jet6 z[6];
  for (int i = 0; i < 6; ++i) z[i] = Jet6(x[idx[i]], i);
  const Eigen::Matrix<Jet6, 3, 1> vel(z[0], z[1], z[2]);
  const Eigen::Matrix<Jet6, 3, 1> vel_air =
      vel - BodyFromNed(z[3], z[4], z[5]) * wind_ned.cast<Jet6>();
  const AirAngles<Jet6> air = AirAnglesFromVelocity(vel_air);
  StateOutputs out;
  out.d_state.setZero();
  const Jet6* air_values[3] = {&air.airspeed, &air.alpha, &air.beta};
  for (int r = 0; r < 3; ++r) {
    out.value[r] = air_values[r]->a;
    for (int i = 0; i < 6; ++i) out.d_state(r, idx[i]) = air_values[r]->v[i];
  }
  DirectStateOutputs(x, &out);
  return out;
}

}  // namespace internal

namespace {

MeasuredState MeasuredStateOf(const Eigen::Matrix<double, kStateOutputCount, 1>& z,
                              const Eigen::Vector3d& wind_ned, bool closed_form) {
  MeasuredState m;
  m.d_outputs.setZero();
  auto have = [&](AeroOutput o) { return std::isfinite(z[static_cast<int>(o)]); };
  // Attitude, rates, altitude: measured directly.
  for (int i = 0; i < 6; ++i) {
    const int zi = static_cast<int>(AeroOutput::kP) + i;
    if (!std::isfinite(z[zi])) continue;
    m.x[kStateP + i] = z[zi];
    m.measured[kStateP + i] = true;
    m.d_outputs(kStateP + i, zi) = 1.0;
  }
  if (have(AeroOutput::kAltitude)) {
    m.x[kStateDown] = -z[static_cast<int>(AeroOutput::kAltitude)];
    m.measured[kStateDown] = true;
    m.d_outputs(kStateDown, static_cast<int>(AeroOutput::kAltitude)) = -1.0;
  }
  if (!have(AeroOutput::kAirspeed) || !have(AeroOutput::kAlpha)) return m;
  // Velocity from (V, alpha, beta) plus the wind rotated with the attitude.
  const bool has_beta = have(AeroOutput::kBeta);
  const int zi[6] = {0, 1, 2, 6, 7, 8};  // V alpha beta phi theta psi
  if (closed_form && wind_ned.isZero()) {
    // Calm air: the products below as Jets form them (a zero wind adds only
    // zeros, the attitude moves nothing), so the same bits without Jets.
    const double v = z[0], al = z[1], be = has_beta ? z[2] : 0.0;
    const double ca = std::cos(al), sa = std::sin(al), cb = std::cos(be), sb = std::sin(be);
    const double vca = v * ca, vsa = v * sa;
    // (v cos alpha) cos beta, v sin beta, (v sin alpha) cos beta; d/d (V, alpha, beta).
    const double vel[3] = {vca * cb, v * sb, vsa * cb};
    const double d[3][3] = {{ca * cb, (v * -sa) * cb, vca * -sb},
                            {sb, 0.0, v * cb},
                            {sa * cb, (v * ca) * cb, vsa * -sb}};
    for (int r = 0; r < 3; ++r) {
      if (r == 1 && !has_beta) continue;
      m.x[kStateU + r] = vel[r];
      m.measured[kStateU + r] = true;
      for (int i = 0; i < 3; ++i)
        if (std::isfinite(z[zi[i]])) m.d_outputs(kStateU + r, zi[i]) = d[r][i];
    }
    if (!has_beta) m.x[kStateV] = 0.0;
    return m;
  }
  Jet6 a[6];
  for (int i = 0; i < 6; ++i) {
    const double value = std::isfinite(z[zi[i]]) ? z[zi[i]] : 0.0;
    a[i] = Jet6(value, i);
  }
  const Eigen::Matrix<Jet6, 3, 1> vel = VelocityFromAirAngles(a[0], a[1], a[2]) +
                                        BodyFromNed(a[3], a[4], a[5]) * wind_ned.cast<Jet6>();
  for (int r = 0; r < 3; ++r) {
    if (r == 1 && !has_beta) continue;
    m.x[kStateU + r] = vel[r].a;
    m.measured[kStateU + r] = true;
    for (int i = 0; i < 6; ++i)
      if (std::isfinite(z[zi[i]])) m.d_outputs(kStateU + r, zi[i]) = vel[r].v[i];
  }
  if (!has_beta) m.x[kStateV] = 0.0;
  return m;
}

}  // namespace

MeasuredState MeasuredStateFromOutputs(const Eigen::Matrix<double, kStateOutputCount, 1>& z,
                                       const Eigen::Vector3d& wind_ned) {
  return MeasuredStateOf(z, wind_ned, true);
}

namespace internal {

MeasuredState MeasuredStateFromOutputsByJets(const Eigen::Matrix<double, kStateOutputCount, 1>& z,
                                             const Eigen::Vector3d& wind_ned) {
  return MeasuredStateOf(z, wind_ned, false);
}

}  // namespace internal

}  // namespace aeroid
