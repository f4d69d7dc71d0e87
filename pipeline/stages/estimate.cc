// The estimate stage: load, arrange, schedule, bounds, artifact.
#include "stages/estimate.h"

#include "estimation/increment_binding.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.h"
#include "core/progress.h"
#include "core/sha256.h"
#include "estimation/calibration.h"
#include "estimation/exciting_samples.h"
#include "estimation/model_artifact.h"
#include "estimation/structure_artifact.h"
#include "io/maneuver_artifact.h"
#include "io/output_check.h"
#include "io/provenance.h"
#include "model/model_structure.h"
#include "stages/calibrated_maneuvers.h"

namespace aeroid {
namespace {

// The artifact's token for how a case ended (schemas/model.md).
std::string TerminationToken(const TauCase& c) {
  std::string t;
  switch (c.outcome) {
    case TauCaseOutcome::kConverged:
      t = "converged";
      break;
    case TauCaseOutcome::kIterationLimit:
      t = "max_iterations";
      break;
    case TauCaseOutcome::kNoProgress:
      t = "no_progress";
      break;
    case TauCaseOutcome::kDiverged:
      t = "diverged";
      break;
  }
  return c.cost_jump ? t + "+cost_jump" : t;
}

// The calibration's measurement noise per aerodynamic-mode channel (SI): the
// kinematic mode's outputs (airspeed, flow angles, attitude, altitude). Its
// input levels (accelerations, rates) are not used: there they are the
// process-noise intensities that keep the kinematic filter consistent, which
// absorb turbulence and model error (on the demo archive 2 m/s^2 for a
// 0.02 m/s^2 sensor), so those channels keep their estimate from the data.
std::vector<std::pair<std::string, double>> CalibrationNoiseLevels(const Calibration& c) {
  std::vector<std::pair<std::string, double>> out;
  for (int j = 0; j < kKinOutputs; ++j) out.emplace_back(kKinOutputChannels[j], c.output_noise[j]);
  return out;
}

}  // namespace

AeroProblemConfig EstimateProblemConfig(const EstimateOptions& o) {
  AeroProblemConfig c = o.SharedProblemConfig();
  c.instrument_delays = o.instrument_delays;
  c.input_noise_draws = o.input_noise_draws;
  for (size_t i = 0; i < o.initial_channels.size() && i < o.initial_values.size(); ++i)
    c.initial_outputs.emplace_back(o.initial_channels[i], o.initial_values[i]);
  return c;
}

bool EstimateOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (structure.empty()) return fail("structure: give the model structure TOML file");
  if (taus_s.empty()) return fail("taus_s: give at least one time constant");
  for (double t : taus_s)
    if (!(t > 0.0)) return fail("taus_s: every tau must be > 0 (inf for output error)");
  if (!IsValidShared(error)) return false;
  if (weights != "fixed" && weights != "ml")
    return fail("weights: '" + weights + "' is not a weight source; use \"fixed\" or \"ml\"");
  if (initial_channels.size() != initial_values.size())
    return fail("initial_channels and initial_values must have the same length");
  if (!(engine_scale_start > 0.0 && engine_scale_start <= 1.0))
    return fail("engine_scale_start must be in (0, 1]");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (input_noise_draws < 0 || input_noise_draws > 1000)
    return fail("input_noise_draws must be in [0, 1000]");
  if (noise_bias_pairs < 0 || noise_bias_pairs > 100)
    return fail("noise_bias_pairs must be in [0, 100]");
  for (const std::string& c : instrument_delays)
    if (c != "airspeed" && c != "alpha" && c != "beta" && c != "air_data")
      return fail("instrument_delays: '" + c +
                  "' has no modelled delay (airspeed, alpha, beta, or air_data: one of all three)");
  if (instrument_delays.size() > 1 && std::find(instrument_delays.begin(), instrument_delays.end(),
                                                "air_data") != instrument_delays.end())
    return fail("instrument_delays: air_data is one delay of all three air-data channels; give it "
                "alone");
  if (!instrument_delays.empty() && sensor_model != "instruments")
    return fail("instrument_delays: the delays are modelled only with sensor_model = instruments");
  if (min_exciting_samples < 0) return fail("min_exciting_samples must be >= 0");
  if (!structure_selection.empty() && !free_parameters.empty())
    return fail("give free or structure_selection, not both");
  if (!(function_tolerance > 0.0 && function_tolerance < 1.0))
    return fail("function_tolerance must be in (0, 1)");
  if (!(continuation_tolerance > 0.0 && continuation_tolerance < 1.0))
    return fail("continuation_tolerance must be in (0, 1)");
  if (!(ml_tolerance > 0.0 && ml_tolerance < 1.0)) return fail("ml_tolerance must be in (0, 1)");
  try {
    ValidateAeroProblemConfig(EstimateProblemConfig(*this), "estimate options");
  } catch (const InputError& e) {
    return fail(e.what());
  }
  return true;
}

EstimateSummary RunEstimate(const EstimateOptions& options, const Aircraft& aircraft) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("estimate options", error, "Fix the option");
  // Before any work: a result that cannot be saved fails now, not after the fit.
  if (!options.output.empty())
    CheckOutputFile(options.output, "output", std::filesystem::file_time_type::clock::now());
  if (options.maneuvers.empty())
    throw InputError("estimate options: maneuvers", "no maneuver artifacts given",
                     "List the maneuver artifacts written by ingest");
  const CalibrationUse use =
      options.sensor_model == "cg" ? CalibrationUse{} : CalibrationUse{false, false};
  CalibratedManeuvers in = LoadCalibratedManeuvers(options.maneuvers, options.calibration, use);
  const BatchOutcome& read = in.read;
  // The kinematic stage's noise levels are the weights W_j of the channels
  // the options do not give.
  EstimateOptions run = options;
  bool delays_from_zero = false;
  if (in.calibration && run.sensor_model == "instruments" && run.air_data_delays_s.empty()) {
    const std::array<double, 3> d = AirDataDelays(*in.calibration);
    run.air_data_delays_s.assign(d.begin(), d.end());
    // A calibration made in turbulence has its delays late (the kinematic
    // summary flags them): none is used. A delay estimated here starts from
    // 0 (from a far one the fit stays in a false minimum: demo seed 1, tau_V
    // 0.625 s stayed at 0.52 s), the others are held at 0 (on the demo a
    // tau_V of 0.475 s put CL and CD knots 6-7 bounds off; held at 0, 19 of
    // 19 estimates within 2 bounds; estimated, it came out 0.023 +- 0.004 s
    // for a true 0.04 s, and 6 of 20 seeds within 2 bounds). AirDataDelays
    // gives those zeros.
    delays_from_zero = !AirDataDelaysTrusted(*in.calibration);
  }
  if (run.velocity_tau_s == 0.0)
    run.velocity_tau_s =
        VelocityTauForManeuvers(in.calibration ? &*in.calibration : nullptr, in.maneuvers);
  std::set<std::string> from_calibration;
  if (in.calibration) {
    for (const auto& [channel, rms] : CalibrationNoiseLevels(*in.calibration)) {
      const bool given = std::find(run.noise_channels.begin(), run.noise_channels.end(), channel) !=
                         run.noise_channels.end();
      if (given || !(rms > 0.0) || !std::isfinite(rms)) continue;
      run.noise_channels.push_back(channel);
      run.noise_rms.push_back(rms);
      from_calibration.insert(channel);
    }
  }
  EstimateSummary s = RunEstimateOnManeuvers(run, aircraft, std::move(in.maneuvers), in.inputs,
                                             in.calibration ? &*in.calibration : nullptr);
  for (EstimateWeight& w : s.weights)
    if (from_calibration.count(w.channel)) w.source = "calibration";
  // A delay neither estimated here nor known (after a turbulent calibration,
  // or held at 0 by the model a recalibration took its delays from): neither
  // mode identifies the airspeed's in turbulence, and a real one biases the
  // lift and drag (BENCHMARKS.md, "The lift and drag bias at scale: the
  // airspeed delay").
  const auto& d = run.instrument_delays;
  const bool tied = std::find(d.begin(), d.end(), "air_data") != d.end();
  auto unknown_held = [&](auto is_unknown) {
    std::vector<std::string> held;
    const char* channels[3] = {"airspeed", "alpha", "beta"};
    for (int c = 0; c < 3; ++c)
      if (!tied && std::find(d.begin(), d.end(), channels[c]) == d.end() && is_unknown(c))
        held.push_back(channels[c]);
    if (held.empty()) return std::string();
    return fmt::format(
        "\n  HELD AT 0: the {} delay{}, which the data do not give here; a real one biases "
        "the estimates beyond their bounds (0.04 s of airspeed delay put lift and drag 3 % low "
        "at 15-25 deg on the demo's F-16): where the air data share one latency, estimate "
        "instrument_delays = [\"air_data\"]; else give air_data_delays_s from a calm-air "
        "calibration",
        fmt::join(held, ", "), held.size() > 1 ? "s" : "");
  };
  if (delays_from_zero) {
    s.delay_start =
        "the calibration's were made in turbulence and are late: not used; those estimated "
        "start from 0, the others are held at 0" +
        unknown_held([](int) { return true; });
  } else if (!options.air_data_delays_s.empty()) {
    s.delay_start = fmt::format(
        "given (air_data_delays_s): airspeed {:.4g} s, alpha {:.4g} s, beta {:.4g} s{}",
        options.air_data_delays_s[0], options.air_data_delays_s[1], options.air_data_delays_s[2],
        run.instrument_delays.empty() ? ", held" : "; those estimated start there");
  } else if (in.calibration && !in.calibration->delays_model.empty()) {
    const Calibration& cal = *in.calibration;
    const char* taus[3] = {"tau_V", "tau_alpha", "tau_beta"};
    s.delay_start =
        "the calibration's, held there at the aerodynamic mode's of " +
        std::filesystem::path(cal.delays_model).filename().string() +
        (run.instrument_delays.empty() ? "" : "; those estimated start there") +
        (run.air_data_delays_s.size() == 3 && options.air_data_delays_s.empty() &&
                 CalibrationSawTurbulence(cal)
             ? unknown_held([&](int c) {
                 const int g = FindKinematicGlobal(taus[c]);
                 // the model held it at 0 too (no bound)
                 return cal.from_model[g] && cal.value[g] == 0.0 && cal.crlb_colored[g] == 0.0;
               })
             : std::string());
  }
  else if (!run.instrument_delays.empty())
    s.delay_start = "estimated from the calibration's (or air_data_delays_s)";
  s.outcome.items += read.failures.size();
  s.outcome.failures.insert(s.outcome.failures.begin(), read.failures.begin(), read.failures.end());
  return s;
}

EstimateSummary RunEstimateOnManeuvers(const EstimateOptions& options,
                                       const Aircraft& apriori_aircraft,
                                       std::vector<Maneuver> maneuvers,
                                       std::vector<InputRecord> inputs,
                                       const Calibration* calibration) {
  const auto start = std::chrono::steady_clock::now();
  std::string error;
  if (!options.IsValid(&error)) throw InputError("estimate options", error, "Fix the option");
  if (!options.output.empty())
    CheckOutputFile(options.output, "output", std::filesystem::file_time_type::clock::now());
  IncrementModel model = LoadModelStructure(options.structure);
  if (!options.free_parameters.empty()) {
    std::vector<int> free;
    for (const std::string& name : options.free_parameters) {
      const auto j = model.FindParameter(name);
      if (!j)
        throw InputError(options.structure, "has no parameter '" + name + "'",
                         "Name parameters as the structure does, e.g. CL.alpha_mach[2,3]");
      free.push_back(*j);
    }
    model.SetFreeSet(free);
  }
  if (!options.structure_selection.empty()) {
    std::vector<int> free;
    for (const std::string& name : ReadStructureArtifact(options.structure_selection).selected) {
      const auto j = model.FindParameter(name);
      if (!j)
        throw InputError(options.structure_selection,
                         "selects '" + name + "', which " + options.structure + " does not have",
                         "Give the structure the structure stage ran on");
      free.push_back(*j);
    }
    model.SetFreeSet(free);
    inputs.push_back({options.structure_selection, Sha256OfFile(options.structure_selection),
                      "structure_selection"});
  }
  // The increment may read channels the a priori aircraft has no input for
  // (delta_sb on an aircraft without speed brake): add them first, so every
  // input vector of the filter has the layout of the aircraft it drives.
  Aircraft aircraft = WithIncrement(apriori_aircraft, model, model.parameter_values());
  aircraft.increment = BoundModel{};
  inputs.insert(inputs.begin(), {options.structure, Sha256OfFile(options.structure), "structure"});
  const std::vector<InputRecord> aircraft_inputs = AircraftConfigInputs(apriori_aircraft.source);
  inputs.insert(inputs.begin(), aircraft_inputs.begin(), aircraft_inputs.end());

  AeroProblemConfig config = EstimateProblemConfig(options);
  // The calibration's uncertainty: the data as each direction of its
  // covariance's square root would have left them (with sensor_model "cg"
  // the calibration also moved the data to the CG, which this does not
  // follow, so there it is taken as exact).
  if (calibration && options.calibration_uncertainty && options.sensor_model == "instruments")
    for (const Eigen::VectorXd& c : CalibrationCovarianceFactors(*calibration))
      config.calibration_perturbations.push_back(PerturbationOfCalibration(*calibration, c));
  std::map<std::string, double> given;
  for (size_t i = 0; i < options.noise_channels.size(); ++i)
    given[options.noise_channels[i]] = options.noise_rms[i];
  std::map<std::string, std::string> weight_sources;
  const std::map<std::string, double> weights =
      ChannelWeights(maneuvers, config, given, &weight_sources);

  EstimateSummary s;
  for (const std::string& channel : config.outputs)
    s.weights.push_back({channel, weights.at(channel), weight_sources.at(channel)});
  std::vector<FilterData> data;
  std::set<std::string> ids;
  for (const Maneuver& m : maneuvers) {
    ++s.outcome.items;
    try {
      if (!ids.insert(m.info.id).second)
        throw InputError("maneuver " + m.info.id, "id appears twice", "Give unique ids");
      data.push_back(MakeFilterData(m, aircraft, config, weights));
      s.samples += m.num_samples();
      ++s.outcome.succeeded;
    } catch (const InputError& e) {
      s.outcome.failures.push_back({m.info.id, e.what()});
    }
  }
  if (data.empty())
    throw InputError("estimate", "no usable maneuver", "See the failures: " + s.outcome.Report());
  s.maneuvers = static_cast<int>(data.size());
  s.unmodelled_controls = FindUnmodelledControls(model, apriori_aircraft, maneuvers);

  Aircraft start_aircraft = aircraft;
  start_aircraft.engine_scale = options.engine_scale_start;
  AeroProblem problem(start_aircraft, std::move(model), std::move(data), config);
  MultiManeuverEstimate estimate = problem.InitialEstimate();
  const MultiManeuverEstimate apriori = estimate;
  // Knots the maneuvers never reach stay at their start value.
  const std::vector<long> exciting = CountExcitingSamples(problem, options.num_threads);
  // Knots beyond the flown envelope, by estimate: marked, not held.
  const FlownEnvelope envelope =
      FindFlownEnvelope(problem, options.envelope_tail_share, options.num_threads);
  const IncrementModel& m = problem.model();
  const std::vector<int>& inc = problem.columns().increment_parameters;
  std::vector<bool> beyond(problem.num_global(), false);
  const std::vector<bool> knot_beyond = KnotsBeyondEnvelope(m, envelope);
  for (size_t c = 0; c < inc.size(); ++c) beyond[c] = knot_beyond[inc[c]];
  std::vector<int> not_excited;
  estimate.global_fixed.assign(problem.num_global(), false);
  // A structure selection has already judged each knot on its information
  // (the structure stage's excitation rule and criterion): the knots it chose
  // are estimated however few samples fall between their neighbours. Holding
  // one at its start instead biases the rest of its natural spline, whose
  // knots all reach every sample (demo calm seed 4: Cm.alpha[3] held at 0 put
  // Cm.alpha[2] 24 bounds off).
  // So is a knot beyond the flown envelope when its term has a knot the data
  // do excite: its value is then the spline's extrapolation, estimated and
  // marked, not a zero that bends the flown knots (the ideal archive's first
  // 5 maneuvers, none reaching 25 deg: held at 0, the 25 deg knots put
  // Cm.alpha[2] 27 bounds off; Ablation.AnUnflownKnotHeldAtZero...).
  const bool by_selection = !options.structure_selection.empty();
  std::vector<bool> term_excited(m.term_count(), false);
  for (size_t c = 0; c < inc.size(); ++c)
    if (exciting[c] >= options.min_exciting_samples) term_excited[m.parameter_term(inc[c])] = true;
  for (int j = 0; j < problem.num_global(); ++j) {
    const bool extrapolated = j < static_cast<int>(inc.size()) && beyond[j] &&
                              exciting[j] < options.min_exciting_samples &&
                              term_excited[m.parameter_term(inc[j])];
    if (!by_selection && exciting[j] < options.min_exciting_samples && !extrapolated) {
      estimate.global_fixed[j] = true;
      not_excited.push_back(j);
    }
  }
  if (static_cast<int>(not_excited.size()) == problem.num_global())
    throw InputError("estimate", "no estimate is excited by the maneuvers",
                     "Check the structure's knots against the flown envelope");

  TauScheduleOptions schedule;
  schedule.taus_s = options.taus_s;
  schedule.lm.max_iterations = options.max_iterations;
  schedule.lm.function_tolerance = options.function_tolerance;
  schedule.continuation_tolerance = options.continuation_tolerance;
  schedule.lm.num_threads = options.num_threads;
  schedule.ml_noise = options.weights == "ml";
  schedule.ml.tolerance = options.ml_tolerance;
  schedule.noise_bias_pairs = options.noise_bias_pairs;
  // In turbulence the velocity states follow the gusts (their tau from the
  // calibration's gust estimate, below the case's): the data's noise levels
  // then hold gust content, and the white noise added does not reproduce
  // what biases the fit. Over 20 turbulent demo seeds the correction moved
  // the vanes' delays and K_e further off (BENCHMARKS.md, "The aerodynamic
  // mode's noise bias"), so it is made only when every state takes the
  // case's tau.
  std::string noise_bias_skipped;
  if (schedule.noise_bias_pairs > 0 && config.velocity_tau_s < options.taus_s.back()) {
    schedule.noise_bias_pairs = 0;
    noise_bias_skipped = fmt::format(
        "turbulence: the velocity states follow the gusts (tau {:.3g} s), and white noise added "
        "does not reproduce that fit's bias",
        config.velocity_tau_s);
  }
  // Progress: a line as each tau case starts and after each LM iteration.
  const auto schedule_start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - schedule_start).count();
  };
  schedule.on_case = [&](int index, double tau_s) {
    ProgressLine(fmt::format("estimate: tau case {} of {}, tau = {:g} s ({:.1f} s)", index + 1,
                             schedule.taus_s.size(), tau_s, elapsed()));
  };
  schedule.lm.on_iteration = [&](const LmIteration& it) {
    ProgressLine(fmt::format("estimate:   iteration {}: cost {:.6g}, damping {:.2g} ({:.1f} s)",
                             it.iteration, it.cost, it.lambda, elapsed()));
  };
  const TauScheduleResult result = RunTauSchedule(&problem, schedule, &estimate);
  s.input_noise_draws = options.input_noise_draws;
  s.noise_bias_pairs = result.noise_bias.pairs;
  s.noise_bias_message =
      noise_bias_skipped.empty() ? result.noise_bias.message : noise_bias_skipped;
  if (result.noise_bias.pairs > 0)
    for (const EstimateWeight& w : s.weights)  // the fitted channels
      if (const auto o = FindAeroOutput(w.channel))
        s.output_noise.emplace_back(w.channel, problem.output_noise_rms()[static_cast<int>(*o)]);
  s.calibration_directions = static_cast<int>(config.calibration_perturbations.size());
  s.velocity_tau_s = config.velocity_tau_s;
  for (int u = 0; u < problem.aircraft().num_inputs(); ++u)
    if (problem.input_noise_rms()[u] > 0.0)
      s.input_noise.emplace_back(problem.aircraft().inputs[u], problem.input_noise_rms()[u]);
  s.converged = result.converged;
  s.schedule_message = result.message;
  if (schedule.ml_noise) {  // the weights the bounds and fits were computed with
    const std::map<std::string, double> ml = problem.Weights();
    for (EstimateWeight& w : s.weights)
      if (const auto it = ml.find(w.channel); it != ml.end()) w = {w.channel, it->second, "ml"};
  }

  const std::vector<std::string> names = problem.GlobalNames();
  ModelArtifact a;
  a.aircraft_name = aircraft.name;
  a.aircraft_source = aircraft.source;
  for (const TauCase& c : result.cases) {
    s.cases.push_back({c.tau_s, c.lm.iterations, c.lm.final_cost, c.fit.channels,
                       TauCaseOutcomeName(c.outcome), c.message});
    ModelScheduleCase mc;
    mc.tau_s = c.tau_s;
    mc.iterations = c.lm.iterations;
    mc.initial_cost = c.lm.initial_cost;
    mc.final_cost = c.lm.final_cost;
    mc.termination = TerminationToken(c);
    mc.values = c.global;
    for (const ChannelFit& f : c.fit.channels) {
      mc.channels.push_back(f.channel);
      mc.rms.push_back(f.rms);
    }
    a.schedule.push_back(std::move(mc));
  }
  const ParameterStatistics& st = result.statistics;
  for (int j = 0; j < problem.num_global(); ++j) {
    const bool flagged =
        std::find(result.flagged.begin(), result.flagged.end(), j) != result.flagged.end();
    const bool held = estimate.global_fixed[j];
    const bool sensitive = std::find(result.tau_sensitive.begin(), result.tau_sensitive.end(), j) !=
                           result.tau_sensitive.end();
    s.parameters.push_back({names[j], estimate.global[j], st.crlb_white[j], st.crlb_colored[j],
                            flagged, held, exciting[j], result.tau_shift[j], sensitive,
                            result.noise_bias.pairs > 0 ? result.noise_bias.global[j] : 0.0,
                            beyond[j] && !held});
    if (beyond[j] && !held) a.beyond_envelope.push_back(j);
  }
  if (!a.beyond_envelope.empty()) a.envelope = s.envelope = envelope.Text();
  s.tau_previous_s = result.tau_previous_s;
  s.tau_final_s = result.cases[result.final_case].tau_s;
  // The identified fits first: an output-error schedule's last simulation was
  // at this estimate and tau, and the problem answers from it (AeroProblem's
  // memo); the a priori fit simulates the start once more.
  problem.SetTau(std::numeric_limits<double>::infinity());
  const ArchiveFit fit_identified = ComputeArchiveFit(problem, estimate, options.num_threads);
  s.maneuver_fits = ComputeManeuverFits(problem, estimate, options.num_threads);
  const ArchiveFit fit_apriori = ComputeArchiveFit(problem, apriori, options.num_threads);
  s.output_error_cost_apriori = fit_apriori.cost;
  s.output_error_diverged_apriori = fit_apriori.diverged;
  s.output_error_cost_identified = fit_identified.cost;
  s.output_error_diverged_identified = fit_identified.diverged;

  // The artifact.
  IncrementModel final_model = problem.model();
  final_model.SetParameterValues(problem.IncrementValues(estimate.global));
  a.structure_toml = WriteModelStructureToml(final_model);
  a.parameter_names = final_model.parameter_names();
  a.parameter_values = Eigen::Map<const Eigen::VectorXd>(final_model.parameter_values().data(),
                                                         final_model.parameter_count());
  for (bool f : final_model.free_mask()) a.parameter_free.push_back(f ? 1 : 0);
  a.engine_scale = problem.EngineScale(estimate.global);
  a.engine_scale_estimated = options.estimate_engine_scale;
  a.estimate_names = names;
  a.estimate_values = estimate.global;
  a.crlb_white = st.crlb_white;
  a.crlb_colored = st.crlb_colored;
  a.covariance_white = st.covariance_white;
  a.covariance_colored = st.covariance_colored;
  a.correlation = st.correlation;
  a.flagged = result.flagged;
  a.tau_sensitive = result.tau_sensitive;
  a.noise_bias = result.noise_bias.pairs > 0 ? result.noise_bias.global
                                             : Eigen::VectorXd::Zero(problem.num_global());
  a.noise_bias_pairs = result.noise_bias.pairs;
  a.unidentifiable = st.unidentifiable;
  a.not_excited = not_excited;
  for (long c : exciting) a.exciting_samples.push_back(static_cast<int>(c));
  a.rank = st.rank;
  a.residual_variance = st.residual_variance;
  a.num_residuals = st.num_residuals;
  a.local_names = problem.LocalNames();
  a.local_values.resize(problem.num_maneuvers(), problem.columns().num_local());
  for (int k = 0; k < problem.num_maneuvers(); ++k) {
    a.maneuvers.push_back(problem.data(k).id);
    if (a.local_values.cols() > 0) a.local_values.row(k) = estimate.local[k].transpose();
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!options.output.empty()) {
    // A write that fails now (disk full) must not lose the fit: the summary
    // carries the result and says the artifact is missing.
    try {
      a.summary = s.ResultReport();
      Provenance provenance{"estimate", std::move(inputs), ResultOptions(OptionFields(options))};
      WriteModelArtifact(options.output, a, provenance);
      s.artifact = options.output;
      s.written = std::move(a);
      s.written_provenance = std::move(provenance);
    } catch (const InputError& e) {
      s.outcome.output_failures.push_back({options.output, e.what()});
    }
  }
  return s;
}

}  // namespace aeroid
