// The options the structure and estimate stages share, declared once: how
// the aerodynamic mode models the data (fitted channels and their noise,
// per-maneuver corrections, archive-wide instrument biases, K_e, the
// filter's prediction and sensor model, the calibration's share in the
// bounds). StructureOptions and EstimateOptions derive from it and call
// VisitShared in their VisitFields, so each of these has one config key and
// flag, one default, one help text and one check.
//   struct EstimateOptions : AeroStageOptions { ... VisitShared(v); ... };
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "estimation/aero_problem.h"

namespace aeroid {

struct AeroStageOptions {
  std::vector<std::string> outputs = AeroProblemConfig().outputs;  // fitted channels
  std::vector<std::string> noise_channels;  // channels with a given W_j ...
  std::vector<double> noise_rms;            // ... and their rms noise, SI, > 0
  // Per-maneuver initial-state corrections and output biases: estimated by
  // the estimate stage, eliminated from each candidate model by the
  // structure stage.
  std::vector<std::string> initial_states;
  std::vector<std::string> output_biases;
  std::vector<std::string> clamped_states;  // states taken from the measurements
  // Archive-wide instrument biases (channel names) beside the aerodynamic
  // parameters, for what the calibration left: estimated by the estimate
  // stage, held in every candidate model (as K_e: forced in, never
  // selected) by the structure stage, where the candidates would otherwise
  // take them up (the twin-jet in strong turbulence: the kinematic stage's
  // airspeed bias 7-9 m/s off, and a spurious Cm.de, CY.beta and CL.q).
  std::vector<std::string> instrument_biases;
  bool estimate_engine_scale = true;  // K_e with the increment (free in (0, 1]; in every model)
  // Count the calibration's own uncertainty (its covariance, moved along
  // each direction of its square root) in the coloured bounds and t-ratios;
  // false = the calibration taken as exact. Only with sensor_model
  // "instruments".
  bool calibration_uncertainty = true;
  std::string prediction = "rk4";  // filter prediction: "rk4", "heun" or "euler" (the paper's)
  std::string input_interpolation = "cubic";  // rk4's inputs between samples: cubic or linear
  // Velocity states' time constant in the filter-error cases, s (inf = the
  // case's tau, the paper's uniform schedule; see
  // AeroProblemConfig::velocity_tau_s). 0 = from the calibration's
  // turbulence (VelocityTauFromGusts: the steady-state Kalman gain of its
  // gust estimate against the air data's noise; inf in calm air or without
  // a gust estimate). With the paper's uniform tau the demo's turbulent
  // estimates scattered 2-3 times their bounds (6 seeds: 78 % within 2
  // coloured bounds; 96 % with 0.1 s), while in calm air 0.1 s biased
  // CL(alpha) and CD(alpha) by several bounds (14 seeds: 70 %).
  double velocity_tau_s = 0.0;
  // The flown envelope: each spline input's range holding all but this share
  // of the samples at either end (estimation/exciting_samples.h). A knot
  // beyond it has no data beyond it: the structure stage keeps it with its
  // term (keep_knots_beyond_envelope), the estimate stage marks its value as
  // the spline's extrapolation. [0, 0.5).
  double envelope_tail_share = 0.005;
  // Where the outputs are modelled: "instruments" (the default: air data at
  // their probe and vanes with their delays, accelerations at the
  // accelerometer; the calibration only removes biases and scale factors)
  // or "cg" (the calibration moves the data to the CG and undoes the delays).
  std::string sensor_model = "instruments";
  // Air-data delays (airspeed, alpha, beta) the filter models, s, each in
  // [0, 1); [] = the calibration's tau_V, tau_alpha, tau_beta (0 without one).
  std::vector<double> air_data_delays_s;

  template <typename V>
  void VisitShared(V& v) {
    v("outputs", outputs, "fitted channels", "");
    v("noise_channels", noise_channels, "channels whose noise level is given", "");
    v("noise_rms", noise_rms, "rms noise of noise_channels (W_j), > 0", "SI");
    v("initial_states", initial_states,
      "per-maneuver initial-state corrections (estimated; the structure stage eliminates them)",
      "");
    v("output_biases", output_biases,
      "per-maneuver output biases (estimated; the structure stage eliminates them)", "");
    v("clamped_states", clamped_states, "states replaced by their measurement", "");
    v("instrument_biases", instrument_biases,
      "instrument biases shared by every maneuver, for what the calibration left (channel names; "
      "estimated, and held in every model by the structure stage as K_e)",
      "");
    v("estimate_engine_scale", estimate_engine_scale,
      "K_e with the increment: estimated in (0, 1], held in every model by the structure stage",
      "");
    v("calibration_uncertainty", calibration_uncertainty,
      "count the calibration's covariance in the coloured bounds and t-ratios", "");
    v("prediction", prediction, "filter prediction: euler (the paper's), heun or rk4", "");
    v("input_interpolation", input_interpolation,
      "inputs between samples in the rk4 prediction: cubic (through four samples) or linear "
      "(FVSysID's and SIDPAC's)",
      "");
    v("velocity_tau_s", velocity_tau_s,
      "time constant of the velocity states in the filter-error cases, at most the case's tau, "
      ">= 0 (0 = from the calibration's gust estimate, inf = the case's, the paper's uniform tau)",
      "s");
    v("envelope_tail_share", envelope_tail_share,
      "share of the samples at either end of each spline input outside the flown envelope, "
      "[0, 0.5)",
      "1");
    v("sensor_model", sensor_model,
      "outputs modelled at the instruments (positions, delays) or at the cg: instruments or cg", "");
    v("air_data_delays_s", air_data_delays_s,
      "air-data delays of airspeed, alpha, beta, each in [0, 1), [] = the calibration's", "s");
  }

  // The checks of these fields (the rest: ValidateAeroProblemConfig).
  bool IsValidShared(std::string* error) const {
    auto fail = [&](const std::string& m) {
      if (error) *error = m;
      return false;
    };
    if (outputs.empty()) return fail("outputs: list the fitted channels");
    if (!(velocity_tau_s >= 0.0))
      return fail(
          "velocity_tau_s must be >= 0 (0 = from the calibration's gusts, inf = the case's tau)");
    if (noise_channels.size() != noise_rms.size())
      return fail("noise_channels and noise_rms must have the same length");
    for (double w : noise_rms)
      if (!(w > 0.0) || !std::isfinite(w)) return fail("noise_rms: each must be > 0 and finite");
    if (sensor_model != "instruments" && sensor_model != "cg")
      return fail("sensor_model: '" + sensor_model + "' is not instruments or cg");
    if (!air_data_delays_s.empty() && air_data_delays_s.size() != 3)
      return fail("air_data_delays_s: give three delays (airspeed, alpha, beta) or none");
    if (!(envelope_tail_share >= 0.0 && envelope_tail_share < 0.5))
      return fail("envelope_tail_share must be in [0, 0.5)");
    return true;
  }

  // The problem these fields pose (each stage adds its own fields on top).
  AeroProblemConfig SharedProblemConfig() const {
    AeroProblemConfig c;
    c.outputs = outputs;
    c.initial_states = initial_states;
    c.output_biases = output_biases;
    c.clamped_states = clamped_states;
    c.instrument_biases = instrument_biases;
    c.estimate_engine_scale = estimate_engine_scale;
    c.prediction = prediction;
    c.input_interpolation = input_interpolation;
    c.model_sensors = sensor_model == "instruments";
    c.velocity_tau_s = velocity_tau_s > 0.0 ? velocity_tau_s : INFINITY;
    if (air_data_delays_s.size() == 3)
      for (int k = 0; k < 3; ++k) c.air_data_delay_s[k] = air_data_delays_s[k];
    return c;
  }
};

}  // namespace aeroid
