// The extended Kalman filter of the kinematic mode, templated on the scalar:
// run on double for the cost and the likelihood, on ceres::Jet<double, N> for
// exact derivatives of every innovation w.r.t. the parameters (the gain and
// covariance recursion included).
//
// Per sample i: propagate from i-1 (Heun step of the kinematics with the
// corrected inputs of samples i-1 and i; transition I + A dt + (A dt)^2 / 2;
// process noise dt^2 G diag(input_rms^2) G'), predict the outputs, form the
// innovations v_i = y_i - yhat_i (y interpolated at t_i + tau_j for a channel
// with delay tau_j; psi wrapped to +-pi), then update with the channels present
// one at a time (exact for diagonal R = diag(output_rms^2)).
//   KinematicFilterOutput<double> out;
//   bool ok = RunKinematicFilter(data, global, local, noise, /*want_states=*/true, &out);
#pragma once

#include <array>
#include <cmath>

#include <ceres/jet.h>
#include <Eigen/Core>

#include "estimation/kinematic_model.h"

namespace aeroid {

inline double ValueOf(double x) { return x; }
template <int N>
double ValueOf(const ceres::Jet<double, N>& x) {
  return x.a;
}
inline bool IsConstantZero(double x) { return x == 0.0; }
template <int N>
bool IsConstantZero(const ceres::Jet<double, N>& x) {
  return x.a == 0.0 && x.v.isZero();
}

// Noise levels of the filter (units of the channels).
struct KinematicNoise {
  std::array<double, kKinOutputs> output_rms{};    // measurement noise per output, > 0
  std::array<double, kKinInputs> input_rms{};      // noise per input channel, >= 0
  std::array<double, kKinStates> initial_sigma{};  // initial-state standard deviations, > 0
};

template <typename T>
struct KinematicFilterOutput {
  Eigen::Matrix<T, Eigen::Dynamic, kKinOutputs> innovation;     // 0 where nothing was measured
  Eigen::Matrix<double, Eigen::Dynamic, kKinOutputs> variance;  // S_jj, 0 where unmeasured
  Eigen::Matrix<double, Eigen::Dynamic, kKinStates> state;      // updated states (want_states)
  double neg_log_likelihood = 0.0;  // 1/2 sum_i (v' S^-1 v + ln det S), value part
  int diverged_at = -1;             // sample of divergence, or -1
};

// Measured output j at t_i + tau (linear interpolation); false if unavailable.
template <typename T>
bool DelayedMeasurement(const KinematicData& d, int j, int i, const T& tau, T* y) {
  if (IsConstantZero(tau)) {
    const double v = d.outputs(i, j);
    if (!std::isfinite(v)) return false;
    *y = T(v);
    return true;
  }
  const double s = i + ValueOf(tau) / d.dt;
  const int lo = static_cast<int>(std::floor(s));
  if (lo < 0 || lo + 1 >= d.n) return false;
  const double y0 = d.outputs(lo, j), y1 = d.outputs(lo + 1, j);
  if (!std::isfinite(y0) || !std::isfinite(y1)) return false;
  const T frac = T(static_cast<double>(i - lo)) + tau / d.dt;
  *y = T(y0) + T(y1 - y0) * frac;
  return true;
}

// g: kin::kNumGlobal values, l: kin::kNumLocal values. Returns false (and sets
// diverged_at) if the states leave the physical range (non-finite, airspeed
// outside 1..1500 m/s, |theta| above 88 deg).
template <typename T>
bool RunKinematicFilter(const KinematicData& d, const T* g, const T* l, const KinematicNoise& noise,
                        bool want_states, KinematicFilterOutput<T>* out) {
  using Mat7 = Eigen::Matrix<T, 7, 7>;
  const int n = d.n;
  out->innovation.setZero(n, kKinOutputs);
  out->variance.setZero(n, kKinOutputs);
  if (want_states) out->state.resize(n, kKinStates);
  out->neg_log_likelihood = 0.0;
  out->diverged_at = -1;

  KinState<T> x;
  for (int s = 0; s < kKinStates; ++s) x[s] = l[kin::kInitialState + s];
  const Vec3<T> wind(l[kin::kWind], l[kin::kWind + 1], l[kin::kWind + 2]);
  Mat7 p = Mat7::Zero();
  for (int s = 0; s < kKinStates; ++s) p(s, s) = T(noise.initial_sigma[s] * noise.initial_sigma[s]);
  Eigen::Matrix<T, 6, 6> input_var = Eigen::Matrix<T, 6, 6>::Zero();
  for (int a = 0; a < kKinInputs; ++a) input_var(a, a) = T(noise.input_rms[a] * noise.input_rms[a]);
  const T dt(d.dt);

  KinInputs<T> u_prev = CorrectedInputs(d, 0, g);
  for (int i = 0; i < n; ++i) {
    const KinInputs<T> u = i == 0 ? u_prev : CorrectedInputs(d, i, g);
    if (i > 0) {
      Mat7 a;
      Eigen::Matrix<T, 7, 6> gm;
      const KinState<T> k1 = KinematicDerivative(x, u_prev, &a, &gm);
      const KinState<T> k2 = KinematicDerivative<T>(x + dt * k1, u, nullptr, nullptr);
      x += T(0.5) * dt * (k1 + k2);
      const Mat7 ad = a * dt;
      const Mat7 phi = Mat7::Identity() + ad + T(0.5) * ad * ad;
      p = phi * p * phi.transpose() + (dt * dt) * gm * input_var * gm.transpose();
      u_prev = u;
    }
    const double airspeed =
        std::sqrt(ValueOf(x[0]) * ValueOf(x[0]) + ValueOf(x[1]) * ValueOf(x[1]) +
                  ValueOf(x[2]) * ValueOf(x[2]));
    if (!x.allFinite() || !(airspeed > 1.0 && airspeed < 1500.0) ||
        !(std::abs(ValueOf(x[4])) < 1.536)) {
      out->diverged_at = i;
      return false;
    }
    Mat7 c;
    const KinOutputVec<T> yhat = KinematicOutputs(d, x, u.omega, wind, g, &c);
    const KinState<T> x_prior = x;
    const Mat7 p_prior = p;
    for (int j = 0; j < kKinOutputs; ++j) {
      if (!d.has_output[j]) continue;
      T y;
      if (!DelayedMeasurement(d, j, i, g[kin::kDelayOut + j], &y)) continue;
      T v = y - yhat[j];
      if (j == 5) v -= T(2.0 * M_PI * std::round(ValueOf(v) / (2.0 * M_PI)));
      const Eigen::Matrix<T, 1, 7> cj = c.row(j);
      const Eigen::Matrix<T, 7, 1> pc = p * cj.transpose();
      // S_jj of the batch update (prior covariance) for the residual weights.
      out->variance(i, j) =
          ValueOf(cj.dot(p_prior * cj.transpose())) + noise.output_rms[j] * noise.output_rms[j];
      out->innovation(i, j) = v;
      // Sequential scalar update on the linearisation at the prior.
      const T e = v - cj.dot(x - x_prior);
      const T s = cj.dot(pc) + T(noise.output_rms[j] * noise.output_rms[j]);
      const Eigen::Matrix<T, 7, 1> k = pc / s;
      x += k * e;
      p -= k * pc.transpose();
      out->neg_log_likelihood +=
          0.5 * (ValueOf(e) * ValueOf(e) / ValueOf(s) + std::log(ValueOf(s)));
    }
    p = T(0.5) * (p + p.transpose()).eval();
    if (want_states)
      for (int s = 0; s < kKinStates; ++s) out->state(i, s) = ValueOf(x[s]);
  }
  return true;
}

}  // namespace aeroid
