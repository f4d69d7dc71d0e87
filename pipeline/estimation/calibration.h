// The calibration that the kinematic stage produces (schema
// "aeroid.calibration" v2, layout in schemas/calibration.md) and that later
// stages apply to each maneuver they load:
//   Calibration cal = ReadCalibrationArtifact("out/calibration.h5");
//   Maneuver m = ReadManeuverArtifact("out/m001.h5");
//   ApplyCalibration(cal, &m);  // instrument errors removed, air data and
//                               // accelerations moved to the CG
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/maneuver.h"
#include "estimation/kinematic_model.h"
#include "io/provenance.h"

namespace aeroid {

inline constexpr const char* kCalibrationSchema = "aeroid.calibration";
inline constexpr int kCalibrationSchemaVersion = 2;

// Fit of one maneuver.
struct ManeuverFit {
  std::string id;
  Eigen::VectorXd local;  // kin::kNumLocal: initial state, wind (SI)
  // Innovation rms per output channel (channel unit) before (instrument
  // parameters at their start) and after the fit; NaN where not fitted.
  std::array<double, kKinOutputs> rms_before{}, rms_after{};
  double cost = 0.0;  // 1/2 sum of squared weighted residuals
  int num_residuals = 0;
  bool flagged = false;                                      // inconsistent with the rest
  std::string flag_reason;                                   // why, when flagged
  Eigen::VectorXd time;                                      // s (empty if states were not kept)
  Eigen::Matrix<double, Eigen::Dynamic, kKinStates> states;  // filtered u v w phi theta psi h
};

inline constexpr double kNaNGust = std::numeric_limits<double>::quiet_NaN();

struct Calibration {
  // All kin::kNumGlobal instrument parameters in model order (names and SI
  // units from KinematicGlobalNames / KinematicGlobalUnit).
  Eigen::VectorXd value = Eigen::VectorXd::Zero(kin::kNumGlobal);
  // Cramer-Rao bounds (0 where fixed), as ParameterStatistics defines them:
  // white residuals scaled by the fit's residual variance, and Morelli-Klein
  // coloured residuals (the reported one; NaN when read from a v1 file).
  Eigen::VectorXd crlb_white = Eigen::VectorXd::Zero(kin::kNumGlobal);
  Eigen::VectorXd crlb_colored = Eigen::VectorXd::Zero(kin::kNumGlobal);
  std::vector<int> free = std::vector<int>(kin::kNumGlobal, 0);          // 1 = estimated
  std::vector<int> identifiable = std::vector<int>(kin::kNumGlobal, 1);  // 0 = data cannot tell
  // 1 = known to be biased beyond its bound on these data (MarkKnownBiases):
  // the bound does not hold, and downstream stages do not use the value.
  std::vector<int> biased = std::vector<int>(kin::kNumGlobal, 0);
  // 1 = held at an aerodynamic-mode estimate from a model artifact
  // (KinematicOptions::delays_from_model, the air-data delays a turbulent
  // calibration cannot get): free = 0, and crlb_* hold that estimate's
  // bounds (0 where the model held the delay too). delays_model names the
  // model artifact ("" = none).
  std::vector<int> from_model = std::vector<int>(kin::kNumGlobal, 0);
  std::string delays_model;
  Eigen::MatrixXd correlation = Eigen::MatrixXd::Zero(kin::kNumGlobal, kin::kNumGlobal);
  int rank = 0;  // of the reduced information matrix of the free globals
  std::array<double, kKinOutputs> output_noise{};  // measurement noise rms (channel units)
  std::array<double, kKinInputs> input_noise{};    // input noise rms (channel units)
  std::array<double, kKinOutputs> weights{};       // W_j of the cost
  // Turbulence the filter's gust states estimated: the rms of the body-axis
  // gust velocity u, v, w (m/s) and the scale length used (m); NaN without
  // gust states (or from a file that has none).
  std::array<double, 3> gust_rms{kNaNGust, kNaNGust, kNaNGust};
  double gust_scale_length = kNaNGust;
  std::vector<ManeuverFit> maneuvers;
  std::vector<std::string> failed_ids, failed_reasons;  // maneuvers that could not be used
  std::string summary;                                  // the stage's BriefReport

  double Value(const std::string& name) const;  // aborts on an unknown name
};

// Removes the instrument errors from a maneuver, in place: every input and
// output channel present becomes (reading - b) / (1 + k) (outputs first
// advanced by their delay), rates and angular accelerations likewise; then
// airspeed, alpha and beta are moved from their sensors to the CG and the
// accelerations from the accelerometer to the CG, and those sensors are
// removed from maneuver->sensors (everything is now at the CG). Adds a
// quality entry "calibrated". Applying twice is an InputError.
//
// The aerodynamic mode models the sensors itself (estimation/aero_sensors.h):
// with `how.move_to_cg` false the air data and accelerations stay where they
// were measured and maneuver->sensors keep their positions (plus the
// calibration's offsets); with `how.advance_delays` false the air data keep
// their delay (AirDataDelays gives it to the filter).
struct CalibrationUse {
  bool move_to_cg = true;
  bool advance_delays = true;
};
void ApplyCalibration(const Calibration& calibration, Maneuver* maneuver,
                      const CalibrationUse& how = {});
// Columns c_j (each kin::kNumGlobal long, SI) of a square root of the
// calibration's covariance over its free, identifiable parameters,
// sum_j c_j c_j' = diag(crlb_colored) correlation diag(crlb_colored): the
// directions along which the estimate stage moves the calibration to count
// its uncertainty in the aerodynamic bounds. Directions of a negligible
// variance (below 1e-12 of the largest eigenvalue) are left out; none for
// a calibration without bounds (a v1 file, NaN).
std::vector<Eigen::VectorXd> CalibrationCovarianceFactors(const Calibration& calibration);

// The time constant (s) of the aerodynamic mode's velocity states that the
// calibration's turbulence calls for: the steady-state Kalman gain K of a
// first-order Gauss-Markov gust (rms gust_rms, time constant L / V for u,
// L / (2 V) for v and w) measured through the air data's noise (airspeed; V
// times the alpha or beta noise), as kappa = 1 - K = exp(-dt / tau); the
// smallest over the three axes. +inf without a gust estimate or for
// negligible gusts (calm air: the paper's uniform tau).
double VelocityTauFromGusts(const Calibration& calibration, double airspeed_mps, double dt_s);

// Whether the calibration's gust states saw turbulence: a gust rms above
// kTurbulentGustRms (0.3 m/s; the demo's light turbulence gives 0.7-0.8, calm
// data 0.01-0.1). Its free air-data delays are then biased late: the
// aircraft's response to a gust, in the inputs of the kinematic mode, is
// correlated with the gust the vanes see.
inline constexpr double kTurbulentGustRms = 0.3;  // m/s
bool CalibrationSawTurbulence(const Calibration& calibration);

// Marks the estimates the kinematic mode is known to bias on these data:
// in turbulence (CalibrationSawTurbulence) the free air-data delays tau_V,
// tau_alpha and tau_beta come out late by several bounds (the aircraft's
// response to a gust, in the accelerometers and rates the kinematic mode
// takes as inputs, is correlated with the gust the vanes see; BENCHMARKS.md,
// "Why the kinematic stage takes the air data for late in turbulence").
// Sets calibration->biased; the others 0.
void MarkKnownBiases(Calibration* calibration);

// Whether the calibration's air-data delays can be used as they are: not
// when it saw turbulence and estimated them itself (MarkKnownBiases), yes
// when they were held (given, or from_model: an aerodynamic-mode estimate).
bool AirDataDelaysTrusted(const Calibration& calibration);

// tau_V, tau_alpha, tau_beta, s, as the aerodynamic mode's delay line takes
// them: all 0 when they are not trusted (AirDataDelaysTrusted). A delay
// cannot be negative: an estimate below zero (on undelayed air data it lands
// there half the time, within its bound) means no delay, and is taken as 0.
std::array<double, 3> AirDataDelays(const Calibration& calibration);

void WriteCalibrationArtifact(const std::string& path, const Calibration& calibration,
                              const Provenance& provenance);
Calibration ReadCalibrationArtifact(const std::string& path);

}  // namespace aeroid
