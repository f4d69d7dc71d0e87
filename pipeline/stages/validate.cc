// The validation stage: read, simulate every maneuver with every model in
// output error, measure, total, write (see validate.h).
#include "stages/validate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include "core/channels.h"
#include "core/error.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/sha256.h"
#include "estimation/aero_problem.h"
#include "estimation/increment_binding.h"
#include "estimation/model_artifact.h"
#include "io/artifact.h"
#include "io/options_toml.h"
#include "model/atmosphere.h"
#include "model/model_structure.h"
#include "stages/calibrated_maneuvers.h"
#include "stages/validate_internal.h"

namespace aeroid {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// What the estimate stage ran with, from the identified model's provenance.
struct EstimationSetup {
  AeroProblemConfig config;
  std::set<std::string> maneuver_sha256;  // its maneuver inputs
};

EstimationSetup ReadEstimationSetup(const std::string& path) {
  EstimationSetup s;
  const Provenance p = ArtifactReader(path, kModelSchema, kModelSchemaVersion).ReadProvenance();
  for (const InputRecord& in : p.inputs)
    if (in.role == "maneuver") s.maneuver_sha256.insert(in.sha256);
  std::string text;
  for (const OptionField& f : p.options) text += f.name + " = " + f.value + "\n";
  const toml::table t = ParseTomlString(text, ArtifactWhere(path, "/provenance/options"));
  const std::string where = ArtifactWhere(path, "/provenance/options");
  auto read = [&](const char* key, auto* value) {
    if (const toml::node* n = t.get(key)) internal::ReadTomlValue(*n, where + " " + key, value);
  };
  read("outputs", &s.config.outputs);
  read("initial_states", &s.config.initial_states);
  read("output_biases", &s.config.output_biases);
  read("clamped_states", &s.config.clamped_states);
  read("prediction", &s.config.prediction);
  read("input_interpolation", &s.config.input_interpolation);
  s.config.estimate_engine_scale = false;  // K_e is the model's, not estimated here
  return s;
}

// One model to simulate: its increment values, K_e and per-maneuver locals.
struct ModelSetup {
  std::string name, source;
  IncrementModel model;
  double engine_scale = 1.0;
  std::map<std::string, Eigen::VectorXd> locals;  // maneuver id -> locals (config layout)
};

ModelSetup ModelFromArtifact(const ModelArtifact& a, const std::string& name) {
  ModelSetup m{
      name, a.path, LoadModelStructureString(a.structure_toml, a.path), a.engine_scale, {}};
  if (!(a.engine_scale > 0.0) || !std::isfinite(a.engine_scale))
    throw InputError(ArtifactWhere(a.path, "/engine"), "K_e is not a positive number",
                     "Run the estimate stage again");
  for (size_t k = 0; k < a.maneuvers.size(); ++k)
    if (a.local_values.cols() > 0) m.locals[a.maneuvers[k]] = a.local_values.row(k).transpose();
  return m;
}

std::string Stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

// Calibration noise levels of the kinematic mode's outputs as the weights
// W_j, as the estimate stage takes them; the rest from the data.
std::map<std::string, double> Weights(const std::vector<Maneuver>& maneuvers,
                                      const AeroProblemConfig& config,
                                      const std::optional<Calibration>& calibration) {
  std::map<std::string, double> given;
  if (calibration)
    for (int j = 0; j < kKinOutputs; ++j)
      if (calibration->output_noise[j] > 0.0 && std::isfinite(calibration->output_noise[j]))
        given[kKinOutputChannels[j]] = calibration->output_noise[j];
  return ChannelWeights(maneuvers, config, given);
}

double MeanOf(const Maneuver& m, const char* channel) {
  if (!m.has(channel)) return kNaN;
  double sum = 0.0;
  int n = 0;
  for (double v : m.at(channel))
    if (std::isfinite(v)) sum += v, ++n;
  return n > 0 ? sum / n : kNaN;
}

ManeuverValidation Describe(const Maneuver& m, const std::vector<std::string>& channels,
                            const ValidateOptions& o, bool held_out) {
  ManeuverValidation v;
  v.id = m.info.id;
  v.type = m.info.maneuver_type.empty() ? "unknown" : m.info.maneuver_type;
  v.held_out = held_out;
  v.mach = m.info.mach ? *m.info.mach : MeanOf(m, "mach");
  v.altitude = m.info.altitude ? *m.info.altitude : MeanOf(m, "altitude");
  // No Mach recorded: the mean airspeed over the standard day's speed of sound.
  if (std::isnan(v.mach) && std::isfinite(v.altitude))
    v.mach = MeanOf(m, "airspeed") / StandardAtmosphere(v.altitude).speed_of_sound;
  v.mach_bin = BinName(o.mach_bins, v.mach, "");
  v.altitude_bin = BinName(o.altitude_bins_m, v.altitude, " m");
  v.alpha_min = v.alpha_max = kNaN;
  if (m.has("alpha")) {
    for (double a : m.at("alpha")) {
      if (!std::isfinite(a)) continue;
      v.alpha_min = std::isnan(v.alpha_min) ? a : std::min(v.alpha_min, a);
      v.alpha_max = std::isnan(v.alpha_max) ? a : std::max(v.alpha_max, a);
    }
  }
  const int n = m.num_samples();
  v.time = m.time.array() - m.time[0];
  v.measured.setConstant(static_cast<Eigen::Index>(channels.size()), n, kNaN);
  for (size_t c = 0; c < channels.size(); ++c)
    if (m.has(channels[c])) v.measured.row(c) = m.at(channels[c]).transpose();
  return v;
}

bool IsAngleOfRotation(const std::string& channel) { return channel == "phi" || channel == "psi"; }

// Simulates every maneuver (`data[k]` already arranged for this model's
// aircraft) in output error and measures each channel.
void SimulateModel(const Aircraft& apriori, const ModelSetup& setup,
                   const AeroProblemConfig& config, const std::vector<FilterData>& data,
                   const std::vector<int>& rows, const std::vector<std::string>& channels,
                   const std::vector<double>& weights, const ValidateOptions& o, Progress* progress,
                   std::vector<ManeuverValidation>* out) {
  Aircraft aircraft = WithIncrement(apriori, setup.model, setup.model.parameter_values());
  aircraft.increment = BoundModel{};
  aircraft.engine_scale = setup.engine_scale;
  AeroProblem problem(aircraft, setup.model, data, config);
  problem.SetTau(std::numeric_limits<double>::infinity());
  MultiManeuverEstimate estimate = problem.InitialEstimate();
  const std::vector<std::string> local_names = problem.LocalNames();
  for (int k = 0; k < problem.num_maneuvers(); ++k) {
    const auto it = setup.locals.find(problem.data(k).id);
    if (it != setup.locals.end() && it->second.size() == estimate.local[k].size())
      estimate.local[k] = it->second;
  }
  std::vector<ModelRun> runs(problem.num_maneuvers());
  ParallelFor(problem.num_maneuvers(), o.num_threads, [&](int k) {
    ModelRun& run = runs[k];
    const ManeuverValidation& v = (*out)[rows[k]];
    ManeuverResiduals r;
    FilterTrace trace;
    run.diverged = !problem.Simulate(k, estimate, &r, &trace);
    run.channels.resize(channels.size());
    run.cost = run.diverged ? kNaN : 0.0;
    if (run.diverged) {
      for (ChannelMetrics& c : run.channels) c = ComputeChannelMetrics({}, {}, 1);
      progress->Advance();
      return;
    }
    const int n = static_cast<int>(v.time.size());
    run.simulated.setConstant(static_cast<Eigen::Index>(channels.size()), n, kNaN);
    std::vector<double> y(n), yhat(n);
    for (size_t c = 0; c < channels.size(); ++c) {
      const int o_index = static_cast<int>(*FindAeroOutput(channels[c]));
      for (int i = 0; i < n; ++i) {
        const double sim = trace.outputs(o_index, i);
        run.simulated(c, i) = sim;
        y[i] = v.measured(c, i);
        // Angles that wrap are compared the short way round.
        yhat[i] = IsAngleOfRotation(channels[c]) && std::isfinite(y[i])
                      ? y[i] + WrapAngle(sim - y[i])
                      : sim;
      }
      run.channels[c] = ComputeChannelMetrics(y, yhat, o.whiteness_lags);
      run.cost += 0.5 * run.channels[c].sum_sq_error / (weights[c] * weights[c]);
    }
    progress->Advance();
  });
  for (int k = 0; k < problem.num_maneuvers(); ++k)
    (*out)[rows[k]].runs.push_back(std::move(runs[k]));
}

}  // namespace

bool ValidateOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (whiteness_lags < 1) return fail("whiteness_lags must be >= 1");
  if (report_max_points < 50) return fail("report_max_points must be >= 50");
  if (!prediction.empty() && prediction != "euler" && prediction != "heun")
    return fail("prediction must be euler, heun or \"\" (the model's)");
  for (const auto* bins : {&mach_bins, &altitude_bins_m}) {
    if (bins->size() < 2) return fail("mach_bins / altitude_bins_m: give at least two edges");
    for (size_t i = 1; i < bins->size(); ++i)
      if (!((*bins)[i] > (*bins)[i - 1]) || !std::isfinite((*bins)[i]))
        return fail("mach_bins / altitude_bins_m: edges must be finite and increasing");
  }
  for (const std::string& c : outputs)
    if (!FindAeroOutput(c)) return fail("outputs: '" + c + "' is not a fitted channel");
  return true;
}

ValidateSummary RunValidate(const ValidateOptions& options, const Aircraft& aircraft) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("validate options", error, "Fix the option");
  if (options.maneuvers.empty())
    throw InputError("validate options: maneuvers", "no maneuver artifacts given",
                     "List the maneuver artifacts written by ingest");
  CalibratedManeuvers in = LoadCalibratedManeuvers(options.maneuvers, options.calibration);
  ValidateSummary s = RunValidateOnManeuvers(options, aircraft, std::move(in.maneuvers),
                                             std::move(in.inputs), in.calibration);
  s.outcome.items += in.read.items - in.read.succeeded;
  s.outcome.failures.insert(s.outcome.failures.begin(), in.read.failures.begin(),
                            in.read.failures.end());
  if (!s.outcome.ok()) s.termination = ValidateTermination::kSomeFailed;
  return s;
}

ValidateSummary RunValidateOnManeuvers(const ValidateOptions& options,
                                       const Aircraft& apriori_aircraft,
                                       std::vector<Maneuver> maneuvers,
                                       std::vector<InputRecord> inputs,
                                       const std::optional<Calibration>& calibration) {
  const auto start = std::chrono::steady_clock::now();
  std::string error;
  if (!options.IsValid(&error)) throw InputError("validate options", error, "Fix the option");
  if (options.model.empty())
    throw InputError("validate options: model", "no model artifact given",
                     "Give the identified model artifact written by aeroid-estimate");
  const ModelArtifact identified = ReadModelArtifact(options.model);
  EstimationSetup setup = ReadEstimationSetup(options.model);
  AeroProblemConfig config = setup.config;
  if (!options.outputs.empty()) config.outputs = options.outputs;
  if (!options.prediction.empty()) config.prediction = options.prediction;
  ValidateAeroProblemConfig(config, options.model + " (its estimation options)");

  std::vector<ModelSetup> models;
  {
    ModelSetup apriori = ModelFromArtifact(identified, "a priori");
    std::vector<double> zero(apriori.model.parameter_count(), 0.0);
    apriori.model.SetParameterValues(zero);
    apriori.engine_scale = apriori_aircraft.engine_scale;
    apriori.source.clear();
    apriori.locals.clear();
    models.push_back(std::move(apriori));
  }
  models.push_back(ModelFromArtifact(identified, "identified"));
  inputs.insert(inputs.begin(), {options.model, Sha256OfFile(options.model), "model"});
  for (const std::string& path : options.compare_models) {
    models.push_back(ModelFromArtifact(ReadModelArtifact(path), Stem(path)));
    inputs.push_back({path, Sha256OfFile(path), "compare_model"});
  }

  ValidateSummary s;
  for (const ModelSetup& m : models) {
    s.models.push_back(m.name);
    s.model_sources.push_back(m.source);
  }
  // Channels: the fitted ones any maneuver has.
  for (const std::string& c : config.outputs) {
    const bool any = std::any_of(maneuvers.begin(), maneuvers.end(),
                                 [&](const Maneuver& m) { return m.has(c); });
    if (!any) continue;
    s.channels.push_back(c);
    const auto info = FindChannel(c);
    s.units.push_back(info ? std::string(info->unit) : "1");
  }
  const std::map<std::string, double> weights = Weights(maneuvers, config, calibration);
  for (const std::string& c : s.channels) s.weights.push_back(weights.at(c));

  // Held out: neither the file (SHA-256) nor the id was in the estimation.
  std::vector<std::string> maneuver_sha;
  for (const InputRecord& r : inputs)
    if (r.role == "maneuver") maneuver_sha.push_back(r.sha256);
  const std::set<std::string> training_ids(identified.maneuvers.begin(),
                                           identified.maneuvers.end());
  std::vector<std::vector<FilterData>> data(models.size());
  std::vector<int> rows;
  std::set<std::string> ids;
  for (size_t k = 0; k < maneuvers.size(); ++k) {
    const Maneuver& m = maneuvers[k];
    ++s.outcome.items;
    try {
      if (!ids.insert(m.info.id).second)
        throw InputError("maneuver " + m.info.id, "id appears twice", "Give unique ids");
      std::vector<FilterData> per_model;
      for (const ModelSetup& setup_k : models) {
        Aircraft a =
            WithIncrement(apriori_aircraft, setup_k.model, setup_k.model.parameter_values());
        a.increment = BoundModel{};
        per_model.push_back(MakeFilterData(m, a, config, weights));
      }
      const bool sha_used = k < maneuver_sha.size() && setup.maneuver_sha256.count(maneuver_sha[k]);
      const bool held_out = !sha_used && !training_ids.count(m.info.id);
      for (size_t j = 0; j < models.size(); ++j) data[j].push_back(std::move(per_model[j]));
      rows.push_back(static_cast<int>(s.maneuvers.size()));
      s.maneuvers.push_back(Describe(m, s.channels, options, held_out));
      ++(held_out ? s.held_out : s.training);
      ++s.outcome.succeeded;
    } catch (const InputError& e) {
      s.outcome.failures.push_back({m.info.id, e.what()});
    }
  }
  if (s.maneuvers.empty())
    throw InputError("validate", "no usable maneuver", "See the failures: " + s.outcome.Report());
  {
    Progress progress("validate: simulating",
                      static_cast<int64_t>(models.size() * s.maneuvers.size()), "simulations");
    for (size_t j = 0; j < models.size(); ++j)
      SimulateModel(apriori_aircraft, models[j], config, data[j], rows, s.channels, s.weights,
                    options, &progress, &s.maneuvers);
  }

  ComputeGroupTotals(options, &s);
  FindWorseChannels(&s);
  if (!s.outcome.ok()) s.termination = ValidateTermination::kSomeFailed;
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!options.output.empty()) {
    WriteValidationArtifact(options.output, s,
                            Provenance{"validate", inputs, ResultOptions(OptionFields(options))});
    s.artifact = options.output;
  }
  if (!options.report.empty()) {
    WriteValidationReport(options, s, apriori_aircraft, identified, calibration);
    s.report = options.report + "/index.html";
  }
  return s;
}

}  // namespace aeroid
