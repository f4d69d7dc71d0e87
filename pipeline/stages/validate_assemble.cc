// The validation's assembly from per-maneuver parts (see validate.h): the
// pooled weights, each maneuver's metrics and cost, the totals and the
// verdict, the artifact and the report. RunValidate assembles the parts it
// made in memory; RunValidateFromParts those aeroid run wrote.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>

#include "core/channels.h"
#include "core/error.h"
#include "core/parallel.h"
#include "estimation/aero_outputs.h"
#include "estimation/noise_level.h"
#include "stages/validate_internal.h"

namespace aeroid {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool IsAngleOfRotation(const std::string& channel) { return channel == "phi" || channel == "psi"; }

// W_j per fitted channel from the parts, as ChannelWeights gives them from
// the maneuvers: the calibration's, else the median of the maneuvers'
// levels, else the channel's typical level.
std::map<std::string, double> PooledWeights(const ValidationContext& c,
                                            const std::vector<ValidationPart>& parts) {
  std::map<std::string, double> w;
  for (size_t ch = 0; ch < c.config.outputs.size(); ++ch) {
    const std::string& name = c.config.outputs[ch];
    if (auto it = c.given_weights.find(name); it != c.given_weights.end()) {
      w[name] = it->second;
      continue;
    }
    std::vector<double> levels;
    for (const ValidationPart& p : parts)
      if (p.read && p.has[ch]) levels.push_back(p.noise[ch]);
    double level = 0.0;
    if (!levels.empty()) {
      std::nth_element(levels.begin(), levels.begin() + levels.size() / 2, levels.end());
      level = levels[levels.size() / 2];
    }
    const double fallback = DefaultNoiseRms(*FindAeroOutput(name));
    w[name] = level > 0.01 * fallback ? level : fallback;
  }
  return w;
}

// The metrics of one model's simulation of a maneuver, channels `rows` of the part.
void Measure(const ValidationPart& part, const std::vector<int>& rows,
             const std::vector<double>& weights, const ValidateOptions& o, ModelRun* run) {
  const ManeuverValidation& v = part.validation;
  run->channels.assign(rows.size(), ChannelMetrics{});
  if (run->diverged) {
    for (ChannelMetrics& m : run->channels) m = ComputeChannelMetrics({}, {}, 1);
    run->cost = kNaN;
    run->simulated.resize(0, 0);
    return;
  }
  const int n = static_cast<int>(v.time.size());
  Eigen::MatrixXd simulated(static_cast<Eigen::Index>(rows.size()), n);
  std::vector<double> y(n), yhat(n);
  run->cost = 0.0;
  for (size_t c = 0; c < rows.size(); ++c) {
    const std::string& channel = part.channels[rows[c]];
    for (int i = 0; i < n; ++i) {
      const double sim = run->simulated(rows[c], i);
      simulated(c, i) = sim;
      y[i] = v.measured(rows[c], i);
      // Angles that wrap are compared the short way round.
      yhat[i] = IsAngleOfRotation(channel) && std::isfinite(y[i]) ? y[i] + WrapAngle(sim - y[i])
                                                                  : sim;
    }
    run->channels[c] = ComputeChannelMetrics(y, yhat, o.whiteness_lags);
    run->cost += 0.5 * run->channels[c].sum_sq_error / (weights[c] * weights[c]);
  }
  run->simulated = std::move(simulated);
}

}  // namespace

ValidateSummary AssembleValidation(const ValidationContext& c, const ValidateOptions& options,
                                   const Aircraft& apriori, std::vector<ValidationPart> parts,
                                   std::vector<InputRecord> inputs,
                                   const std::optional<Calibration>& calibration) {
  ValidateSummary s;
  for (const ModelSetup& m : c.models) {
    s.models.push_back(m.name);
    s.model_sources.push_back(m.source);
  }
  // Channels: the fitted ones any maneuver that could be read has.
  std::vector<int> rows;
  for (size_t ch = 0; ch < c.config.outputs.size(); ++ch) {
    const bool any = std::any_of(parts.begin(), parts.end(),
                                 [&](const ValidationPart& p) { return p.read && p.has[ch]; });
    if (!any) continue;
    rows.push_back(static_cast<int>(ch));
    s.channels.push_back(c.config.outputs[ch]);
    const auto info = FindChannel(s.channels.back());
    s.units.push_back(info ? std::string(info->unit) : "1");
  }
  const std::map<std::string, double> weights = PooledWeights(c, parts);
  for (const std::string& ch : s.channels) s.weights.push_back(weights.at(ch));

  inputs.insert(inputs.begin(), c.model_inputs.front());
  std::vector<ItemFailure> read_failures, failures;
  std::vector<ValidationPart*> used;
  std::set<std::string> ids;
  for (ValidationPart& p : parts) {
    ++s.outcome.items;
    if (!p.read) {
      read_failures.push_back(*p.failure);
      continue;
    }
    inputs.push_back(p.input);
    const std::string id = p.failure ? p.failure->item : p.validation.id;
    if (!ids.insert(id).second) {
      failures.push_back(
          {id, InputError("maneuver " + id, "id appears twice", "Give unique ids").what()});
      continue;
    }
    if (p.failure) {
      failures.push_back(*p.failure);
      continue;
    }
    used.push_back(&p);
    ++s.outcome.succeeded;
  }
  inputs.insert(inputs.end(), c.model_inputs.begin() + 1, c.model_inputs.end());
  s.outcome.failures = read_failures;
  s.outcome.failures.insert(s.outcome.failures.end(), failures.begin(), failures.end());
  if (used.empty())
    throw InputError("validate", "no usable maneuver", "See the failures: " + s.outcome.Report());
  ParallelFor(static_cast<int>(used.size()), options.num_threads, [&](int k) {
    ValidationPart& p = *used[k];
    for (ModelRun& run : p.validation.runs) Measure(p, rows, s.weights, options, &run);
    Eigen::MatrixXd measured(static_cast<Eigen::Index>(rows.size()), p.validation.time.size());
    for (size_t r = 0; r < rows.size(); ++r) measured.row(r) = p.validation.measured.row(rows[r]);
    p.validation.measured = std::move(measured);
    p.validation.mach_bin = BinName(options.mach_bins, p.validation.mach, "");
    p.validation.altitude_bin = BinName(options.altitude_bins_m, p.validation.altitude, " m");
  });
  for (ValidationPart* p : used) {
    ++(p->validation.held_out ? s.held_out : s.training);
    s.maneuvers.push_back(std::move(p->validation));
  }

  ComputeGroupTotals(options, &s);
  FindWorseChannels(&s);
  FindDepartures(&s);
  if (!s.outcome.ok()) s.termination = ValidateTermination::kSomeFailed;
  if (!options.output.empty()) {
    WriteValidationArtifact(options.output, s,
                            Provenance{"validate", inputs, ResultOptions(OptionFields(options))});
    s.artifact = options.output;
  }
  if (!options.report.empty()) {
    WriteValidationReport(options, s, apriori, c.identified, calibration);
    s.report = options.report + "/index.html";
  }
  return s;
}

ValidateSummary RunValidateFromParts(const ValidateOptions& options, const Aircraft& aircraft,
                                     const std::vector<std::string>& part_paths) {
  const auto start = std::chrono::steady_clock::now();
  if (part_paths.size() != options.maneuvers.size())
    throw InputError("validate: parts",
                     std::to_string(part_paths.size()) + " parts for " +
                         std::to_string(options.maneuvers.size()) + " maneuvers",
                     "Give one part per maneuver, in the same order");
  std::vector<InputRecord> inputs;
  const std::optional<Calibration> calibration = ReadCalibrationIfAny(options.calibration, &inputs);
  const ValidationContext c = PrepareValidation(options, aircraft, calibration);
  std::vector<std::string> model_names;
  for (const ModelSetup& m : c.models) model_names.push_back(m.name);
  std::vector<ValidationPart> parts;
  for (size_t k = 0; k < part_paths.size(); ++k) {
    std::vector<InputRecord> made_from;  // the part's model, calibration and compared models
    parts.push_back(ReadValidationPart(part_paths[k], model_names, &made_from));
    const std::string where = part_paths[k];
    const std::string redo = "Make the part again (aeroid run makes it when it is stale)";
    if (parts.back().path != options.maneuvers[k])
      throw InputError(where, "is the part of " + parts.back().path + ", not of " +
                                  options.maneuvers[k], redo);
    std::vector<InputRecord> expected = inputs;
    expected.insert(expected.begin(), c.model_inputs.front());
    expected.insert(expected.end(), c.model_inputs.begin() + 1, c.model_inputs.end());
    bool same = made_from.size() == expected.size();
    for (size_t i = 0; same && i < expected.size(); ++i)
      same = made_from[i].path == expected[i].path && made_from[i].sha256 == expected[i].sha256 &&
             made_from[i].role == expected[i].role;
    if (!same)
      throw InputError(where, "was made with another model, calibration or compared model", redo);
    if (parts.back().channels != c.config.outputs)
      throw InputError(where, "was made for other fitted channels", redo);
  }
  ValidateSummary s = AssembleValidation(c, options, aircraft, std::move(parts), inputs, calibration);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace aeroid
