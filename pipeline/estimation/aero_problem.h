// The aerodynamic-mode estimation problem (METHOD.md "Aerodynamic mode",
// "Cost"): a set of maneuvers, an aircraft, its increment model and a filter
// time constant, as a MultiManeuverProblem for SolveMultiManeuver. Globals
// are the increment's free knot values, then K_e when estimated; locals per
// maneuver are initial-state corrections and output biases as configured.
//
//   AeroProblemConfig config;                       // outputs, locals, clamped states
//   std::vector<FilterData> data = MakeArchiveFilterData(maneuvers, aircraft, config, noise);
//   AeroProblem problem(aircraft, model, std::move(data), config);
//   problem.SetTau(0.05);
//   MultiManeuverEstimate estimate = problem.InitialEstimate();
//   SolveMultiManeuver(problem, lm_options, &estimate);
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/maneuver.h"
#include "estimation/multi_maneuver_lm.h"
#include "estimation/simple_filter.h"

namespace aeroid {

struct Calibration;
struct EvaluationMemo;

// A small change of the data an estimate was made from, as a change of the
// calibration applied to them moves it (estimation/calibration.h): each
// measured output y becomes gain * y + offset, the air-data delays and the
// sensor positions shift.
struct DataPerturbation {
  std::array<double, kAeroOutputCount> gain, offset;
  std::array<double, 3> air_data_delay_s{};         // airspeed, alpha, beta, s
  Eigen::Vector3d air_data_position_m = Eigen::Vector3d::Zero();     // all three air-data sensors
  Eigen::Vector3d accelerometer_position_m = Eigen::Vector3d::Zero();
  DataPerturbation() { gain.fill(1.0), offset.fill(0.0); }
};

// The data change when the calibration `cal` (already applied: reading =
// y (1 + k) + b) moves by `delta` (kin::kNumGlobal, SI): y -> (y (1 + k) -
// db) / (1 + k + dk) per channel, the air-data delays by dtau, the sensor
// offsets by their change. The delays of phi, theta, psi and altitude are
// not modelled by the aerodynamic mode and are ignored.
DataPerturbation PerturbationOfCalibration(const Calibration& cal, const Eigen::VectorXd& delta);

struct AeroProblemConfig {
  // Fitted channels (aero_outputs.h names); those a maneuver lacks are skipped.
  std::vector<std::string> outputs = {"airspeed", "alpha", "beta", "p",     "q",   "r",       "ax",
                                      "ay",       "az",    "phi",  "theta", "psi", "altitude"};
  std::vector<std::string> initial_states;  // per-maneuver corrections (state names)
  std::vector<std::string> output_biases;   // per-maneuver biases (channel names)
  // Instrument biases shared by every maneuver (channel names), estimated
  // beside the aerodynamic parameters as the paper freed instrumentation
  // parameters: what the kinematic calibration left (its bounds propagate
  // into the aerodynamic ones only this way).
  std::vector<std::string> instrument_biases;
  // Air-data delays shared by every maneuver ("airspeed", "alpha", "beta"),
  // estimated beside the aerodynamic parameters from the start values
  // air_data_delay_s below. The aerodynamic mode models what the kinematic
  // mode cannot: in turbulence the aircraft's response to a gust (in the
  // accelerometers and rates) is correlated with the gust the vanes see,
  // and a kinematic filter whose gust states ignore that takes the air data
  // for late (demo light turbulence: 0.052 s for a true 0.04 s, 5 bounds).
  std::vector<std::string> instrument_delays;
  // Draws of the measured inputs' noise whose effect on the estimates the
  // bounds count (ParameterStatistics::covariance_input); 0 = inputs exact.
  // The noise level of each input channel is estimated from the data
  // (EstimateNoiseRms, median over maneuvers).
  int input_noise_draws = 0;
  // Perturbations of the data whose effect on the estimates the bounds count
  // (ParameterStatistics::covariance_calibration): the columns of a square
  // root of the kinematic calibration's covariance (CalibrationCovarianceFactors,
  // PerturbationOfCalibration); empty = the calibration taken as exact.
  std::vector<DataPerturbation> calibration_perturbations;
  // State outputs (channel, SI value) every maneuver starts from instead of
  // its first sample's measurement; held, not estimated (FilterData).
  std::vector<std::pair<std::string, double>> initial_outputs;
  std::vector<std::string> clamped_states;  // states replaced by their measurement
  bool estimate_engine_scale = true;        // K_e free in (0, 1]
  std::string prediction = "rk4";         // filter prediction: "rk4", "heun" or "euler" (the paper's)
  // RK4's inputs between samples: "cubic" (through four samples) or "linear"
  // (FVSysID's and SIDPAC's); FilterSettings::cubic_inputs.
  std::string input_interpolation = "cubic";
  // Time constant of the velocity states u, v, w, s, > 0: they take
  // min(case tau, velocity_tau_s), so that in turbulence the filter follows
  // the air-relative velocity the air data measure (the gusts) while the
  // rates and attitude follow the case's tau. +inf = every state the case's
  // tau (the paper's uniform schedule). An output-error case (tau = +inf)
  // feeds back nothing, whatever this says.
  double velocity_tau_s = std::numeric_limits<double>::infinity();
  // Outputs modelled at the instruments (the maneuver's sensor positions,
  // the delays below) rather than at the CG.
  bool model_sensors = true;
  // Delays of airspeed, alpha and beta, s, >= 0 (the calibration's tau_V,
  // tau_alpha, tau_beta): the filter models them (aero_sensors.h).
  std::array<double, 3> air_data_delay_s{};
};

// Checks the names of a config; throws InputError naming `where`.
void ValidateAeroProblemConfig(const AeroProblemConfig& config, const std::string& where);

// W_j per channel: `given` where it names the channel, else the noise level
// estimated from the data (median over maneuvers), else DefaultNoiseRms.
// `sources`, if given, receives per channel "given", "data" or "default".
std::map<std::string, double> ChannelWeights(const std::vector<Maneuver>& maneuvers,
                                             const AeroProblemConfig& config,
                                             const std::map<std::string, double>& given,
                                             std::map<std::string, std::string>* sources = nullptr);

// One maneuver arranged for the filter: the aircraft's inputs from the
// channels of the same name (an absent one keeps the aircraft's default),
// the measured outputs, the weights, and the sensors (the maneuver's sensor
// positions, the config's air-data delays) at which the outputs are modelled. Throws InputError if the maneuver
// is not on a uniform grid or has none of the fitted outputs, or has neither
// airspeed nor alpha (the filter cannot start).
FilterData MakeFilterData(const Maneuver& maneuver, const Aircraft& aircraft,
                          const AeroProblemConfig& config,
                          const std::map<std::string, double>& weights);

class AeroProblem final : public MultiManeuverProblem {
 public:
  // Takes the model's current values and free mask as start and free set.
  AeroProblem(Aircraft aircraft, IncrementModel model, std::vector<FilterData> data,
              const AeroProblemConfig& config);
  AeroProblem(const AeroProblem&) = delete;
  AeroProblem& operator=(const AeroProblem&) = delete;
  ~AeroProblem() override;

  int num_global() const override { return columns_.num_global(); }
  int num_maneuvers() const override { return static_cast<int>(data_.size()); }
  int num_local(int) const override { return columns_.num_local(); }
  // Each maneuver's last evaluation is kept (evaluation_memo.h): asked again
  // at the same values and tau (with Jacobians only if those were kept), it
  // is answered from there, weighted by the weights of now. Jacobians are
  // kept when the archive's whole Jacobian takes at most kMemoJacobianBytes
  // (KeepsJacobians); residuals always.
  bool Evaluate(int k, const Eigen::VectorXd& global, const Eigen::VectorXd& local,
                bool want_jacobians, ManeuverResiduals* out) const override;
  int num_input_noise_draws() const override { return input_noise_draws_; }
  // Residuals with white noise of input_noise_rms() added to the inputs,
  // seeded by (k, draw).
  bool EvaluateWithInputNoise(int k, int draw, const Eigen::VectorXd& global,
                              const Eigen::VectorXd& local,
                              ManeuverResiduals* out) const override;
  // Input noise of input_noise_rms() and output noise of output_noise_rms()
  // added (the noise bias, noise_bias.h); a draw of its own seeds.
  bool has_added_noise() const override { return true; }
  bool EvaluateWithAddedNoise(int k, int draw, double sign, bool want_jacobians,
                              const Eigen::VectorXd& global, const Eigen::VectorXd& local,
                              ManeuverResiduals* out) const override;
  int num_data_perturbations() const override {
    return static_cast<int>(calibration_perturbations_.size());
  }
  // Residuals on maneuver k's data moved by `sign` times perturbation j.
  bool EvaluateWithDataPerturbation(int k, int j, double sign, const Eigen::VectorXd& global,
                                    const Eigen::VectorXd& local,
                                    ManeuverResiduals* out) const override;
  // Noise rms per aircraft input (SI), estimated from the data; 0 for an
  // input no channel gives.
  const std::vector<double>& input_noise_rms() const { return input_noise_rms_; }
  // Noise rms per measured channel (AeroOutput order, SI), estimated from the
  // data (EstimateNoiseRms, median over maneuvers); 0 where none is measured.
  const std::vector<double>& output_noise_rms() const { return output_noise_rms_; }

  // The case's tau (s, > 0, +inf = output error) for every state, the
  // velocity states at most the config's velocity_tau_s (not in output
  // error: there every state is +inf).
  void SetTau(double tau_s);
  // W_j per fitted channel (SI, > 0), the same for every maneuver; Weights()
  // reads them back (the first maneuver fitting a channel gives its value).
  // Channels no maneuver fits are ignored.
  void SetWeights(const std::map<std::string, double>& rms);
  std::map<std::string, double> Weights() const;
  const FilterSettings& settings() const { return settings_; }
  // Whether the memo keeps the maneuvers' Jacobians (see Evaluate).
  static constexpr double kMemoJacobianBytes = 128.0 * 1024 * 1024;
  bool KeepsJacobians() const { return keeps_jacobians_; }
  // Filter runs so far (with or without Jacobians; every thread's), for the
  // tests and benchmarks that count what the memo saved.
  int64_t num_filter_runs() const { return filter_runs_.load(std::memory_order_relaxed); }

  // Start: the model's values, K_e of the aircraft, zero instrument biases
  // and locals, K_e bounded to [1e-3, 1].
  MultiManeuverEstimate InitialEstimate() const;
  // Every increment parameter value for a global vector.
  std::vector<double> IncrementValues(const Eigen::VectorXd& global) const;
  double EngineScale(const Eigen::VectorXd& global) const;
  // The instrument biases' values within a global vector.
  std::span<const double> GlobalBiases(const Eigen::VectorXd& global) const;
  std::vector<std::string> GlobalNames() const;
  std::vector<std::string> LocalNames() const;

  // Also the trace (outputs and states) of maneuver k.
  bool Simulate(int k, const MultiManeuverEstimate& estimate, ManeuverResiduals* out,
                FilterTrace* trace) const;

  const Aircraft& aircraft() const { return aircraft_; }
  const IncrementModel& model() const { return model_; }
  const FilterData& data(int k) const { return data_[k]; }
  const FilterColumns& columns() const { return columns_; }

 private:
  // The filter on `d` (data_[k] or a perturbed copy) at (global, local),
  // unweighted (FilterSettings::unit_weights).
  bool RunFilter(const FilterData& d, const Eigen::VectorXd& global, const Eigen::VectorXd& local,
                 bool want_jacobians, ManeuverResiduals* out, FilterTrace* trace) const;

  Aircraft aircraft_;
  IncrementModel model_;
  std::vector<FilterData> data_;
  FilterColumns columns_;
  FilterSettings settings_;
  double velocity_tau_s_ = std::numeric_limits<double>::infinity();
  std::array<double, 3> air_data_delay_start_s_{};  // start values of estimated delays
  int input_noise_draws_ = 0;
  std::vector<double> input_noise_rms_;
  std::vector<double> output_noise_rms_;
  std::vector<DataPerturbation> calibration_perturbations_;
  bool keeps_jacobians_ = false;
  std::vector<std::unique_ptr<EvaluationMemo>> memo_;  // per maneuver
  mutable std::atomic<int64_t> filter_runs_{0};
};

// Fit per channel over all maneuvers at an estimate: rms of yhat - y (SI) and
// that channel's share of the cost.
struct ChannelFit {
  std::string channel;
  double rms = 0.0;   // SI
  double cost = 0.0;  // 1/2 sum of weighted squares
  int samples = 0;
};
struct ArchiveFit {
  std::vector<ChannelFit> channels;
  double cost = 0.0;
  int diverged = 0;  // maneuvers whose simulation diverged (not counted)
};
ArchiveFit ComputeArchiveFit(const AeroProblem& problem, const MultiManeuverEstimate& estimate,
                             int num_threads);

}  // namespace aeroid
