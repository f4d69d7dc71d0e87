// The extended Kalman filter of the kinematic mode, templated on the scalar:
// run on double for the cost and the likelihood, on ceres::Jet<double, N> for
// exact derivatives of every innovation w.r.t. the parameters (the gain and
// covariance recursion included).
//
// States: the seven kinematic states of kinematic_model.h and, when
// noise.gust_length > 0, three gust states: the turbulence velocity (u, v, w)
// in body axes [m/s], each a first-order Gauss-Markov process
//   d gust_a / dt = -gust_a / T_a + white noise,  stationary rms noise.gust_rms[a],
// with T_u = L / V and T_v = T_w = L / (2 V) (L = noise.gust_length, V the
// maneuver's mean airspeed): the time constants whose integral scales equal
// those of the Dryden spectra (MIL-F-8785C; the lateral and vertical Dryden
// autocorrelations integrate to sigma^2 L / (2 V)). The gusts move the air
// relative to the aircraft: air velocity = ground velocity - wind - gust.
//
// Per sample i: propagate from i-1 (Heun step of the kinematics with the
// corrected inputs of samples i-1 and i, each moved by
// (-u_{i-2} + u_{i-1} + u_i - u_{i+1}) / 24 so that the step integrates the
// inputs as the cubic through the four samples, not the straight line
// between two; or, with KinematicPrediction::kRk4, an RK4 step whose half
// step takes that cubic's value; and of the gust decay; transition
// I + A dt + (A dt)^2 / 2; process noise dt^2 G diag(input_rms^2) G' on the
// kinematic states and rms^2 (1 - phi^2) on each gust state, phi its own
// transition, so the gusts keep their rms; all on the non-zero structure of A
// and the output rows, which is 3x cheaper on Jets than dense products),
// predict the outputs, form the innovations v_i = y_i - yhat_i (for a channel
// with delay tau_j: the sample that measured the truth at t_i + offset, offset
// in [-dt/2, dt/2), against the model output carried there along the model's
// own path from the previous sample's updated state to the prediction: the
// cubic Hermite through both ends with their output rates; psi wrapped to
// +-pi),
// then update with the channels present one at a time (exact for diagonal
// R = diag(output_rms^2)). With noise.forces() (experimental, needs gust
// states) the normal and side force are first updated as pseudo-measurements
// of the flow at t_i (kinematic_force_model.h; their coefficients are eight
// more states), and the recorded output innovations are conditioned on them.
//   KinematicFilterOutput<double> out;
//   bool ok = RunKinematicFilter(data, global, local, noise, /*want_states=*/true, &out);
#pragma once

#include <array>
#include <cmath>
#include <optional>

#include <ceres/jet.h>
#include <Eigen/Core>

#include "estimation/kinematic_covariance.h"
#include "estimation/kinematic_force_model.h"
#include "estimation/kinematic_model.h"

namespace aeroid {

// How the prediction integrates the kinematics over a sample step (the
// inputs are samples; between them, the cubic through the four around the
// step):
//   kHeun: Euler predictor, trapezoidal corrector, each end's inputs moved
//          so that the step integrates the inputs' cubic (2nd order in the
//          states);
//   kRk4:  classical Runge-Kutta, the inputs at the half step the cubic's
//          value there (4th order in the states).
enum class KinematicPrediction { kHeun, kRk4 };

// Noise levels of the filter (units of the channels), and its settings.
struct KinematicNoise {
  std::array<double, kKinOutputs> output_rms{};    // measurement noise per output, > 0
  std::array<double, kKinInputs> input_rms{};      // noise per input channel, >= 0
  std::array<double, kKinStates> initial_sigma{};  // initial-state standard deviations, > 0
  // Gust states: scale length L [m] (0 = no gust states) and the stationary
  // rms of the body-axis gust velocity u, v, w [m/s], >= 0.
  double gust_length = 0.0;
  std::array<double, kKinGusts> gust_rms{};
  // Aerodynamic-force pseudo-measurements (z, y) of kinematic_force_model.h:
  // the rms of each [m/s^2]; 0 = not used. Only with gust states.
  std::array<double, 2> force_rms{};
  // Random walk of each axis's constant force term [m/s^2 per sqrt(s)]: the
  // slow model error goes there, so the force informs the fast part of the
  // gust (what the delays need) and leaves the slow part to the vanes and
  // the kinematics (what the scale factors and biases need).
  std::array<double, 2> force_walk{};
  KinematicPrediction prediction = KinematicPrediction::kRk4;  // the stage's default too
  bool gusts() const { return gust_length > 0.0; }
  bool forces() const { return gusts() && (force_rms[0] > 0.0 || force_rms[1] > 0.0); }
};

template <typename T>
struct KinematicFilterOutput {
  Eigen::Matrix<T, Eigen::Dynamic, kKinOutputs> innovation;     // 0 where nothing was measured
  Eigen::Matrix<double, Eigen::Dynamic, kKinOutputs> variance;  // S_jj, 0 where unmeasured
  Eigen::Matrix<double, Eigen::Dynamic, kKinStates> state;      // updated states (want_states)
  Eigen::Matrix<double, Eigen::Dynamic, kKinGusts> gust;  // updated gust states, m/s (want_states)
  // Innovations of the force pseudo-measurements z, y [m/s^2] and their
  // variances, 0 where unused.
  Eigen::Matrix<T, Eigen::Dynamic, 2> force_innovation;
  Eigen::Matrix<double, Eigen::Dynamic, 2> force_variance;
  double neg_log_likelihood = 0.0;  // 1/2 sum_i (v' S^-1 v + ln det S), value part
  int diverged_at = -1;             // sample of divergence, or -1
};

// The raw sample of output j that measured the truth nearest to t_i
// (sample lo = round(i + tau/dt) measured the truth at t_i + offset, offset in
// [-dt/2, dt/2)); false if unavailable. The model output is carried to t_i +
// offset along the model's own path (see RunKinematicFilter), so the noise
// of every sample counts alike: interpolating between noisy samples instead
// would average noise and pull every delay towards half a sample. The
// nearest sample, not the one before: the update corrects the state at t_i,
// and a sample that saw the air up to a whole sample earlier (floor) made the
// gust states lag and, in turbulence, every delay come out late.
template <typename T>
bool DelayedMeasurement(const KinematicData& d, int j, int i, const T& tau, double* y, T* offset) {
  if (IsConstantZero(tau)) {
    *y = d.outputs(i, j);
    *offset = T(0.0);
    return std::isfinite(*y);
  }
  const double s = i + ValueOf(tau) / d.dt;
  const int lo = static_cast<int>(std::floor(s + 0.5));
  if (lo < 0 || lo >= d.n) return false;
  *y = d.outputs(lo, j);
  *offset = T((lo - i) * d.dt) - tau;
  return std::isfinite(*y);
}

// Time constants T_u, T_v, T_w [s] of the gust states of maneuver d (see above).
inline std::array<double, kKinGusts> GustTimeConstants(const KinematicData& d,
                                                       const KinematicNoise& noise) {
  const double v = d.mean_airspeed > 1.0 ? d.mean_airspeed : 100.0;
  const double t = noise.gust_length / v;
  return {t, 0.5 * t, 0.5 * t};
}

// Per-sample transition phi_a of each gust state (the Heun step of
// -gust / T_a, 1 - h + h^2 / 2 with h = dt / T_a, as the state propagation
// uses) and its discrete noise variance q_a = rms_a^2 (1 - phi_a^2), which
// keeps the gust at its stationary rms.
inline void GustTransition(const KinematicData& d, const KinematicNoise& noise,
                           std::array<double, kKinGusts>* phi, std::array<double, kKinGusts>* q) {
  const std::array<double, kKinGusts> tc = GustTimeConstants(d, noise);
  for (int a = 0; a < kKinGusts; ++a) {
    const double h = d.dt / tc[a];
    (*phi)[a] = 1.0 - h + 0.5 * h * h;
    (*q)[a] = noise.gust_rms[a] * noise.gust_rms[a] * (1.0 - (*phi)[a] * (*phi)[a]);
  }
}


// g: kin::kNumGlobal values, l: kin::kNumLocal values. Returns false (and sets
// diverged_at) if the states leave the physical range (non-finite, airspeed
// outside 1..1500 m/s, |theta| above 88 deg).
template <typename T>
bool RunKinematicFilter(const KinematicData& d, const T* g, const T* l, const KinematicNoise& noise,
                        bool want_states, KinematicFilterOutput<T>* out) {
  constexpr int N = kKinAllStates;
  using MatN = Eigen::Matrix<T, N, N>;
  using VecN = Eigen::Matrix<T, N, 1>;
  const int n = d.n;
  const bool gusts = noise.gusts();
  const bool forces = noise.forces();
  const int ns = forces ? N : gusts ? kKinFilterStates : kKinStates;  // states in use
  out->innovation.setZero(n, kKinOutputs);
  out->force_innovation.setZero(n, 2);
  out->force_variance.setZero(n, 2);
  out->variance.setZero(n, kKinOutputs);
  if (want_states) {
    out->state.resize(n, kKinStates);
    out->gust.setZero(n, kKinGusts);
  }
  out->neg_log_likelihood = 0.0;
  out->diverged_at = -1;

  VecN x = VecN::Zero();  // kinematic states, then gusts (start at their mean, 0)
  for (int s = 0; s < kKinStates; ++s) x[s] = l[kin::kInitialState + s];
  const Vec3<T> wind(l[kin::kWind], l[kin::kWind + 1], l[kin::kWind + 2]);
  MatN p = MatN::Zero();
  for (int s = 0; s < kKinStates; ++s) p(s, s) = T(noise.initial_sigma[s] * noise.initial_sigma[s]);
  // Gust decay per step (Heun on -gust/T, as the transition) and the noise
  // that keeps each gust at its stationary rms.
  std::array<double, kKinGusts> decay{}, gust_q{};
  if (gusts) {
    GustTransition(d, noise, &decay, &gust_q);
    for (int a = 0; a < kKinGusts; ++a)
      p(kKinStates + a, kKinStates + a) = T(noise.gust_rms[a] * noise.gust_rms[a]);
  }
  // Force coefficients: the maneuver's least-squares start; the constant
  // terms walk (below), the others are constant.
  std::array<bool, 2> force_axis{};
  if (forces) {
    for (int axis = 0; axis < 2; ++axis)
      force_axis[axis] = d.has_force[axis] && noise.force_rms[axis] > 0.0;
    for (int c = 0; c < kKinForceStates; ++c) {
      if (!force_axis[c / kKinForceSlots]) continue;
      x[kKinFilterStates + c] = T(d.force_start[c]);
      p(kKinFilterStates + c, kKinFilterStates + c) = T(d.force_sigma[c] * d.force_sigma[c]);
    }
  }
  const std::array<double, kKinInputs>& input_sigma = noise.input_rms;
  const T dt(d.dt);

  KinInputs<T> u_prev = CorrectedInputs(d, 0, g);
  // The samples around the step i-1 -> i: u_before = i-2, u_next = i+1.
  KinInputs<T> u_before = u_prev, u_next = n > 1 ? CorrectedInputs(d, 1, g) : u_prev;
  // Outputs at the updated state of the previous sample, for delayed channels.
  bool any_delay = false;
  for (int j = 0; j < kKinOutputs; ++j)
    any_delay |= d.has_output[j] && !IsConstantZero(g[kin::kDelayOut + j]);
  // The output after the last update, its Jacobians there (for its rate
  // along the model's path) and that rate.
  KinOutputVec<T> yhat_after_prev, ydot_after_prev;
  Eigen::Matrix<T, 7, 7> c7_prev;
  Eigen::Matrix<T, 7, kKinGusts> cg_prev, cw_prev;
  Vec3<T> gust_prev = Vec3<T>::Zero(), omega_dot_prev = Vec3<T>::Zero();
  std::array<double, kKinGusts> gust_tc{};
  if (gusts) gust_tc = GustTimeConstants(d, noise);
  // Output rate dy/dt along the model's path: C xdot + C_gust gustdot +
  // C_omega omegadot (the gusts decay as -gust / T_a).
  auto output_rate = [&](const Eigen::Matrix<T, 7, 7>& cx, const Eigen::Matrix<T, 7, 3>& cgu,
                         const Eigen::Matrix<T, 7, 3>& cw, const KinState<T>& xdot,
                         const Vec3<T>& gust_now, const Vec3<T>& omega_dot) {
    KinOutputVec<T> r = cx * xdot + cw * omega_dot;
    if (gusts) {
      Vec3<T> gdot;
      for (int a = 0; a < kKinGusts; ++a) gdot[a] = -gust_now[a] / T(gust_tc[a]);
      r += cgu * gdot;
    }
    return r;
  };
  Eigen::Matrix<T, 7, 7> c7;
  Eigen::Matrix<T, 7, kKinGusts> cg, cw;
  Eigen::Matrix<T, 7, N> c = Eigen::Matrix<T, 7, N>::Zero();
  for (int i = 0; i < n; ++i) {
    const KinInputs<T> u = i == 0 ? u_prev : u_next;
    if (i > 0) {
      if (i + 1 < n) u_next = CorrectedInputs(d, i + 1, g);
      Eigen::Matrix<T, 7, 7> a;
      Eigen::Matrix<T, 7, 6> gm;
      const KinState<T> xk = x.template head<kKinStates>();
      if (noise.prediction == KinematicPrediction::kRk4) {
        // The half step's inputs: the cubic through the four samples around
        // the step (their mean at the first and last step).
        KinInputs<T> um = u_prev;
        if (i >= 2 && i + 1 < n) {
          um.force_cg = (T(9.0) * (u_prev.force_cg + u.force_cg) - u_before.force_cg -
                         u_next.force_cg) / T(16.0);
          um.omega = (T(9.0) * (u_prev.omega + u.omega) - u_before.omega - u_next.omega) / T(16.0);
        } else {
          um.force_cg = T(0.5) * (u_prev.force_cg + u.force_cg);
          um.omega = T(0.5) * (u_prev.omega + u.omega);
        }
        const T h2 = T(0.5) * dt;
        const KinState<T> k1 = KinematicDerivative(xk, u_prev, &a, &gm);
        const KinState<T> k2 = KinematicDerivative<T>(xk + h2 * k1, um, nullptr, nullptr);
        const KinState<T> k3 = KinematicDerivative<T>(xk + h2 * k2, um, nullptr, nullptr);
        const KinState<T> k4 = KinematicDerivative<T>(xk + dt * k3, u, nullptr, nullptr);
        if (any_delay)
          ydot_after_prev = output_rate(c7_prev, cg_prev, cw_prev, k1, gust_prev, omega_dot_prev);
        x.template head<kKinStates>() += dt / T(6.0) * (k1 + T(2.0) * (k2 + k3) + k4);
      } else {
        // The straight line between two samples integrates a signal of
        // frequency w to 1 - (w dt)^2 / 12 of its amplitude, and the flow
        // angles' scale factors took that up (k_beta +1.2 to +1.6 bounds on
        // calm demo seeds at 20 Hz); the cubic through four samples to
        // 1 - O((w dt)^4). Not at the first and last step.
        KinInputs<T> ua = u_prev, ub = u;
        if (i >= 2 && i + 1 < n) {
          const Vec3<T> df = (u_prev.force_cg + u.force_cg - u_before.force_cg - u_next.force_cg) / T(24.0);
          const Vec3<T> dw = (u_prev.omega + u.omega - u_before.omega - u_next.omega) / T(24.0);
          ua.force_cg += df, ub.force_cg += df;
          ua.omega += dw, ub.omega += dw;
        }
        const KinState<T> k1 = KinematicDerivative(xk, ua, &a, &gm);
        const KinState<T> k2 = KinematicDerivative<T>(xk + dt * k1, ub, nullptr, nullptr);
        if (any_delay)
          ydot_after_prev = output_rate(c7_prev, cg_prev, cw_prev, k1, gust_prev, omega_dot_prev);
        x.template head<kKinStates>() += T(0.5) * dt * (k1 + k2);
      }
      internal::PropagateCovariance<T, N>((a * dt).eval(), gm, input_sigma, dt, &p, ns);
      if (gusts) {
        for (int ga = 0; ga < kKinGusts; ++ga) x[kKinStates + ga] *= decay[ga];
        internal::PropagateGustCovariance(decay, gust_q, &p, ns);
      }
      if (forces) {
        // The constant term walks (force_walk, m/s^2 per sqrt(s)).
        for (int axis = 0; axis < 2; ++axis) {
          const int c0 = kKinFilterStates + kKinForceSlots * axis;
          if (force_axis[axis] && noise.force_walk[axis] > 0.0)
            p(c0, c0) += T(noise.force_walk[axis] * noise.force_walk[axis] * d.dt);
        }
      }
      u_before = u_prev;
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
    const Vec3<T> gust = x.template segment<kKinGusts>(kKinStates);
    const KinOutputVec<T> yhat =
        KinematicOutputs(d, KinState<T>(x.template head<kKinStates>()), u.omega, wind, g, &c7,
                         gusts ? &gust : nullptr, gusts ? &cg : nullptr, any_delay ? &cw : nullptr);
    // The output rate at the prediction, for the delayed channels' Hermite.
    KinOutputVec<T> ydot;
    if (any_delay && i > 0) {
      if (!gusts) cg.setZero();
      const KinState<T> xk = x.template head<kKinStates>();
      ydot = output_rate(c7, cg, cw, KinematicDerivative<T>(xk, u, nullptr, nullptr), gust,
                         u.omega_dot);
    }
    c.template leftCols<7>() = c7;
    if (gusts) c.template middleCols<kKinGusts>(kKinStates) = cg;
    const VecN x_prior = x;
    // The force pseudo-measurements first (they see the flow at t_i, the
    // delayed channels' samples after them too), on the linearisation at the
    // prior: innovation f - f(x_prior) - c (x - x_prior).
    if (forces) {
      const Vec3<T> wind_body = BodyFromNed(x[3], x[4], x[5]) * wind;
      const Vec3<T> va = x.template head<3>() - wind_body - gust;
      for (int axis = 0; axis < 2; ++axis) {
        if (!force_axis[axis]) continue;
        Vec3<T> gva;
        Eigen::Matrix<T, kKinForceSlots, 1> gc;
        const int c0 = kKinFilterStates + kKinForceSlots * axis;
        if (!std::isfinite(d.force_scale(i, 0))) continue;
        const T fhat =
            ForceModel<T>(d, axis, i, va, &x_prior[c0], u.omega[axis == 0 ? 1 : 2], &gva, &gc);
        VecN row = VecN::Zero();
        for (int a3 = 0; a3 < 3; ++a3) row[a3] = gva[a3], row[kKinStates + a3] = -gva[a3];
        for (int c5 = 0; c5 < kKinForceSlots; ++c5)
          if (d.force_sigma[kKinForceSlots * axis + c5] > 0.0) row[c0 + c5] = gc[c5];
        std::array<int, kKinAllStates> nz;
        int nnz = 0;
        for (int q = 0; q < ns; ++q)
          if (!IsConstantZero(row[q])) nz[nnz++] = q;
        T e = u.force_cg[axis == 0 ? 2 : 1] - fhat;
        for (int a2 = 0; a2 < nnz; ++a2) e -= row[nz[a2]] * (x[nz[a2]] - x_prior[nz[a2]]);
        const T sv = internal::ScalarUpdate(
            nz, nnz, [&](int a2) -> const T& { return row[nz[a2]]; }, e,
            T(noise.force_rms[axis] * noise.force_rms[axis]), ns, &x, &p);
        out->force_innovation(i, axis) = e;
        out->force_variance(i, axis) = ValueOf(sv);
        out->neg_log_likelihood +=
            0.5 * (ValueOf(e) * ValueOf(e) / ValueOf(sv) + std::log(ValueOf(sv)));
      }
    }
    // The state after the force pseudo-measurements (only with them).
    std::optional<VecN> x_base;
    if (forces) x_base = x;
    Eigen::Matrix<double, N, N> p_prior;  // values only: S_jj for the weights
    for (int r = 0; r < ns; ++r)  // the lower half is current (ScalarUpdate)
      for (int q = 0; q < ns; ++q) p_prior(r, q) = ValueOf(r >= q ? p(r, q) : p(q, r));
    for (int j = 0; j < kKinOutputs; ++j) {
      if (!d.has_output[j]) continue;
      if (d.delayed[j] && (i < d.delay_margin || i >= n - d.delay_margin)) continue;
      double y;
      T offset;
      if (!DelayedMeasurement(d, j, i, g[kin::kDelayOut + j], &y, &offset)) continue;
      T v = T(y) - yhat[j];
      // The model output at t_i + offset, on the model's own (noise-free)
      // path from the output after the last update (s = 0) to the prediction
      // now (s = 1): the cubic Hermite through both with their output rates,
      // back for offset < 0, on (s < 1.5) for offset > 0. A straight line
      // through the two ends instead scaled a signal of frequency w by
      // 1 + f (1 + f) (w dt)^2 / 2 at f = offset / dt and biased the flow
      // angles' scale factors by whole bounds (k_beta -2.4 bounds on every
      // calm demo seed at a 0.04 s delay and 20 Hz, +3.7 at 0.025 s).
      if (!IsConstantZero(offset) && i > 0) {
        const T sh = T(1.0) + offset / dt, s2 = sh * sh, s3 = s2 * sh;
        const T h00 = T(2.0) * s3 - T(3.0) * s2 + T(1.0), h10 = s3 - T(2.0) * s2 + sh;
        const T h01 = T(3.0) * s2 - T(2.0) * s3, h11 = s3 - s2;
        v = T(y) - (h00 * yhat_after_prev[j] + h10 * dt * ydot_after_prev[j] + h01 * yhat[j] +
                    h11 * dt * ydot[j]);
      }
      if (j == 5) v -= T(2.0 * M_PI * std::round(ValueOf(v) / (2.0 * M_PI)));
      // The output row is sparse (an attitude or altitude output is one
      // state): work on its non-zero entries only.
      std::array<int, kKinAllStates> nz;
      const int nnz = internal::NonZeroIndices(c, j, ns, &nz);
      const T r2 = T(noise.output_rms[j] * noise.output_rms[j]);
      // S_jj of the batch update (prior covariance) for the residual weights.
      double var = ValueOf(r2);
      for (int a2 = 0; a2 < nnz; ++a2)
        for (int b2 = 0; b2 < nnz; ++b2)
          var += ValueOf(c(j, nz[a2])) * p_prior(nz[a2], nz[b2]) * ValueOf(c(j, nz[b2]));
      out->variance(i, j) = var;
      // The recorded innovation is conditioned on the force
      // pseudo-measurements of the same sample (as var is), not on the
      // other channels (the batch innovation of the Eq. 5 cost).
      T v_rec = v;
      if (forces)
        for (int a2 = 0; a2 < nnz; ++a2)
          v_rec -= c(j, nz[a2]) * ((*x_base)[nz[a2]] - x_prior[nz[a2]]);
      out->innovation(i, j) = v_rec;
      // Sequential scalar update on the linearisation at the prior.
      T e = v;
      for (int a2 = 0; a2 < nnz; ++a2) e -= c(j, nz[a2]) * (x[nz[a2]] - x_prior[nz[a2]]);
      const T s = internal::ScalarUpdate(
          nz, nnz, [&](int a2) -> const T& { return c(j, nz[a2]); }, e, r2, ns, &x, &p);
      out->neg_log_likelihood +=
          0.5 * (ValueOf(e) * ValueOf(e) / ValueOf(s) + std::log(ValueOf(s)));
    }
    internal::MirrorLower(ns, &p);
    if (any_delay) {
      const Vec3<T> gust_upd = x.template segment<kKinGusts>(kKinStates);
      yhat_after_prev =
          KinematicOutputs<T>(d, KinState<T>(x.template head<kKinStates>()), u.omega, wind, g,
                              &c7_prev, gusts ? &gust_upd : nullptr, gusts ? &cg_prev : nullptr,
                              &cw_prev);
      if (!gusts) cg_prev.setZero();
      gust_prev = gust_upd;
      omega_dot_prev = u.omega_dot;
    }
    if (want_states) {
      for (int s = 0; s < kKinStates; ++s) out->state(i, s) = ValueOf(x[s]);
      if (gusts)
        for (int a = 0; a < kKinGusts; ++a) out->gust(i, a) = ValueOf(x[kKinStates + a]);
    }
  }
  return true;
}

}  // namespace aeroid
