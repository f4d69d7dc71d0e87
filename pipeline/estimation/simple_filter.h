// The simple filter of the aerodynamic mode (paper Eq. 7-9, METHOD.md "The
// simple filter"), with exact sensitivities. Per sample i:
//   predict   x_pred(i) = x_upd(i-1) + dt f(x_upd(i-1), u(i-1))     (Euler step, Heun or RK4)
//   outputs   yhat(i) = h(x_pred(i)) + bias    (air data at their sensors and delayed,
//                                              rates, attitude, altitude)
//   update    x_upd(i) = kappa x_pred(i) + (1 - kappa) x_meas(i),   kappa = exp(-dt / tau)
//   accel     yhat_a(i) = specific force (at the accelerometer), pdot qdot rdot at
//             (x_upd(i), u(i)) + bias
// per state element; x_meas = h^-1(y - bias) (aero_outputs.h) and the first
// sample starts from x_meas(0) plus the maneuver's initial-state corrections.
// tau = +inf gives kappa = 1 (pure output error); states not measured at a
// sample keep kappa = 1; clamped states take their measurement (kappa = 0).
// The accelerations come from the same derivative evaluation that makes the
// next prediction, so the filter costs one Jacobian of the equations of
// motion per sample.
//
// The sensitivities dx/dtheta travel along exactly: the Euler step's
// Jacobian (I + dt df/dx), the increment's parameter gradient, the K_e
// column, and the same convex update; so the Jacobian is exact for the
// filter as implemented (tested against central differences).
//
//   FilterColumns cols;  cols.increment_parameters = model.FreeParameters();
//   ManeuverResiduals r;
//   bool ok = RunSimpleFilter(aircraft, model, data, settings, cols, values, true, &r);
#pragma once

#include <array>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimation/aero_outputs.h"
#include "estimation/aero_sensors.h"
#include "estimation/multi_maneuver_lm.h"
#include "model/aircraft.h"
#include "model/increment_model.h"

namespace aeroid {

// One maneuver arranged for the filter.
struct FilterData {
  std::string id;
  double dt = 0.0;                                                   // s, > 0
  Eigen::MatrixXd inputs;                                            // num_inputs x N, SI
  Eigen::Matrix<double, kAeroOutputCount, Eigen::Dynamic> measured;  // NaN where absent
  std::vector<AeroOutput> fitted;  // fitted outputs, residual order within a sample
  std::vector<double> weight;      // W_j per fitted output, SI, > 0
  // Values of the states no channel measures (north, east; down when there is
  // no altitude channel; psi when there is no heading).
  StateVector default_state = StateVector::Zero();
  // Where the air-data sensors and the accelerometer sit and the air-data
  // delays: the outputs are modelled there (aero_sensors.h).
  AeroSensors sensors;
  // Additive correction of the measured state outputs to the CG and to the
  // sample's time, for x_meas only (MeasurementToCgCorrection); empty = none.
  Eigen::Matrix<double, kStateOutputCount, Eigen::Dynamic> to_cg;
  // d to_cg / d tau, one per FilterColumns::global_air_data_delays column
  // (the Jacobian of x_meas w.r.t. an estimated delay); empty without them.
  std::vector<Eigen::Matrix<double, kStateOutputCount, Eigen::Dynamic>> to_cg_delay_rate;
  // State outputs (aero_outputs.h order, SI) that replace the first sample's
  // measurements when the filter starts (x(0) = h^-1 of them); NaN = use the
  // first sample. Held, not estimated: the textbook cases' fixed x0.
  Eigen::Matrix<double, kStateOutputCount, 1> initial_outputs =
      Eigen::Matrix<double, kStateOutputCount, 1>::Constant(
          std::numeric_limits<double>::quiet_NaN());
  int num_samples() const { return static_cast<int>(inputs.cols()); }
};

// How a sample's state is predicted from the previous one: the paper's Euler
// step (one Jacobian of the equations of motion per sample) or Heun's
// second-order step (two), which removes most of the artificial growth
// Euler adds to oscillatory modes (at 20 Hz it biases damping derivatives
// such as Cm_q noticeably in output error).
// RK4 (four, inputs linear between samples) is the closest to a
// continuous-time aircraft; its bias at 20 Hz is the smallest of the three.
enum class FilterPrediction { kEuler, kHeun, kRk4 };

struct FilterSettings {
  FilterPrediction prediction = FilterPrediction::kEuler;
  // RK4's inputs at the half step: the cubic through samples i-1 .. i+2
  // (true) or the mean of i and i+1 (false, as FVSysID's and SIDPAC's RK4).
  // The mean integrates an input of frequency w over the step to
  // 1 - (w dt)^2 / 12 of its amplitude (the trapezoid), which the control
  // derivatives take up; the cubic to 1 - O((w dt)^4). The first and last
  // steps take the mean.
  bool cubic_inputs = true;
  // Time constant per state element, s, > 0; +inf = no update (output error).
  std::array<double, kStateSize> tau;
  // States replaced by their measurement at every sample (kappa = 0), e.g.
  // lateral states of a longitudinal-only model.
  std::array<bool, kStateSize> clamped{};
  // Residuals and Jacobian rows in SI, not divided by the weights W_j (the
  // caller weights them: AeroProblem keeps the unweighted ones for reuse,
  // evaluation_memo.h). Weighting them afterwards by r * (1 / W) gives the
  // same bits as the filter's own weighting.
  bool unit_weights = false;
  FilterSettings() { tau.fill(std::numeric_limits<double>::infinity()); }
  static FilterSettings Uniform(double tau_s) {
    FilterSettings s;
    s.tau.fill(tau_s);
    return s;
  }
};

// The parameters with Jacobian columns: global block first
// (increment parameters, then K_e, then instrument biases shared by every
// maneuver, then air-data delays), local block after (initial-state
// corrections, then output biases of the maneuver). A bias b of output o,
// global or local, enters as yhat_o + b and, for state outputs, x_meas =
// h^-1(y - b). A delay column's value is data.sensors.air_data_delay_s of
// its channel (the caller sets it): yhat = h(x(t - tau)) read from the
// filter's history, x_meas advanced by tau (data.to_cg, its derivative
// data.to_cg_delay_rate).
// A delay column of all three air-data channels: one latency of the air-data
// system (FilterColumns::global_air_data_delays).
inline constexpr int kTiedAirDataDelay = 3;
inline bool DelayColumnCovers(int column_channel, int channel) {
  return column_channel == channel || column_channel == kTiedAirDataDelay;
}

struct FilterColumns {
  std::vector<int> increment_parameters;  // indices into the model's parameters
  bool engine_scale = false;
  std::vector<AeroOutput> global_output_biases;  // per global column, after K_e
  // Air-data delays estimated (0 airspeed, 1 alpha, 2 beta, or
  // kTiedAirDataDelay: one delay of all three), per global column after the
  // biases.
  std::vector<int> global_air_data_delays;
  std::vector<int> initial_states;        // StateIndex per column
  std::vector<AeroOutput> output_biases;  // per column
  int first_global_bias() const {
    return static_cast<int>(increment_parameters.size()) + (engine_scale ? 1 : 0);
  }
  int first_global_delay() const {
    return first_global_bias() + static_cast<int>(global_output_biases.size());
  }
  int num_global() const {
    return first_global_delay() + static_cast<int>(global_air_data_delays.size());
  }
  int num_local() const { return static_cast<int>(initial_states.size() + output_biases.size()); }
};

struct FilterValues {
  std::span<const double> increment;  // every model parameter (parameter_count values)
  double engine_scale = 1.0;          // K_e
  Eigen::VectorXd local;              // FilterColumns local layout (empty = all 0)
  std::span<const double> global_bias;  // per global_output_biases column (empty = all 0)
};

// Optional time histories: predicted outputs (before the update; the
// accelerations after it) and updated states.
struct FilterTrace {
  Eigen::MatrixXd outputs;  // kAeroOutputCount x N, SI
  Eigen::MatrixXd states;   // kStateSize x N, updated
};

// Weighted residuals (yhat - y) / W, sample-major (sample i, then `fitted`
// order); a missing measurement gives a zero residual and Jacobian row.
// Returns false if the simulation diverges (non-finite state, airspeed below
// 1 m/s, |theta| near 90 deg); `out` is then unspecified.
bool RunSimpleFilter(const Aircraft& aircraft, const IncrementModel& model, const FilterData& data,
                     const FilterSettings& settings, const FilterColumns& columns,
                     const FilterValues& values, bool want_jacobians, ManeuverResiduals* out,
                     FilterTrace* trace = nullptr);

}  // namespace aeroid
