// Arranging maneuvers for the filter and the MultiManeuverProblem around it.
#include "estimation/aero_problem.h"


#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/error.h"
#include "core/parallel.h"
#include "estimation/calibration.h"
#include "estimation/evaluation_memo.h"
#include "estimation/increment_binding.h"
#include "estimation/noise_level.h"

namespace aeroid {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

AeroOutput OutputOrThrow(const std::string& name, const std::string& where) {
  const auto o = FindAeroOutput(name);
  if (!o) {
    throw InputError(
        where, "'" + name + "' is not an output of the aerodynamic mode",
        "Use airspeed, alpha, beta, p, q, r, ax, ay, az, pdot, qdot, rdot, phi, theta, psi or "
        "altitude");
  }
  return *o;
}

int StateOrThrow(const std::string& name, const std::string& where) {
  const auto s = FindStateIndex(name);
  if (!s) {
    throw InputError(where, "'" + name + "' is not a state",
                     "Use u, v, w, p, q, r, phi, theta, psi, north, east or down");
  }
  return *s;
}

// 0, 1, 2 for the delayed air-data channels airspeed, alpha, beta,
// kTiedAirDataDelay for "air_data" (one delay of all three); else -1.
int AirDataDelayChannel(const std::string& name) {
  if (name == "airspeed") return 0;
  if (name == "alpha") return 1;
  if (name == "beta") return 2;
  if (name == "air_data") return kTiedAirDataDelay;
  return -1;
}

// The name of a delay column's estimate: "delay.alpha", "delay.air_data".
std::string DelayEstimateName(int column_channel) {
  return column_channel == kTiedAirDataDelay
             ? std::string("delay.air_data")
             : "delay." + std::string(AeroOutputChannel(static_cast<AeroOutput>(column_channel)));
}

// The residual layout for the statistics: `fitted` channels per sample, and
// which rows are real measurements (the filter gives zero rows for the rest).
void MarkMeasured(const FilterData& d, ManeuverResiduals* out) {
  const int nout = static_cast<int>(d.fitted.size());
  out->channels_per_sample = nout;
  out->measured.assign(static_cast<size_t>(d.num_samples()) * nout, true);
  for (int i = 0; i < d.num_samples(); ++i)
    for (int j = 0; j < nout; ++j)
      if (!std::isfinite(d.measured(static_cast<int>(d.fitted[j]), i)))
        out->measured[static_cast<size_t>(i) * nout + j] = false;
}

}  // namespace

void ValidateAeroProblemConfig(const AeroProblemConfig& config, const std::string& where) {
  if (config.outputs.empty()) throw InputError(where, "no outputs to fit", "List outputs");
  for (const auto& o : config.outputs) OutputOrThrow(o, where + ": outputs");
  for (const auto& o : config.output_biases) OutputOrThrow(o, where + ": output_biases");
  for (const auto& o : config.instrument_biases) OutputOrThrow(o, where + ": instrument_biases");
  for (const auto& o : config.instrument_delays)
    if (AirDataDelayChannel(o) < 0)
      throw InputError(where + ": instrument_delays", "'" + o + "' has no modelled delay",
                       "Give airspeed, alpha or beta, or air_data alone (one delay of all three)");
  if (config.instrument_delays.size() > 1 &&
      std::find(config.instrument_delays.begin(), config.instrument_delays.end(), "air_data") !=
          config.instrument_delays.end())
    throw InputError(where + ": instrument_delays",
                     "air_data is one delay of airspeed, alpha and beta together",
                     "Give air_data alone, or the channels' delays one by one");
  for (const auto& s : config.initial_states) StateOrThrow(s, where + ": initial_states");
  for (const auto& s : config.clamped_states) StateOrThrow(s, where + ": clamped_states");
  if (!(config.velocity_tau_s > 0.0))
    throw InputError(where + ": velocity_tau_s", "must be > 0 (inf = the case's tau)",
                     "Give a time constant in seconds");
  for (double tau : config.air_data_delay_s)
    if (!(tau >= 0.0 && tau < 1.0))
      throw InputError(where + ": air_data_delay_s",
                       "an air-data delay of " + std::to_string(tau) + " s is outside [0, 1) s",
                       "Check the calibration's tau_V, tau_alpha and tau_beta");
  for (const auto& [name, value] : config.initial_outputs) {
    const AeroOutput o = OutputOrThrow(name, where + ": initial outputs");
    if (!IsStateOutput(o))
      throw InputError(where + ": initial outputs", "'" + name + "' is not a state output",
                       "Give air data, rates, attitude or altitude (airspeed, alpha, beta, p, q, "
                       "r, phi, theta, psi, altitude)");
    if (!std::isfinite(value))
      throw InputError(where + ": initial outputs", "the value of '" + name + "' is not finite",
                       "Give a finite SI value");
  }
  if (config.prediction != "euler" && config.prediction != "heun" && config.prediction != "rk4")
    throw InputError(where + ": prediction", "'" + config.prediction + "' is not a prediction",
                     "Use \"euler\" (the paper's), \"heun\" or \"rk4\"");
  if (config.input_interpolation != "cubic" && config.input_interpolation != "linear")
    throw InputError(where + ": input_interpolation",
                     "'" + config.input_interpolation + "' is not an input interpolation",
                     "Use \"cubic\" (through four samples) or \"linear\" (FVSysID's, SIDPAC's)");
}

std::map<std::string, double> ChannelWeights(const std::vector<Maneuver>& maneuvers,
                                             const AeroProblemConfig& config,
                                             const std::map<std::string, double>& given,
                                             std::map<std::string, std::string>* sources) {
  std::map<std::string, double> w;
  auto source = [&](const std::string& name, const char* s) {
    if (sources) (*sources)[name] = s;
  };
  for (const std::string& name : config.outputs) {
    const AeroOutput o = OutputOrThrow(name, "weights");
    if (auto it = given.find(name); it != given.end()) {
      if (!(it->second > 0.0) || !std::isfinite(it->second))
        throw InputError("weights: " + name, "noise level must be positive and finite",
                         "Give the channel's rms noise in SI units");
      w[name] = it->second;
      source(name, "given");
      continue;
    }
    std::vector<double> levels;
    for (const Maneuver& m : maneuvers)
      if (m.has(name)) levels.push_back(EstimateNoiseRms(m.at(name)));
    double level = 0.0;
    if (!levels.empty()) {
      std::nth_element(levels.begin(), levels.begin() + levels.size() / 2, levels.end());
      level = levels[levels.size() / 2];
    }
    // Noise-free (synthetic, quantised) data: fall back to a typical level.
    const double fallback = DefaultNoiseRms(o);
    w[name] = level > 0.01 * fallback ? level : fallback;
    source(name, level > 0.01 * fallback ? "data" : "default");
  }
  return w;
}

FilterData MakeFilterData(const Maneuver& maneuver, const Aircraft& aircraft,
                          const AeroProblemConfig& config,
                          const std::map<std::string, double>& weights) {
  const std::string where = "maneuver " + maneuver.info.id;
  const int n = maneuver.num_samples();
  if (n < 2) throw InputError(where, "fewer than two samples", "Give a longer maneuver");
  FilterData d;
  d.id = maneuver.info.id;
  d.dt = (maneuver.time[n - 1] - maneuver.time[0]) / (n - 1);
  for (int i = 1; i < n; ++i) {
    if (std::abs(maneuver.time[i] - maneuver.time[i - 1] - d.dt) > 1e-6 * std::max(1.0, d.dt)) {
      throw InputError(where + ", time",
                       "the time grid is not uniform at sample " + std::to_string(i),
                       "Resample the maneuver at ingest");
    }
  }
  d.inputs.resize(aircraft.num_inputs(), n);
  for (int j = 0; j < aircraft.num_inputs(); ++j) {
    const std::string& name = aircraft.inputs[j];
    if (maneuver.has(name)) {
      const Eigen::VectorXd& v = maneuver.at(name);
      if (!v.allFinite())
        throw InputError(where + ", channel " + name, "input channel has NaN samples",
                         "Repair or drop the maneuver; inputs must be complete");
      d.inputs.row(j) = v.transpose();
    } else {
      d.inputs.row(j).setConstant(aircraft.default_inputs[j]);
    }
  }
  d.measured.setConstant(kAeroOutputCount, n, kNaN);
  for (int o = 0; o < kAeroOutputCount; ++o) {
    const std::string name(AeroOutputChannel(static_cast<AeroOutput>(o)));
    if (maneuver.has(name)) d.measured.row(o) = maneuver.at(name).transpose();
  }
  for (const std::string& name : config.outputs) {
    if (!maneuver.has(name)) continue;
    d.fitted.push_back(OutputOrThrow(name, where));
    const auto it = weights.find(name);
    AEROID_CHECK_MSG(it != weights.end(), "no weight for " + name);
    d.weight.push_back(it->second);
  }
  if (d.fitted.empty())
    throw InputError(where, "has none of the fitted outputs", "Check the channel map");
  for (const auto& [name, value] : config.initial_outputs)
    d.initial_outputs[static_cast<int>(OutputOrThrow(name, where))] = value;
  if (!maneuver.has("airspeed") || !maneuver.has("alpha"))
    throw InputError(where, "needs airspeed and alpha to start the filter",
                     "Map the air-data channels at ingest");
  if (config.model_sensors) {
    d.sensors = SensorsOfManeuver(maneuver);
    d.sensors.air_data_delay_s = config.air_data_delay_s;
  }
  if (!d.sensors.AirDataAtCg() || d.sensors.AirDataDelayed())
    d.to_cg = MeasurementToCgCorrection(d.measured, d.dt, d.sensors);
  if (!maneuver.has("altitude")) {
    if (!maneuver.info.altitude)
      throw InputError(where, "has no altitude channel and no nominal altitude",
                       "Map an altitude channel or give the maneuver's altitude at ingest");
    d.default_state[kStateDown] = -*maneuver.info.altitude;
  }
  return d;
}

AeroProblem::AeroProblem(Aircraft aircraft, IncrementModel model, std::vector<FilterData> data,
                         const AeroProblemConfig& config)
    : aircraft_(std::move(aircraft)), model_(std::move(model)), data_(std::move(data)) {
  ValidateAeroProblemConfig(config, "aerodynamic problem");
  columns_.increment_parameters = model_.FreeParameters();
  columns_.engine_scale = config.estimate_engine_scale;
  for (const auto& s : config.initial_states) columns_.initial_states.push_back(*FindStateIndex(s));
  for (const auto& o : config.output_biases) columns_.output_biases.push_back(*FindAeroOutput(o));
  for (const auto& o : config.instrument_biases)
    columns_.global_output_biases.push_back(*FindAeroOutput(o));
  for (const auto& o : config.instrument_delays)
    columns_.global_air_data_delays.push_back(AirDataDelayChannel(o));
  air_data_delay_start_s_ = config.air_data_delay_s;
  for (const auto& s : config.clamped_states) settings_.clamped[*FindStateIndex(s)] = true;
  velocity_tau_s_ = config.velocity_tau_s;
  input_noise_draws_ = std::max(0, config.input_noise_draws);
  calibration_perturbations_ = config.calibration_perturbations;
  // Each input's noise: the median over maneuvers of its data's level.
  input_noise_rms_.assign(aircraft_.num_inputs(), 0.0);
  for (int u = 0; u < aircraft_.num_inputs(); ++u) {
    std::vector<double> levels;
    for (const FilterData& d : data_) levels.push_back(EstimateNoiseRms(d.inputs.row(u).transpose()));
    if (levels.empty()) continue;
    std::nth_element(levels.begin(), levels.begin() + levels.size() / 2, levels.end());
    input_noise_rms_[u] = levels[levels.size() / 2];
  }
  // Each measured channel's noise, likewise (over its finite samples; 0 for
  // a channel no maneuver has).
  output_noise_rms_.assign(kAeroOutputCount, 0.0);
  for (int o = 0; o < kAeroOutputCount; ++o) {
    std::vector<double> levels;
    for (const FilterData& d : data_) {
      std::vector<double> finite;
      for (int i = 0; i < d.num_samples(); ++i)
        if (std::isfinite(d.measured(o, i))) finite.push_back(d.measured(o, i));
      if (finite.size() >= 5)
        levels.push_back(EstimateNoiseRms(
            Eigen::Map<const Eigen::VectorXd>(finite.data(), static_cast<Eigen::Index>(finite.size()))));
    }
    if (levels.empty()) continue;
    std::nth_element(levels.begin(), levels.begin() + levels.size() / 2, levels.end());
    output_noise_rms_[o] = levels[levels.size() / 2];
  }
  settings_.prediction =
      config.prediction == "heun"  ? FilterPrediction::kHeun
      : config.prediction == "rk4" ? FilterPrediction::kRk4
                                   : FilterPrediction::kEuler;
  settings_.cubic_inputs = config.input_interpolation == "cubic";
  double jacobian_bytes = 0.0;
  for (const FilterData& d : data_)
    jacobian_bytes += 8.0 * d.num_samples() * d.fitted.size() * (num_global() + num_local(0));
  keeps_jacobians_ = jacobian_bytes <= kMemoJacobianBytes;
  for (size_t k = 0; k < data_.size(); ++k) memo_.push_back(std::make_unique<EvaluationMemo>());
}

AeroProblem::~AeroProblem() = default;

void AeroProblem::SetTau(double tau_s) {
  AEROID_CHECK(tau_s > 0.0);
  settings_.tau.fill(tau_s);
  if (std::isinf(tau_s)) return;  // output error: no feedback at all
  for (int s : {kStateU, kStateV, kStateW})
    settings_.tau[s] = std::min(tau_s, velocity_tau_s_);
}

void AeroProblem::SetWeights(const std::map<std::string, double>& rms) {
  for (FilterData& d : data_)
    for (size_t j = 0; j < d.fitted.size(); ++j) {
      const auto it = rms.find(std::string(AeroOutputChannel(d.fitted[j])));
      if (it == rms.end()) continue;
      AEROID_CHECK_MSG(it->second > 0.0 && std::isfinite(it->second), "weight of " + it->first);
      d.weight[j] = it->second;
    }
}

std::map<std::string, double> AeroProblem::Weights() const {
  std::map<std::string, double> w;
  for (const FilterData& d : data_)
    for (size_t j = 0; j < d.fitted.size(); ++j)
      w.emplace(std::string(AeroOutputChannel(d.fitted[j])), d.weight[j]);
  return w;
}

std::vector<double> AeroProblem::IncrementValues(const Eigen::VectorXd& global) const {
  std::vector<double> theta = model_.parameter_values();
  for (size_t c = 0; c < columns_.increment_parameters.size(); ++c)
    theta[columns_.increment_parameters[c]] = global[c];
  return theta;
}

double AeroProblem::EngineScale(const Eigen::VectorXd& global) const {
  return columns_.engine_scale ? global[columns_.increment_parameters.size()]
                               : aircraft_.engine_scale;
}

std::span<const double> AeroProblem::GlobalBiases(const Eigen::VectorXd& global) const {
  const int n = static_cast<int>(columns_.global_output_biases.size());
  return {global.data() + columns_.first_global_bias(), static_cast<size_t>(n)};
}

bool AeroProblem::RunFilter(const FilterData& d_in, const Eigen::VectorXd& global,
                            const Eigen::VectorXd& local, bool want_jacobians,
                            ManeuverResiduals* out, FilterTrace* trace) const {
  filter_runs_.fetch_add(1, std::memory_order_relaxed);
  const std::vector<double> theta = IncrementValues(global);
  FilterValues values{theta, EngineScale(global), local, GlobalBiases(global)};
  const FilterData* d = &d_in;
  FilterData delayed;
  if (!columns_.global_air_data_delays.empty()) {
    // The estimated delays replace the data's; x_meas is advanced by them,
    // and its derivative w.r.t. each is a central difference of that
    // correction (Catmull-Rom in tau, so its slope is continuous; the step
    // of 1e-7 s leaves a relative error near 1e-7).
    delayed = d_in;
    const int first = columns_.first_global_delay();
    for (size_t c = 0; c < columns_.global_air_data_delays.size(); ++c)
      for (int channel = 0; channel < 3; ++channel)
        if (DelayColumnCovers(columns_.global_air_data_delays[c], channel))
          delayed.sensors.air_data_delay_s[channel] = std::max(0.0, global[first + c]);
    delayed.to_cg = MeasurementToCgCorrection(delayed.measured, delayed.dt, delayed.sensors);
    delayed.to_cg_delay_rate.clear();
    if (want_jacobians) {
      constexpr double kStep = 1e-7;  // s
      for (int column_channel : columns_.global_air_data_delays) {
        AeroSensors up = delayed.sensors, down = delayed.sensors;
        double h = 0.0;  // the same for every channel a tied delay covers
        for (int channel = 0; channel < 3; ++channel) {
          if (!DelayColumnCovers(column_channel, channel)) continue;
          up.air_data_delay_s[channel] += kStep;
          down.air_data_delay_s[channel] = std::max(0.0, down.air_data_delay_s[channel] - kStep);
          h = up.air_data_delay_s[channel] - down.air_data_delay_s[channel];
        }
        delayed.to_cg_delay_rate.push_back(
            (MeasurementToCgCorrection(delayed.measured, delayed.dt, up) -
             MeasurementToCgCorrection(delayed.measured, delayed.dt, down)) /
            h);
      }
    }
    d = &delayed;
  }
  FilterSettings unweighted = settings_;
  unweighted.unit_weights = true;
  if (!RunSimpleFilter(aircraft_, model_, *d, unweighted, columns_, values, want_jacobians, out,
                       trace))
    return false;
  MarkMeasured(*d, out);
  return true;
}

namespace {

// The residual parts of `from` (residuals, channels per sample, measured) into
// `to`, whose Jacobians are left empty.
void CopyResidualsOnly(const ManeuverResiduals& from, ManeuverResiduals* to) {
  to->residuals = from.residuals;
  to->channels_per_sample = from.channels_per_sample;
  to->measured = from.measured;
  to->jac_global.resize(0, 0);
  to->jac_local.resize(0, 0);
}

}  // namespace

bool AeroProblem::Evaluate(int k, const Eigen::VectorXd& global, const Eigen::VectorXd& local,
                           bool want_jacobians, ManeuverResiduals* out) const {
  EvaluationMemo& memo = *memo_[k];
  std::lock_guard<std::mutex> lock(memo.mutex);
  if (!want_jacobians && !memo.Matches(global, local, settings_, false) &&
      memo.StartMatches(global, local, settings_)) {
    if (!memo.start.ok) return false;
    CopyResidualsOnly(memo.start.result, out);
    ApplyChannelWeights(data_[k], out);
    return true;
  }
  if (!memo.Matches(global, local, settings_, want_jacobians)) {
    memo.valid = false;
    // Jacobians the memo may not keep are simulated straight into `out`; the
    // memo then keeps the residuals alone.
    const bool keep = !want_jacobians || keeps_jacobians_;
    ManeuverResiduals* target = keep ? &memo.result : out;
    memo.ok = RunFilter(data_[k], global, local, want_jacobians, target, nullptr);
    if (!keep) CopyResidualsOnly(*out, &memo.result);
    memo.jacobians = want_jacobians && keep;
    memo.global = global;
    memo.local = local;
    memo.settings = settings_;
    memo.valid = true;
    if (!memo.start.valid) {
      EvaluationMemo::Start& st = memo.start;
      st.ok = memo.ok;
      st.global = global;
      st.local = local;
      st.settings = settings_;
      CopyResidualsOnly(memo.result, &st.result);
      st.valid = true;
    }
    if (!keep) {
      if (memo.ok) ApplyChannelWeights(data_[k], out);
      return memo.ok;
    }
  }
  if (!memo.ok) return false;
  if (want_jacobians)
    *out = memo.result;
  else
    CopyResidualsOnly(memo.result, out);
  ApplyChannelWeights(data_[k], out);
  return true;
}

namespace {
// Maneuver k's data with draw `draw` of white noise added, times `sign`:
// rms input_rms[u] on each input, then (output_rms given) rms
// (*output_rms)[o] on each measured output. Seeded by (seed, k, draw);
// every value is drawn whatever the levels, so a draw does not depend on
// them.
FilterData WithWhiteNoise(const FilterData& data, int k, int draw, uint64_t seed, double sign,
                          const std::vector<double>& input_rms,
                          const std::vector<double>* output_rms) {
  FilterData d = data;
  std::mt19937_64 rng(seed * (static_cast<uint64_t>(draw) + 1) + static_cast<uint64_t>(k));
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int u = 0; u < d.inputs.rows(); ++u)
    for (int i = 0; i < d.inputs.cols(); ++i) {
      const double e = normal(rng);
      if (input_rms[u] > 0.0) d.inputs(u, i) += sign * input_rms[u] * e;
    }
  if (output_rms)
    for (int o = 0; o < kAeroOutputCount; ++o)
      for (int i = 0; i < d.measured.cols(); ++i) {
        const double e = normal(rng);
        if ((*output_rms)[o] > 0.0 && std::isfinite(d.measured(o, i)))
          d.measured(o, i) += sign * (*output_rms)[o] * e;
      }
  return d;
}
}  // namespace

bool AeroProblem::EvaluateWithInputNoise(int k, int draw, const Eigen::VectorXd& global,
                                         const Eigen::VectorXd& local,
                                         ManeuverResiduals* out) const {
  const FilterData d =
      WithWhiteNoise(data_[k], k, draw, 0x9e3779b97f4a7c15ULL, 1.0, input_noise_rms_, nullptr);
  if (!RunFilter(d, global, local, false, out, nullptr)) return false;
  ApplyChannelWeights(d, out);
  return true;
}

bool AeroProblem::EvaluateWithAddedNoise(int k, int draw, double sign, bool want_jacobians,
                                         const Eigen::VectorXd& global,
                                         const Eigen::VectorXd& local,
                                         ManeuverResiduals* out) const {
  // Seeded apart from the bounds' input-noise draws (EvaluateWithInputNoise).
  const FilterData d = WithWhiteNoise(data_[k], k, draw, 0xd1b54a32d192ed03ULL, sign,
                                      input_noise_rms_, &output_noise_rms_);
  if (!RunFilter(d, global, local, want_jacobians, out, nullptr)) return false;
  ApplyChannelWeights(d, out);
  return true;
}

bool AeroProblem::EvaluateWithDataPerturbation(int k, int j, double sign,
                                               const Eigen::VectorXd& global,
                                               const Eigen::VectorXd& local,
                                               ManeuverResiduals* out) const {
  const DataPerturbation& p = calibration_perturbations_[j];
  FilterData d = data_[k];
  for (int o = 0; o < kAeroOutputCount; ++o) {
    const double gain = 1.0 + sign * (p.gain[o] - 1.0), offset = sign * p.offset[o];
    if (gain != 1.0 || offset != 0.0) d.measured.row(o) = (gain * d.measured.row(o).array() + offset).matrix();
  }
  for (int a = 0; a < 3; ++a)
    d.sensors.air_data_delay_s[a] =
        std::max(0.0, d.sensors.air_data_delay_s[a] + sign * p.air_data_delay_s[a]);
  // Sensor positions: only those modelled away from the CG move.
  for (Eigen::Vector3d* r : {&d.sensors.airspeed_probe, &d.sensors.alpha_vane, &d.sensors.beta_vane})
    if (!r->isZero()) *r += sign * p.air_data_position_m;
  if (!d.sensors.accelerometer.isZero()) d.sensors.accelerometer += sign * p.accelerometer_position_m;
  if (!RunFilter(d, global, local, false, out, nullptr)) return false;
  ApplyChannelWeights(d, out);
  return true;
}

DataPerturbation PerturbationOfCalibration(const Calibration& cal, const Eigen::VectorXd& delta) {
  using namespace kin;
  const Eigen::VectorXd& g = cal.value;
  DataPerturbation p;
  auto affine = [&](AeroOutput o, int bias, int scale) {
    const double k = scale >= 0 ? g[scale] : 0.0, dk = scale >= 0 ? delta[scale] : 0.0;
    const double db = bias >= 0 ? delta[bias] : 0.0;
    p.gain[static_cast<int>(o)] = (1.0 + k) / (1.0 + k + dk);
    p.offset[static_cast<int>(o)] = -db / (1.0 + k + dk);
  };
  // Inertial channels (the kinematic mode's inputs): ax ay az p q r, then the
  // recorded angular accelerations (scale factors of p q r).
  const std::array<AeroOutput, kKinInputs> in = {AeroOutput::kAx, AeroOutput::kAy, AeroOutput::kAz,
                                                 AeroOutput::kP,  AeroOutput::kQ,  AeroOutput::kR};
  for (int a = 0; a < kKinInputs; ++a) affine(in[a], kBiasIn + a, kScaleIn + a);
  const std::array<AeroOutput, 3> acc = {AeroOutput::kPdot, AeroOutput::kQdot, AeroOutput::kRdot};
  for (int a = 0; a < 3; ++a) affine(acc[a], -1, kScaleIn + 3 + a);
  const std::array<AeroOutput, kKinOutputs> out = {
      AeroOutput::kAirspeed, AeroOutput::kAlpha, AeroOutput::kBeta,    AeroOutput::kPhi,
      AeroOutput::kTheta,    AeroOutput::kPsi,   AeroOutput::kAltitude};
  for (int j = 0; j < kKinOutputs; ++j) affine(out[j], kBiasOut + j, kScaleOut + j);
  for (int a = 0; a < 3; ++a) p.air_data_delay_s[a] = delta[kDelayOut + a];
  p.air_data_position_m = delta.segment<3>(kAirOffset);
  p.accelerometer_position_m = delta.segment<3>(kAccOffset);
  return p;
}

bool AeroProblem::Simulate(int k, const MultiManeuverEstimate& estimate, ManeuverResiduals* out,
                           FilterTrace* trace) const {
  if (!trace) return Evaluate(k, estimate.global, estimate.local[k], false, out);
  if (!RunFilter(data_[k], estimate.global, estimate.local[k], false, out, trace)) return false;
  ApplyChannelWeights(data_[k], out);
  return true;
}

MultiManeuverEstimate AeroProblem::InitialEstimate() const {
  MultiManeuverEstimate e;
  const int ng = num_global();
  // Zero first: the instrument biases start at zero, the calibration having
  // removed what it estimated (resize alone left them uninitialised, and the
  // filter diverged on whatever the heap held).
  e.global.setZero(ng);
  const std::vector<double>& v = model_.parameter_values();
  for (size_t c = 0; c < columns_.increment_parameters.size(); ++c)
    e.global[c] = v[columns_.increment_parameters[c]];
  e.global_lower.setConstant(ng, -std::numeric_limits<double>::infinity());
  e.global_upper.setConstant(ng, std::numeric_limits<double>::infinity());
  if (columns_.engine_scale) {
    const int c = static_cast<int>(columns_.increment_parameters.size());
    e.global[c] = std::clamp(aircraft_.engine_scale, 1e-3, 1.0);
    e.global_lower[c] = 1e-3;
    e.global_upper[c] = 1.0;
  }
  // Delays from the calibration's, within [0, the delay line's reach].
  double reach = std::numeric_limits<double>::infinity();
  for (const FilterData& d : data_)
    reach = std::min(reach, (AirDataDelayLine::kMaxSamples - 1) * d.dt);
  for (size_t c = 0; c < columns_.global_air_data_delays.size(); ++c) {
    const int j = columns_.first_global_delay() + static_cast<int>(c);
    // A tied delay starts from the largest of its channels' starts.
    double start = 0.0;
    for (int channel = 0; channel < 3; ++channel)
      if (DelayColumnCovers(columns_.global_air_data_delays[c], channel))
        start = std::max(start, air_data_delay_start_s_[channel]);
    e.global[j] = std::clamp(start, 0.0, reach);
    e.global_lower[j] = 0.0;
    e.global_upper[j] = reach;
  }
  e.local.assign(data_.size(), Eigen::VectorXd::Zero(columns_.num_local()));
  return e;
}

std::vector<std::string> AeroProblem::GlobalNames() const {
  std::vector<std::string> names;
  for (int j : columns_.increment_parameters) names.push_back(model_.parameter_names()[j]);
  if (columns_.engine_scale) names.push_back("K_e");
  for (AeroOutput o : columns_.global_output_biases)
    names.push_back("bias." + std::string(AeroOutputChannel(o)));
  for (int c : columns_.global_air_data_delays) names.push_back(DelayEstimateName(c));
  return names;
}

std::vector<std::string> AeroProblem::LocalNames() const {
  std::vector<std::string> names;
  for (int s : columns_.initial_states) names.push_back("initial." + std::string(StateName(s)));
  for (AeroOutput o : columns_.output_biases)
    names.push_back("bias." + std::string(AeroOutputChannel(o)));
  return names;
}

ArchiveFit ComputeArchiveFit(const AeroProblem& problem, const MultiManeuverEstimate& estimate,
                             int num_threads) {
  const int nm = problem.num_maneuvers();
  // Per maneuver and output: sum of squared SI errors, weighted cost, count.
  struct Sums {
    std::array<double, kAeroOutputCount> sq{}, cost{};
    std::array<int, kAeroOutputCount> count{};
    bool ok = true;
  };
  std::vector<Sums> sums(nm);
  ParallelFor(nm, num_threads, [&](int k) {
    ManeuverResiduals r;
    if (!problem.Simulate(k, estimate, &r, nullptr)) {
      sums[k].ok = false;
      return;
    }
    const FilterData& d = problem.data(k);
    const int nout = static_cast<int>(d.fitted.size());
    for (int i = 0; i < d.num_samples(); ++i) {
      for (int j = 0; j < nout; ++j) {
        const int o = static_cast<int>(d.fitted[j]);
        if (!std::isfinite(d.measured(o, i))) continue;
        const double e = r.residuals[static_cast<Eigen::Index>(i) * nout + j];
        sums[k].sq[o] += e * e * d.weight[j] * d.weight[j];
        sums[k].cost[o] += 0.5 * e * e;
        sums[k].count[o] += 1;
      }
    }
  });
  ArchiveFit fit;
  Sums total;
  for (const Sums& s : sums) {
    if (!s.ok) {
      ++fit.diverged;
      continue;
    }
    for (int o = 0; o < kAeroOutputCount; ++o) {
      total.sq[o] += s.sq[o];
      total.cost[o] += s.cost[o];
      total.count[o] += s.count[o];
    }
  }
  for (int o = 0; o < kAeroOutputCount; ++o) {
    if (total.count[o] == 0) continue;
    ChannelFit c;
    c.channel = std::string(AeroOutputChannel(static_cast<AeroOutput>(o)));
    c.rms = std::sqrt(total.sq[o] / total.count[o]);
    c.cost = total.cost[o];
    c.samples = total.count[o];
    fit.cost += c.cost;
    fit.channels.push_back(c);
  }
  return fit;
}

}  // namespace aeroid
