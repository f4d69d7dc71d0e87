// Where the aerodynamic mode's instruments sit and how late they answer: the
// measurement model that lets the simple filter compare its outputs with the
// raw air data and accelerations, not with data moved to the centre of
// gravity (METHOD.md "Aerodynamic mode"; the paper fits what the instruments
// read).
//   - Air data (airspeed, alpha, beta) are seen at their probe or vane: the
//     air-relative velocity there is v_air + omega x r (model/sensor_model.h).
//   - Air data lag the aircraft by a delay tau (s): y(t_i) = h(x(t_i - tau)),
//     the filter interpolating its own output history (AirDataDelayLine).
//   - The accelerometer reads f + omegadot x r + omega x (omega x r), with
//     omegadot from the equations of motion (the simple filter adds it).
//
//   AeroSensors s = SensorsOfManeuver(maneuver);   // positions from ingest/calibration
//   AirDataAtSensors(x, wind_ned, s, &h);          // rows 0-2 of h now at the sensors
//
// The state computed from the measurements (x_meas, aero_outputs.h) needs
// air data at the CG and in time: MeasurementToCgCorrection gives the
// additive correction, computed once per maneuver from the measured rates.
#pragma once

#include <array>

#include <Eigen/Core>

#include "core/maneuver.h"
#include "estimation/aero_outputs.h"

namespace aeroid {

struct AeroSensors {
  // Body axes from the CG, m.
  Eigen::Vector3d airspeed_probe = Eigen::Vector3d::Zero();
  Eigen::Vector3d alpha_vane = Eigen::Vector3d::Zero();
  Eigen::Vector3d beta_vane = Eigen::Vector3d::Zero();
  Eigen::Vector3d accelerometer = Eigen::Vector3d::Zero();
  // Delays of airspeed, alpha and beta, s, >= 0.
  std::array<double, 3> air_data_delay_s{};
  bool AirDataAtCg() const {
    return airspeed_probe.isZero() && alpha_vane.isZero() && beta_vane.isZero();
  }
  bool AirDataDelayed() const {
    return air_data_delay_s[0] > 0 || air_data_delay_s[1] > 0 || air_data_delay_s[2] > 0;
  }
};

// Positions from the maneuver's sensors ("airspeed_probe", "alpha_vane",
// "beta_vane", "accelerometer"; absent = at the CG), delays 0.
AeroSensors SensorsOfManeuver(const Maneuver& maneuver);

// Replaces rows 0-2 (airspeed, alpha, beta) of h = EvaluateStateOutputs(x,
// wind_ned), value and state Jacobian, by the air data at the sensors.
void AirDataAtSensors(const StateVector& x, const Eigen::Vector3d& wind_ned, const AeroSensors& s,
                      StateOutputs* h);

// Specific force at the accelerometer from the CG value, the body rates and
// angular accelerations; `d_omega` (3 x 3, row-major use) receives
// d f_sensor / d omega and `d_omega_dot` d f_sensor / d omegadot.
Eigen::Vector3d AccelerometerReading(const Eigen::Vector3d& f_cg, const Eigen::Vector3d& omega,
                                     const Eigen::Vector3d& omega_dot, const Eigen::Vector3d& r,
                                     Eigen::Matrix3d* d_omega, Eigen::Matrix3d* d_omega_dot);

// The additive correction c (kStateOutputCount x N; zero rows except air
// data) such that measured + c is the air data at the CG and at the sample's
// own time: the delay undone by Catmull-Rom interpolation, the probe and vane
// positions by the measured rates. Used only for x_meas (the filter's update
// target and start), so an error in it is not an error in the residuals.
Eigen::Matrix<double, kStateOutputCount, Eigen::Dynamic> MeasurementToCgCorrection(
    const Eigen::Matrix<double, kAeroOutputCount, Eigen::Dynamic>& measured, double dt,
    const AeroSensors& s);

// The filter's own history of predicted air data (value and Jacobian rows),
// read back at t_i - tau by cubic (four-sample Lagrange) interpolation;
// linear while the history is shorter than four samples. Linear
// interpolation alone shrinks an oscillation between samples: at 20 Hz a
// 1 Hz alpha oscillation read 0.04 s late comes out 0.7 % too large, an
// apparent vane scale factor that biased CL(alpha) by 3-6 bounds. The cubic
// error there is below 0.02 %.
class AirDataDelayLine {
 public:
  static constexpr int kMaxSamples = 16;  // longest delay, in samples
  static constexpr int kSlots = kMaxSamples + 4;  // history kept
  // `always`: active even when every delay is zero (a delay being estimated).
  AirDataDelayLine(const AeroSensors& s, double dt, int num_columns, bool always = false);
  bool active() const { return active_; }
  // Records sample i's predicted air data (rows 0-2 of `value` and `rows`).
  template <typename Rows>
  void Push(const Eigen::Matrix<double, kStateOutputCount, 1>& value, const Rows& rows);
  // Overwrites rows 0-2 with the delayed ones; `rate`, if given, receives
  // d value / d tau per channel (1/s times the value's unit), the derivative
  // of the interpolation w.r.t. the delay at fixed history.
  template <typename Rows>
  void Read(Eigen::Matrix<double, kStateOutputCount, 1>* value, Rows* rows,
            std::array<double, 3>* rate = nullptr) const;

 private:
  bool active_ = false;
  std::array<int, 3> whole_{};     // whole samples of each delay
  std::array<double, 3> frac_{};   // and the fraction of the next
  double dt_ = 1.0;
  int count_ = 0;                  // samples pushed
  Eigen::Matrix<double, 3, kSlots> values_;
  std::array<Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>, kSlots> rows_;
};

// Weights of the four samples newest, newest - 1, ... at `s` samples before
// the newest (cubic Lagrange on equally spaced nodes), s in [0, 3].
std::array<double, 4> CubicLagrangeWeights(double s);
// Their derivatives w.r.t. s.
std::array<double, 4> CubicLagrangeWeightRates(double s);

template <typename Rows>
void AirDataDelayLine::Push(const Eigen::Matrix<double, kStateOutputCount, 1>& value,
                            const Rows& rows) {
  const int slot = count_ % kSlots;
  values_.col(slot) = value.head<3>();
  rows_[slot] = rows.topRows(3);
  ++count_;
}

template <typename Rows>
void AirDataDelayLine::Read(Eigen::Matrix<double, kStateOutputCount, 1>* value, Rows* rows,
                            std::array<double, 3>* rate) const {
  const int newest = count_ - 1;
  for (int c = 0; c < 3; ++c) {
    // Four nodes j0 .. j0 - 3 around the delayed time, one newer than it
    // where the history has one.
    const int j0 = newest - std::max(0, whole_[c] - 1);
    if (j0 - 3 >= 0) {
      const std::array<double, 4> w =
          CubicLagrangeWeights(whole_[c] + frac_[c] - (newest - j0));
      double v = 0.0;
      for (int n = 0; n < 4; ++n) v += w[n] * values_(c, (j0 - n) % kSlots);
      (*value)[c] = v;
      if (rate) {
        const std::array<double, 4> dw =
            CubicLagrangeWeightRates(whole_[c] + frac_[c] - (newest - j0));
        double dv = 0.0;
        for (int n = 0; n < 4; ++n) dv += dw[n] * values_(c, (j0 - n) % kSlots);
        (*rate)[c] = dv / dt_;
      }
      if (rows->cols() > 0) {
        rows->row(c) = w[0] * rows_[j0 % kSlots].row(c);
        for (int n = 1; n < 4; ++n) rows->row(c) += w[n] * rows_[(j0 - n) % kSlots].row(c);
      }
      continue;
    }
    const int a = std::max(newest - whole_[c], 0), b = std::max(newest - whole_[c] - 1, 0);
    const int sa = a % kSlots, sb = b % kSlots;
    const double f = frac_[c];
    (*value)[c] = (1.0 - f) * values_(c, sa) + f * values_(c, sb);
    if (rate) (*rate)[c] = a > b ? (values_(c, sb) - values_(c, sa)) / dt_ : 0.0;
    if (rows->cols() > 0) rows->row(c) = (1.0 - f) * rows_[sa].row(c) + f * rows_[sb].row(c);
  }
}

}  // namespace aeroid
