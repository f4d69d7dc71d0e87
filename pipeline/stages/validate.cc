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
#include "estimation/noise_level.h"
#include "io/artifact.h"
#include "io/maneuver_artifact.h"
#include "io/options_toml.h"
#include "model/atmosphere.h"
#include "model/model_structure.h"
#include "stages/calibrated_maneuvers.h"
#include "stages/estimate.h"
#include "stages/model_delays.h"
#include "stages/validate_internal.h"

namespace aeroid {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

EstimationSetup ReadEstimationSetup(const std::string& path) {
  EstimationSetup s;
  const Provenance p = ArtifactReader(path, kModelSchema, kModelSchemaVersion).ReadProvenance();
  for (const InputRecord& in : p.inputs)
    if (in.role == "maneuver") s.maneuver_sha256.insert(in.sha256);
  // The estimation's own options, read field by field as the estimate stage
  // declares them, and posed by its own function: the same outputs, initial
  // values, clamped states, prediction, input interpolation, sensor model
  // and delays.
  const EstimateOptions o = EstimateOptionsOfModel(p, path);
  s.config = EstimateProblemConfig(o);
  s.config.estimate_engine_scale = false;  // K_e is the model's, not estimated here
  return s;
}

ModelSetup ModelFromArtifact(const ModelArtifact& a, const std::string& name) {
  ModelSetup m{
      name, a.path, LoadModelStructureString(a.structure_toml, a.path), a.engine_scale, {}};
  if (!(a.engine_scale > 0.0) || !std::isfinite(a.engine_scale))
    throw InputError(ArtifactWhere(a.path, "/engine"), "K_e is not a positive number",
                     "Run the estimate stage again");
  for (size_t k = 0; k < a.maneuvers.size(); ++k)
    if (a.local_values.cols() > 0) m.locals[a.maneuvers[k]] = a.local_values.row(k).transpose();
  for (size_t k = 0; k < a.estimate_names.size(); ++k)
    if (a.estimate_names[k].starts_with("delay.") || a.estimate_names[k].starts_with("bias."))
      m.instruments[a.estimate_names[k]] = a.estimate_values[k];
  return m;
}

std::string Stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

double MeanOf(const Maneuver& m, const char* channel) {
  if (!m.has(channel)) return kNaN;
  double sum = 0.0;
  int n = 0;
  for (double v : m.at(channel))
    if (std::isfinite(v)) sum += v, ++n;
  return n > 0 ? sum / n : kNaN;
}

// What a part records of a maneuver: rows per `channels` (all the fitted
// ones), NaN where absent; the bins are the assembly's.
ManeuverValidation Describe(const Maneuver& m, const std::vector<std::string>& channels,
                            bool held_out) {
  ManeuverValidation v;
  v.id = m.info.id;
  v.type = m.info.maneuver_type.empty() ? "unknown" : m.info.maneuver_type;
  v.held_out = held_out;
  v.mach = m.info.mach ? *m.info.mach : MeanOf(m, "mach");
  v.altitude = m.info.altitude ? *m.info.altitude : MeanOf(m, "altitude");
  // No Mach recorded: the mean airspeed over the standard day's speed of sound.
  if (std::isnan(v.mach) && std::isfinite(v.altitude))
    v.mach = MeanOf(m, "airspeed") / StandardAtmosphere(v.altitude).speed_of_sound;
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


}  // namespace

ValidationContext PrepareValidation(const ValidateOptions& options, const Aircraft& apriori_aircraft,
                const std::optional<Calibration>& calibration) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("validate options", error, "Fix the option");
  if (options.model.empty())
    throw InputError("validate options: model", "no model artifact given",
                     "Give the identified model artifact written by aeroid-estimate");
  ValidationContext c{ReadModelArtifact(options.model), ReadEstimationSetup(options.model), {}, {}, {}, {}};
  c.config = c.setup.config;
  if (!options.outputs.empty()) c.config.outputs = options.outputs;
  if (!options.prediction.empty()) c.config.prediction = options.prediction;
  ValidateAeroProblemConfig(c.config, options.model + " (its estimation options)");
  ModelSetup apriori = ModelFromArtifact(c.identified, "a priori");
  std::vector<double> zero(apriori.model.parameter_count(), 0.0);
  apriori.model.SetParameterValues(zero);
  apriori.engine_scale = apriori_aircraft.engine_scale;
  apriori.source.clear();
  apriori.locals.clear();  // its instruments stay the identified model's
  c.models.push_back(std::move(apriori));
  c.models.push_back(ModelFromArtifact(c.identified, "identified"));
  c.model_inputs.push_back({options.model, Sha256OfFile(options.model), "model"});
  for (const std::string& path : options.compare_models) {
    c.models.push_back(ModelFromArtifact(ReadModelArtifact(path), Stem(path)));
    if (c.models.back().instruments.empty()) c.models.back().instruments = c.models[1].instruments;
    c.model_inputs.push_back({path, Sha256OfFile(path), "compare_model"});
  }
  // Calibration noise levels of the kinematic mode's outputs are the
  // weights W_j, as the estimate stage takes them; the rest from the data.
  if (calibration)
    for (int j = 0; j < kKinOutputs; ++j)
      if (calibration->output_noise[j] > 0.0 && std::isfinite(calibration->output_noise[j]))
        c.given_weights[kKinOutputChannels[j]] = calibration->output_noise[j];
  return c;
}

// Simulates one maneuver with every model in output error (tau = infinity).
// The simulated outputs do not depend on the weights W_j (no filter
// correction at tau = infinity; they only scale the residuals), so the
// maneuver's own levels serve here and the assembly weighs with the pooled ones.
ValidationPart SimulateManeuver(const ValidationContext& c, const Aircraft& apriori, const Maneuver& m,
                                const InputRecord& input, const ValidateOptions& o) {
  ValidationPart part;
  part.path = input.path;
  part.read = true;
  part.input = input;
  part.channels = c.config.outputs;
  for (const std::string& ch : part.channels) {
    part.has.push_back(m.has(ch) ? 1 : 0);
    part.noise.push_back(m.has(ch) ? EstimateNoiseRms(m.at(ch)) : kNaN);
  }
  try {
    const std::map<std::string, double> weights = ChannelWeights({m}, c.config, c.given_weights);
    std::vector<FilterData> data;
    std::vector<Aircraft> aircraft;
    for (const ModelSetup& setup : c.models) {
      Aircraft a = WithIncrement(apriori, setup.model, setup.model.parameter_values());
      a.increment = BoundModel{};
      a.engine_scale = setup.engine_scale;
      data.push_back(MakeFilterData(m, a, c.config, weights));
      aircraft.push_back(std::move(a));
    }
    const bool held_out =
        !c.setup.maneuver_sha256.count(input.sha256) &&
        std::find(c.identified.maneuvers.begin(), c.identified.maneuvers.end(), m.info.id) ==
            c.identified.maneuvers.end();
    part.validation = Describe(m, part.channels, held_out);
    part.validation.runs.resize(c.models.size());
    ParallelFor(static_cast<int>(c.models.size()), o.num_threads, [&](int j) {
      ModelRun& run = part.validation.runs[j];
      AeroProblem problem(aircraft[j], c.models[j].model, {data[j]}, c.config);
      problem.SetTau(std::numeric_limits<double>::infinity());
      MultiManeuverEstimate estimate = problem.InitialEstimate();
      const auto it = c.models[j].locals.find(problem.data(0).id);
      if (it != c.models[j].locals.end() && it->second.size() == estimate.local[0].size())
        estimate.local[0] = it->second;
      const std::vector<std::string> names = problem.GlobalNames();
      for (size_t g = 0; g < names.size(); ++g)
        if (const auto v = c.models[j].instruments.find(names[g]);
            v != c.models[j].instruments.end())
          estimate.global[static_cast<Eigen::Index>(g)] = v->second;
      ManeuverResiduals r;
      FilterTrace trace;
      run.diverged = !problem.Simulate(0, estimate, &r, &trace);
      if (run.diverged) return;
      const int n = static_cast<int>(part.validation.time.size());
      run.simulated.setConstant(static_cast<Eigen::Index>(part.channels.size()), n, kNaN);
      for (size_t ch = 0; ch < part.channels.size(); ++ch) {
        const int row = static_cast<int>(*FindAeroOutput(part.channels[ch]));
        run.simulated.row(ch) = trace.outputs.row(row).head(n);
      }
    });
  } catch (const InputError& e) {
    part.failure = ItemFailure{m.info.id, e.what()};
    part.validation = {};
  }
  return part;
}

std::optional<Calibration> ReadCalibrationIfAny(const std::string& path,
                                                std::vector<InputRecord>* inputs) {
  if (path.empty()) return std::nullopt;
  inputs->push_back({path, Sha256OfFile(path), "calibration"});
  return ReadCalibrationArtifact(path);
}

bool ValidateOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (whiteness_lags < 1) return fail("whiteness_lags must be >= 1");
  if (report_max_points < 50) return fail("report_max_points must be >= 50");
  if (!prediction.empty() && prediction != "euler" && prediction != "heun" && prediction != "rk4")
    return fail("prediction must be euler, heun, rk4 or \"\" (the model's)");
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

ValidateOptions ValidatePartOptions(const ValidateOptions& options, const std::string& maneuver) {
  ValidateOptions o = options;
  const ValidateOptions defaults;
  o.maneuvers = {maneuver};
  o.structure = defaults.structure;
  o.report = defaults.report;
  o.plotly_js = defaults.plotly_js;
  o.whiteness_lags = defaults.whiteness_lags;
  o.mach_bins = defaults.mach_bins;
  o.altitude_bins_m = defaults.altitude_bins_m;
  o.report_max_points = defaults.report_max_points;
  return o;
}

ValidateSummary RunValidate(const ValidateOptions& options, const Aircraft& aircraft) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("validate options", error, "Fix the option");
  if (options.maneuvers.empty())
    throw InputError("validate options: maneuvers", "no maneuver artifacts given",
                     "List the maneuver artifacts written by ingest");
  CalibratedManeuvers in = LoadCalibratedManeuvers(options.maneuvers, options.calibration);
  const auto start = std::chrono::steady_clock::now();
  const ValidationContext c = PrepareValidation(options, aircraft, in.calibration);
  // The maneuvers that could not be read, in their place.
  std::vector<ValidationPart> parts(options.maneuvers.size());
  std::vector<int> read_index(options.maneuvers.size(), -1);
  {
    size_t next = 0, failed = 0;
    for (size_t k = 0; k < options.maneuvers.size(); ++k) {
      const bool unread = failed < in.read.failures.size() &&
                          in.read.failures[failed].item == options.maneuvers[k];
      if (unread) {
        parts[k].path = options.maneuvers[k];
        parts[k].failure = in.read.failures[failed++];
      } else {
        read_index[k] = static_cast<int>(next++);
      }
    }
  }
  std::vector<InputRecord> maneuver_inputs;
  for (const InputRecord& r : in.inputs)
    if (r.role == "maneuver") maneuver_inputs.push_back(r);
  if (in.maneuvers.empty())
    throw InputError("validate", "no usable maneuver", "See the failures: " + in.read.Report());
  Progress progress("validate: simulating",
                    static_cast<int64_t>(c.models.size() * in.maneuvers.size()), "simulations");
  ParallelFor(static_cast<int>(parts.size()), options.num_threads, [&](int k) {
    if (read_index[k] < 0) return;
    ValidateOptions one = options;
    one.num_threads = 1;
    parts[k] = SimulateManeuver(c, aircraft, in.maneuvers[read_index[k]],
                                maneuver_inputs[read_index[k]], one);
    progress.Advance(static_cast<int64_t>(c.models.size()));
  });
  std::vector<InputRecord> inputs;
  if (!options.calibration.empty())
    inputs.push_back({options.calibration, Sha256OfFile(options.calibration), "calibration"});
  ValidateSummary s = AssembleValidation(c, options, aircraft, std::move(parts), inputs, in.calibration);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

ValidateSummary RunValidateOnManeuvers(const ValidateOptions& options,
                                       const Aircraft& apriori_aircraft,
                                       std::vector<Maneuver> maneuvers,
                                       std::vector<InputRecord> inputs,
                                       const std::optional<Calibration>& calibration) {
  const auto start = std::chrono::steady_clock::now();
  const ValidationContext c = PrepareValidation(options, apriori_aircraft, calibration);
  std::vector<InputRecord> maneuver_inputs, other_inputs;
  for (const InputRecord& r : inputs)
    (r.role == "maneuver" ? maneuver_inputs : other_inputs).push_back(r);
  std::vector<ValidationPart> parts(maneuvers.size());
  Progress progress("validate: simulating",
                    static_cast<int64_t>(c.models.size() * maneuvers.size()), "simulations");
  ParallelFor(static_cast<int>(maneuvers.size()), options.num_threads, [&](int k) {
    ValidateOptions one = options;
    one.num_threads = 1;
    const InputRecord input = static_cast<size_t>(k) < maneuver_inputs.size()
                                  ? maneuver_inputs[k]
                                  : InputRecord{maneuvers[k].info.id, "", "maneuver"};
    parts[k] = SimulateManeuver(c, apriori_aircraft, maneuvers[k], input, one);
    progress.Advance(static_cast<int64_t>(c.models.size()));
  });
  ValidateSummary s =
      AssembleValidation(c, options, apriori_aircraft, std::move(parts), other_inputs, calibration);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

ValidationPart RunValidatePart(const ValidateOptions& options, const Aircraft& aircraft) {
  if (options.maneuvers.size() != 1)
    throw InputError("validate part: maneuvers",
                     "a part is of one maneuver, " + std::to_string(options.maneuvers.size()) +
                         " given",
                     "Give one maneuver artifact");
  std::vector<InputRecord> inputs;
  const std::optional<Calibration> calibration = ReadCalibrationIfAny(options.calibration, &inputs);
  const ValidationContext c = PrepareValidation(options, aircraft, calibration);
  ValidationPart part;
  part.path = options.maneuvers.front();
  try {
    Maneuver m = ReadManeuverArtifact(part.path);
    if (calibration) ApplyCalibration(*calibration, &m, {});
    part = SimulateManeuver(c, aircraft, m, {part.path, Sha256OfFile(part.path), "maneuver"},
                            options);
  } catch (const InputError& e) {
    part.failure = ItemFailure{part.path, e.what()};
  }
  if (!options.output.empty()) {
    inputs.insert(inputs.begin(), c.model_inputs.front());
    if (part.read) inputs.push_back(part.input);
    inputs.insert(inputs.end(), c.model_inputs.begin() + 1, c.model_inputs.end());
    std::vector<std::string> model_names;
    for (const ModelSetup& m : c.models) model_names.push_back(m.name);
    WriteValidationPart(options.output, part, model_names,
                        Provenance{"validate", inputs, ResultOptions(OptionFields(options))});
  }
  return part;
}

}  // namespace aeroid
