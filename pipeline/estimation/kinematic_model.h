// The kinematic (data-compatibility) model: the inertial channels drive a
// point-mass kinematics whose outputs are the air-data, attitude and altitude
// channels, each through an instrument model. Templated on the scalar so that
// ceres::Jet carries exact parameter derivatives through the filter.
//
// Sensor convention (every channel, inputs and outputs alike): the sensor reads
//   measured = (1 + k) * true + b        (scale-factor error k, bias b)
// so the true value of an input is (raw - b) / (1 + k). Output channels may lag
// by tau: measured(t) = reading of the true value at t - tau.
//
// States x = (u, v, w) ground velocity in body axes [m/s], (phi, theta, psi)
// Euler angles NED -> body [rad], h altitude [m]. Inputs: specific force at the
// CG (moved from the accelerometer with model/sensor_model.h) and body rates.
// Outputs: airspeed, alpha, beta at their sensors (air-relative velocity
// v_body - BodyFromNed * wind_ned - gust_body, plus omega x r), phi, theta,
// psi, h. The gust (body axes, m/s) is a state of the filter when it has gust
// states (extended_kalman_filter.h), else zero.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/frames.h"
#include "model/sensor_model.h"

namespace aeroid {

inline constexpr int kKinStates = 7;
inline constexpr int kKinInputs = 6;            // ax ay az p q r
inline constexpr int kKinOutputs = 7;           // airspeed alpha beta phi theta psi altitude
inline constexpr double kKinGravity = 9.80665;  // m/s^2

// Canonical channels of the inputs and outputs, in model order.
inline constexpr std::array<const char*, kKinInputs> kKinInputChannels = {"ax", "ay", "az",
                                                                          "p",  "q",  "r"};
inline constexpr std::array<const char*, kKinOutputs> kKinOutputChannels = {
    "airspeed", "alpha", "beta", "phi", "theta", "psi", "altitude"};

// Global (instrument) parameters, shared by all maneuvers. Index blocks:
// input biases b_<in>, input scale factors k_<in>, output biases b_<out>,
// output scale factors k_<out>, output delays tau_<out> [s], offsets of the
// air-data sensors and of the accelerometer from their nominal positions [m,
// body axes].
namespace kin {
inline constexpr int kBiasIn = 0;    // + input index (0..5), unit of the input
inline constexpr int kScaleIn = 6;   // + input index, dimensionless
inline constexpr int kBiasOut = 12;  // + output index (0..6), unit of the output
inline constexpr int kScaleOut = 19;
inline constexpr int kDelayOut = 26;   // s
inline constexpr int kAirOffset = 33;  // dx_air, dy_air, dz_air (all three air-data sensors)
inline constexpr int kAccOffset = 36;  // dx_acc, dy_acc, dz_acc
inline constexpr int kNumGlobal = 39;
// Locals per maneuver: initial state (7), constant wind in NED (3) [m/s].
inline constexpr int kInitialState = 0;
inline constexpr int kWind = 7;
inline constexpr int kNumLocal = 10;
}  // namespace kin

// Parameter names ("b_ax", "k_alpha", "tau_beta", "dx_air", ...; locals
// "u0".."h0", "wind_n", "wind_e", "wind_d"), their SI units, and lookup.
const std::vector<std::string>& KinematicGlobalNames();
const std::vector<std::string>& KinematicLocalNames();
std::string KinematicGlobalUnit(int index);
std::string KinematicLocalUnit(int index);
int FindKinematicGlobal(const std::string& name);  // -1 if unknown
int FindKinematicLocal(const std::string& name);   // -1 if unknown

// One maneuver's data as the model consumes it (SI, uniform time grid).
struct KinematicData {
  std::string id;
  double dt = 0.0;        // s
  double start_time = 0;  // s
  int n = 0;
  Eigen::Matrix<double, Eigen::Dynamic, kKinInputs> inputs;  // raw ax ay az p q r
  Eigen::Matrix<double, Eigen::Dynamic, 3> omega_dot_raw;    // raw angular accelerations
  // Measured outputs; NaN where a sample or a whole channel is absent.
  Eigen::Matrix<double, Eigen::Dynamic, kKinOutputs> outputs;
  std::array<bool, kKinOutputs> has_output{};  // channel present and used
  // Nominal sensor positions relative to the CG, body axes, m.
  Eigen::Vector3d r_airspeed = Eigen::Vector3d::Zero(), r_alpha = Eigen::Vector3d::Zero(),
                  r_beta = Eigen::Vector3d::Zero(), r_acc = Eigen::Vector3d::Zero();
  // Mean of the measured airspeed [m/s] (0 if none): sets the time constants
  // of the filter's gust states.
  double mean_airspeed = 0.0;
  // Channels whose delay may be non-zero (free or held at a value) are
  // compared only on samples delay_margin .. n - 1 - delay_margin, so the set
  // of residuals does not change with the delay (a delay beyond the end of
  // the record would otherwise drop samples and lower the cost by their
  // share, pulling every delay up by whole samples).
  std::array<bool, kKinOutputs> delayed{};
  int delay_margin = 0;
  // Aerodynamic-force pseudo-measurements (kinematic_force_model.h): the
  // controls delta_e, delta_r [rad] (0 where not recorded), the reference
  // airspeed [m/s] and density ratio of the force model, and per axis (z, y)
  // whether the maneuver has the channels it needs; the coefficients' start
  // (a least-squares fit of this maneuver's own channels), their prior
  // sigmas (0 = held) and the fit's residual rms [m/s^2].
  Eigen::Matrix<double, Eigen::Dynamic, 2> controls;
  double force_v0 = 100.0, force_density0 = 1.0;
  // Per sample s (V/V0)^2 and s V/V0 from the measured airspeed and altitude
  // (NaN where the airspeed is missing).
  Eigen::Matrix<double, Eigen::Dynamic, 2> force_scale;
  std::array<bool, 2> has_force{};
  std::array<double, 8> force_start{}, force_sigma{};  // 4 slots per axis
  std::array<double, 2> force_fit_rms{};
};

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using KinState = Eigen::Matrix<T, kKinStates, 1>;
template <typename T>
using KinOutputVec = Eigen::Matrix<T, kKinOutputs, 1>;

// Corrected inputs at one sample: specific force at the CG and body rates.
template <typename T>
struct KinInputs {
  Vec3<T> force_cg;                          // m/s^2, body axes
  Vec3<T> omega;                             // rad/s, body axes
  Vec3<T> omega_dot = Vec3<T>::Zero();       // rad/s^2, body axes
};

template <typename T>
KinInputs<T> CorrectedInputs(const KinematicData& d, int i, const T* g) {
  using namespace kin;
  Vec3<T> acc, omega, omega_dot;
  for (int a = 0; a < 3; ++a) {
    acc[a] = (T(d.inputs(i, a)) - g[kBiasIn + a]) / (T(1.0) + g[kScaleIn + a]);
    omega[a] = (T(d.inputs(i, 3 + a)) - g[kBiasIn + 3 + a]) / (T(1.0) + g[kScaleIn + 3 + a]);
    omega_dot[a] = T(d.omega_dot_raw(i, a)) / (T(1.0) + g[kScaleIn + 3 + a]);
  }
  const Vec3<T> delta(g[kAccOffset], g[kAccOffset + 1], g[kAccOffset + 2]);
  // Force at r0 + delta moved to the CG: the nominal part through sensor_model,
  // the offset part by the same rigid-body terms.
  Vec3<T> f = SpecificForceAtCg(acc, omega, omega_dot, d.r_acc);
  f -= omega_dot.cross(delta) + omega.cross(omega.cross(delta));
  return {f, omega, omega_dot};
}

// xdot = f(x, u); A = df/dx (7x7), G = df/d(force_cg, omega) (7x6) if non-null.
template <typename T>
KinState<T> KinematicDerivative(const KinState<T>& x, const KinInputs<T>& u,
                                Eigen::Matrix<T, 7, 7>* a_out, Eigen::Matrix<T, 7, 6>* g_out) {
  using std::cos;
  using std::sin;
  using std::tan;
  const Vec3<T> vel = x.template head<3>();
  const T phi = x[3], theta = x[4];
  const T sf = sin(phi), cf = cos(phi), st = sin(theta), ct = cos(theta), tt = tan(theta);
  const T p = u.omega[0], q = u.omega[1], r = u.omega[2];
  KinState<T> xdot;
  // Gravity and Euler rates (model/frames.h) on the sines and cosines above.
  xdot.template head<3>() =
      u.force_cg + GravityInBodyFromTrig(sf, cf, st, ct, kKinGravity) - u.omega.cross(vel);
  xdot.template segment<3>(3) = EulerRatesFromTrig(sf, cf, tt, ct, u.omega);
  xdot[6] = st * vel[0] - sf * ct * vel[1] - cf * ct * vel[2];
  if (a_out) {
    Eigen::Matrix<T, 7, 7>& a = *a_out;
    a.setZero();
    const T g = T(kKinGravity);
    // -omega x v = v x omega; d/dv = -[omega x].
    a(0, 1) = r, a(0, 2) = -q, a(1, 0) = -r, a(1, 2) = p, a(2, 0) = q, a(2, 1) = -p;
    a(1, 3) = g * cf * ct, a(2, 3) = -g * sf * ct;
    a(0, 4) = -g * ct, a(1, 4) = -g * sf * st, a(2, 4) = -g * cf * st;
    const T qs_rc = q * sf + r * cf, qc_rs = q * cf - r * sf;
    a(3, 3) = qc_rs * tt, a(3, 4) = qs_rc / (ct * ct);
    a(4, 3) = -qs_rc;
    a(5, 3) = qc_rs / ct, a(5, 4) = qs_rc * st / (ct * ct);
    a(6, 0) = st, a(6, 1) = -sf * ct, a(6, 2) = -cf * ct;
    a(6, 3) = -cf * ct * vel[1] + sf * ct * vel[2];
    a(6, 4) = ct * vel[0] + sf * st * vel[1] + cf * st * vel[2];
  }
  if (g_out) {
    Eigen::Matrix<T, 7, 6>& gm = *g_out;
    gm.setZero();
    gm(0, 0) = gm(1, 1) = gm(2, 2) = T(1.0);
    // d(v x omega)/d omega = [v x].
    gm(0, 4) = -vel[2], gm(0, 5) = vel[1], gm(1, 3) = vel[2], gm(1, 5) = -vel[0];
    gm(2, 3) = -vel[1], gm(2, 4) = vel[0];
    gm(3, 3) = T(1.0), gm(3, 4) = sf * tt, gm(3, 5) = cf * tt;
    gm(4, 4) = cf, gm(4, 5) = -sf;
    gm(5, 4) = sf / ct, gm(5, 5) = cf / ct;
  }
  return xdot;
}

namespace internal {
// Gradient of the airspeed (j = 0), alpha (1) or beta (2) of an air-relative
// sensor velocity w.r.t. that velocity (only the row the output needs).
template <typename T>
Eigen::Matrix<T, 1, 3> AirDataGradient(const Vec3<T>& va, int j) {
  using std::sqrt;
  const T v2 = va.squaredNorm(), uw2 = va[0] * va[0] + va[2] * va[2];
  Eigen::Matrix<T, 1, 3> d;
  if (j == 0) {
    d = va.transpose() / sqrt(v2);
  } else if (j == 1) {
    d << -va[2] / uw2, T(0.0), va[0] / uw2;
  } else {
    // beta = asin(v_y / V): d beta = (e_y V^2 - v_y va) / (V^2 sqrt(u^2 + w^2)).
    const T den = v2 * sqrt(uw2);
    d << -va[1] * va[0] / den, (v2 - va[1] * va[1]) / den, -va[1] * va[2] / den;
  }
  return d;
}
}  // namespace internal

// Model outputs (as the instruments read them, before the delay) and
// C = dy/dx (7x7) if non-null. `wind_ned` in m/s; `gust_body` (m/s, body
// axes; null = none) moves the air like the wind, and c_gust = dy/d gust_body
// (7x3) if non-null; c_omega = dy/d omega (7x3: the rate-induced flow at
// sensors off the CG) if non-null.
template <typename T>
KinOutputVec<T> KinematicOutputs(const KinematicData& d, const KinState<T>& x, const Vec3<T>& omega,
                                 const Vec3<T>& wind_ned, const T* g, Eigen::Matrix<T, 7, 7>* c_out,
                                 const Vec3<T>* gust_body = nullptr,
                                 Eigen::Matrix<T, 7, 3>* c_gust = nullptr,
                                 Eigen::Matrix<T, 7, 3>* c_omega = nullptr) {
  using namespace kin;
  using std::cos;
  using std::sin;
  // The attitude's sines and cosines once, for the rotation and (with c_out)
  // its derivative: the same values BodyFromNed computes for itself.
  const T sf = sin(x[3]), cf = cos(x[3]), st = sin(x[4]), ct = cos(x[4]);
  const Vec3<T> wind_body =
      BodyFromNedFromTrig<T>(sf, cf, st, ct, sin(x[5]), cos(x[5])) * wind_ned;
  const Vec3<T> delta(g[kAirOffset], g[kAirOffset + 1], g[kAirOffset + 2]);
  Vec3<T> va_cg = x.template head<3>() - wind_body + omega.cross(delta);
  if (gust_body) va_cg -= *gust_body;
  const std::array<const Eigen::Vector3d*, 3> pos = {&d.r_airspeed, &d.r_alpha, &d.r_beta};
  KinOutputVec<T> y;
  // Derivative of the air-relative velocity w.r.t. phi, theta, psi: a_i x (R w).
  Eigen::Matrix<T, 3, 3> dva_dangles;
  if (c_out) {
    const Vec3<T> a1(T(1.0), T(0.0), T(0.0)), a2(T(0.0), cf, -sf), a3(-st, sf * ct, cf * ct);
    dva_dangles.col(0) = a1.cross(wind_body);
    dva_dangles.col(1) = a2.cross(wind_body);
    dva_dangles.col(2) = a3.cross(wind_body);
    c_out->setZero();
  } else {
    dva_dangles.setZero();  // unused; set so that no path reads it uninitialised
  }
  if (c_gust) c_gust->setZero();
  if (c_omega) c_omega->setZero();
  for (int j = 0; j < 3; ++j) {
    const AirAngles<T> at = AirDataAtSensor(va_cg, omega, *pos[j]);
    const T truth = j == 0 ? at.airspeed : (j == 1 ? at.alpha : at.beta);
    const T scale = T(1.0) + g[kScaleOut + j];
    y[j] = scale * truth + g[kBiasOut + j];
    if (c_out || c_gust || c_omega) {
      const Vec3<T> va = va_cg + omega.cross(pos[j]->cast<T>());
      const Eigen::Matrix<T, 1, 3> grad = internal::AirDataGradient(va, j);
      if (c_out) {
        c_out->template block<1, 3>(j, 0) = scale * grad;
        c_out->template block<1, 3>(j, 3) = scale * grad * dva_dangles;
      }
      if (c_gust) c_gust->row(j) = -scale * grad;
      if (c_omega) {
        // d(omega x r)/d omega = -[r x], r = sensor position + air-data offset.
        const Vec3<T> rr = pos[j]->cast<T>() + delta;
        Eigen::Matrix<T, 3, 3> skew;
        skew << T(0.0), -rr[2], rr[1], rr[2], T(0.0), -rr[0], -rr[1], rr[0], T(0.0);
        c_omega->row(j) = -scale * grad * skew;
      }
    }
  }
  for (int j = 3; j < 7; ++j) {
    const T scale = T(1.0) + g[kScaleOut + j];
    y[j] = scale * x[j] + g[kBiasOut + j];
    if (c_out) (*c_out)(j, j) = scale;
  }
  return y;
}

// A first guess of the initial state from the measurements at sample i (wind
// zero, instrument errors ignored): the inverse of the output equations.
KinState<double> KinematicStateFromMeasurements(const KinematicData& d, int i);

}  // namespace aeroid
