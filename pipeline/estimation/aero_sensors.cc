// The aerodynamic mode's sensor equations (see aero_sensors.h).
#include "estimation/aero_sensors.h"

#include <cmath>

#include <Eigen/Geometry>

#include "core/error.h"
#include "model/frames.h"

namespace aeroid {
namespace {

// [r]x such that [r]x w = r x w.
Eigen::Matrix3d Cross(const Eigen::Vector3d& r) {
  Eigen::Matrix3d m;
  m << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return m;
}

constexpr int kAir[3] = {static_cast<int>(AeroOutput::kAirspeed),
                         static_cast<int>(AeroOutput::kAlpha), static_cast<int>(AeroOutput::kBeta)};

}  // namespace

AeroSensors SensorsOfManeuver(const Maneuver& m) {
  AeroSensors s;
  auto at = [&](const char* name) {
    auto it = m.sensors.find(name);
    return it == m.sensors.end() ? Eigen::Vector3d::Zero() : it->second.position_body;
  };
  s.airspeed_probe = at("airspeed_probe");
  s.alpha_vane = at("alpha_vane");
  s.beta_vane = at("beta_vane");
  s.accelerometer = at("accelerometer");
  return s;
}

void AirDataAtSensors(const StateVector& x, const Eigen::Vector3d& wind_ned, const AeroSensors& s,
                      StateOutputs* h) {
  if (s.AirDataAtCg()) return;
  const Eigen::Vector3d omega = x.segment<3>(kStateP);
  const Eigen::Vector3d* pos[3] = {&s.airspeed_probe, &s.alpha_vane, &s.beta_vane};
  for (int c = 0; c < 3; ++c) {
    const Eigen::Vector3d& r = *pos[c];
    if (r.isZero()) continue;
    // The air at the sensor moves as the CG's would for a state whose
    // velocity is v + omega x r; d(omega x r)/d omega = -[r]x.
    StateVector xs = x;
    xs.segment<3>(kStateU) += omega.cross(r);
    const StateOutputs hs = EvaluateStateOutputs(xs, wind_ned);
    h->value[kAir[c]] = hs.value[kAir[c]];
    h->d_state.row(kAir[c]) = hs.d_state.row(kAir[c]);
    h->d_state.block<1, 3>(kAir[c], kStateP) -=
        hs.d_state.block<1, 3>(kAir[c], kStateU) * Cross(r);
  }
}

Eigen::Vector3d AccelerometerReading(const Eigen::Vector3d& f_cg, const Eigen::Vector3d& w,
                                     const Eigen::Vector3d& wdot, const Eigen::Vector3d& r,
                                     Eigen::Matrix3d* d_omega, Eigen::Matrix3d* d_omega_dot) {
  // f + wdot x r + w x (w x r) = f + wdot x r + w (w.r) - r (w.w).
  if (d_omega_dot) *d_omega_dot = -Cross(r);
  if (d_omega)
    *d_omega = w.dot(r) * Eigen::Matrix3d::Identity() + w * r.transpose() - 2.0 * r * w.transpose();
  return f_cg + wdot.cross(r) + w.cross(w.cross(r));
}

Eigen::Matrix<double, kStateOutputCount, Eigen::Dynamic> MeasurementToCgCorrection(
    const Eigen::Matrix<double, kAeroOutputCount, Eigen::Dynamic>& y, double dt,
    const AeroSensors& s) {
  const int n = static_cast<int>(y.cols());
  Eigen::Matrix<double, kStateOutputCount, Eigen::Dynamic> c =
      Eigen::Matrix<double, kStateOutputCount, Eigen::Dynamic>::Zero(kStateOutputCount, n);
  if (n < 2 || (s.AirDataAtCg() && !s.AirDataDelayed())) return c;
  // Air data at the sample's own time: y(t_i + tau), held at the end; by
  // Catmull-Rom interpolation, whose first derivative in tau is continuous
  // (linear interpolation made the cost kink at every whole sample of an
  // estimated delay, and the fit stopped in a false minimum beyond one).
  // Linear next to a missing sample.
  Eigen::Matrix<double, 3, Eigen::Dynamic> air(3, n);
  for (int k = 0; k < 3; ++k) {
    const double shift = s.air_data_delay_s[k] / dt;
    const int row = kAir[k];
    for (int i = 0; i < n; ++i) {
      const double at = std::min(i + shift, static_cast<double>(n - 1));
      const int lo = std::min(static_cast<int>(at), n - 2);
      const double f = at - lo;
      const double a = y(row, lo), b = y(row, lo + 1);
      const double p0 = y(row, std::max(lo - 1, 0)), p3 = y(row, std::min(lo + 2, n - 1));
      if (!std::isfinite(b)) {
        air(k, i) = a;
      } else if (!std::isfinite(p0) || !std::isfinite(p3)) {
        air(k, i) = a + f * (b - a);
      } else {
        air(k, i) = a + 0.5 * f *
                            ((b - p0) + f * ((2.0 * p0 - 5.0 * a + 4.0 * b - p3) +
                                             f * (-p0 + 3.0 * a - 3.0 * b + p3)));
      }
    }
  }
  const int ip = static_cast<int>(AeroOutput::kP);
  for (int i = 0; i < n; ++i) {
    double v = air(0, i), al = air(1, i), be = air(2, i);
    Eigen::Vector3d w = y.block<3, 1>(ip, i);
    if (!w.allFinite()) w.setZero();
    if (std::isfinite(v) && std::isfinite(al) && !s.AirDataAtCg()) {
      // Each sensor reads the CG air velocity plus omega x r; remove it per
      // quantity (a first-order inversion, ample for the update target).
      const double b0 = std::isfinite(be) ? be : 0.0;
      const Eigen::Vector3d u_cg_probe =
          VelocityFromAirAngles(v, al, b0) - w.cross(s.airspeed_probe);
      const Eigen::Vector3d u_cg_alpha = VelocityFromAirAngles(v, al, b0) - w.cross(s.alpha_vane);
      const Eigen::Vector3d u_cg_beta = VelocityFromAirAngles(v, al, b0) - w.cross(s.beta_vane);
      v = AirAnglesFromVelocity(u_cg_probe).airspeed;
      al = AirAnglesFromVelocity(u_cg_alpha).alpha;
      if (std::isfinite(be)) be = AirAnglesFromVelocity(u_cg_beta).beta;
    }
    c(kAir[0], i) = v - y(kAir[0], i);
    c(kAir[1], i) = al - y(kAir[1], i);
    c(kAir[2], i) = be - y(kAir[2], i);
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(c(kAir[k], i))) c(kAir[k], i) = 0.0;
  }
  return c;
}

std::array<double, 4> CubicLagrangeWeights(double s) {
  return {-(s - 1.0) * (s - 2.0) * (s - 3.0) / 6.0, s * (s - 2.0) * (s - 3.0) / 2.0,
          -s * (s - 1.0) * (s - 3.0) / 2.0, s * (s - 1.0) * (s - 2.0) / 6.0};
}

std::array<double, 4> CubicLagrangeWeightRates(double s) {
  // d/ds of each product of three factors: the sum of the pairwise products.
  auto pair_sum = [s](double a, double b, double c) {
    return (s - b) * (s - c) + (s - a) * (s - c) + (s - a) * (s - b);
  };
  return {-pair_sum(1.0, 2.0, 3.0) / 6.0, pair_sum(0.0, 2.0, 3.0) / 2.0,
          -pair_sum(0.0, 1.0, 3.0) / 2.0, pair_sum(0.0, 1.0, 2.0) / 6.0};
}

AirDataDelayLine::AirDataDelayLine(const AeroSensors& s, double dt, int num_columns, bool always) {
  active_ = always || s.AirDataDelayed();
  dt_ = dt;
  for (int c = 0; c < 3; ++c) {
    const double samples = s.air_data_delay_s[c] / dt;
    AEROID_CHECK(samples >= 0.0);
    if (samples > kMaxSamples)
      throw InputError("air-data delay",
                       "a delay of " + std::to_string(s.air_data_delay_s[c]) + " s is longer than " +
                           std::to_string(kMaxSamples) + " samples",
                       "Check the calibration's tau_V, tau_alpha and tau_beta");
    whole_[c] = static_cast<int>(std::floor(samples));
    frac_[c] = samples - whole_[c];
  }
  values_.setZero();
  for (auto& r : rows_) r.setZero(3, num_columns);
}

}  // namespace aeroid
