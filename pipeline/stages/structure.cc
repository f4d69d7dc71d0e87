// The structure stage: options, linearisation point, candidate groups per
// coefficient equation, the search, the analyst's sizes, the artifact.
#include "stages/structure.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>

#include <fmt/format.h>

#include "core/error.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/sha256.h"
#include "estimation/calibration.h"
#include "estimation/exciting_samples.h"
#include "estimation/increment_binding.h"
#include "estimation/model_artifact.h"
#include "estimation/multi_maneuver_lm.h"
#include "estimation/structure_artifact.h"
#include "io/maneuver_artifact.h"
#include "io/output_check.h"
#include "io/provenance.h"
#include "model/model_structure.h"
#include "stages/calibrated_maneuvers.h"

namespace aeroid {
namespace {

AeroProblemConfig ProblemConfig(const StructureOptions& o) { return o.SharedProblemConfig(); }

std::string CoefficientList() {
  std::string s;
  for (int c = 0; c < kCoefficientCount; ++c)
    s += (c ? ", " : "") + std::string(CoefficientName(static_cast<Coefficient>(c)));
  return s;
}

// "CL=4" -> ("CL", 4); false if malformed.
bool ParseSize(const std::string& text, std::string* name, int* size) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) return false;
  *name = text.substr(0, eq);
  const std::string number = text.substr(eq + 1);
  if (number.find_first_not_of("0123456789") != std::string::npos || number.size() > 6)
    return false;
  *size = std::stoi(number);
  return FindCoefficient(*name).has_value();
}

// The analyst's size for one equation replaces the criterion's choice.
void OverruleSize(const StructureOptions& options, EquationSelection* e) {
  for (const std::string& text : options.sizes) {
    std::string name;
    int size = 0;
    ParseSize(text, &name, &size);
    if (name != e->name) continue;
    const int largest = static_cast<int>(e->choice.rows.size()) - 1;
    if (size > largest)
      throw InputError("structure options: sizes",
                       fmt::format("'{}' asks for {} terms but {} "
                                   "has best subsets of 0..{} only",
                                   text, size, name, largest),
                       "Give a size within that range");
    const std::string criteria = e->choice.reason;
    e->choice.recommended_size = size;
    e->choice.criterion = "analyst";
    e->choice.reason =
        fmt::format("set by the analyst (option sizes: {}); the criteria said: {}", text, criteria);
    if (!e->choice.rows[size].proven_optimal)
      e->choice.reason += " (that size is best found, not proven optimal)";
  }
}

// Linearisation point from a model artifact: knot values by name, K_e, and
// each maneuver's locals by id when the artifact has the same local layout.
void TakeModelArtifact(const ModelArtifact& ma, IncrementModel* model, double* engine_scale) {
  std::vector<double> values = model->parameter_values();
  int matched = 0;
  for (size_t i = 0; i < ma.parameter_names.size(); ++i)
    if (const auto j = model->FindParameter(ma.parameter_names[i])) {
      values[*j] = ma.parameter_values[static_cast<Eigen::Index>(i)];
      ++matched;
    }
  if (matched == 0 && model->parameter_count() > 0)
    throw InputError(ma.path, "shares no increment parameter with the model structure",
                     "Give the model artifact estimated with this structure, or none");
  model->SetParameterValues(values);
  *engine_scale = ma.engine_scale;
}

}  // namespace

bool StructureOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (structure.empty()) return fail("structure: give the model structure TOML file");
  if (!(tau_s > 0.0)) return fail("tau_s must be > 0 (inf for output error)");
  if (!IsValidShared(error)) return false;
  std::set<std::string> seen;
  for (const std::string& e : equations) {
    if (!FindCoefficient(e))
      return fail("equations: unknown equation '" + e + "' (known: " + CoefficientList() + ")");
    if (!seen.insert(e).second) return fail("equations: '" + e + "' is listed twice");
  }
  seen.clear();
  for (const std::string& s : sizes) {
    std::string name;
    int size = 0;
    if (!ParseSize(s, &name, &size))
      return fail("sizes: '" + s + "' is not EQUATION=SIZE with EQUATION one of " +
                  CoefficientList() + " and SIZE >= 0");
    if (!equations.empty() &&
        std::find(equations.begin(), equations.end(), name) == equations.end())
      return fail("sizes: '" + s + "' names an equation that is not searched");
    if (!seen.insert(name).second) return fail("sizes: '" + name + "' is given twice");
  }
  if (num_threads < 0) return fail("num_threads must be >= 0");
  if (fit_iterations < 0 || fit_iterations > 1000) return fail("fit_iterations must be in 0..1000");
  if (!(fit_tolerance > 0.0 && fit_tolerance < 1.0)) return fail("fit_tolerance must be in (0, 1)");
  if (!Selection().IsValid(error)) return false;
  try {
    ValidateAeroProblemConfig(ProblemConfig(*this), "structure options");
  } catch (const InputError& e) {
    return fail(e.what());
  }
  return true;
}

SubsetSelectionOptions StructureOptions::Selection() const {
  SubsetSelectionOptions s;
  s.search.max_size = max_size;
  s.search.num_best = num_best;
  s.search.time_budget_s = time_budget_s;
  s.search.dependence_tolerance = dependence_tolerance;
  // The search's size windows run on up to two threads (a completed search
  // gives the same subsets on any number).
  s.search.search_threads = std::clamp(ResolveThreadCount(num_threads), 1, 64);
  s.size.recommend = recommend;
  s.size.colored_t_min = colored_t_min;
  s.size.cv_one_standard_error = cv_one_standard_error;
  s.size.num_threads = num_threads;
  s.hold_other_equations_in_model = hold_other_equations_in_model;
  s.min_excitation = min_excitation;
  return s;
}

StructureOptions SecondStructureOptions(StructureOptions first, const std::string& first_model,
                                        const std::string& calibration, const std::string& output) {
  first.model = first_model;
  first.fit_iterations = std::min(first.fit_iterations, kSecondStructureFitIterations);
  first.calibration = calibration;
  first.output = output;
  return first;
}

StructureSummary RunStructure(const StructureOptions& options, const Aircraft& aircraft) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("structure options", error, "Fix the option");
  // Before any work: a result that cannot be saved fails now, not after the search.
  if (!options.output.empty())
    CheckOutputFile(options.output, "output", std::filesystem::file_time_type::clock::now());
  if (options.maneuvers.empty())
    throw InputError("structure options: maneuvers", "no maneuver artifacts given",
                     "List the maneuver artifacts written by ingest");
  const CalibrationUse use =
      options.sensor_model == "cg" ? CalibrationUse{} : CalibrationUse{false, false};
  CalibratedManeuvers in = LoadCalibratedManeuvers(options.maneuvers, options.calibration, use);
  const BatchOutcome& read = in.read;
  if (in.maneuvers.empty())
    throw InputError("structure", "no maneuver artifact could be read",
                     "See the failures: " + read.Report());
  StructureOptions run = options;
  if (in.calibration && run.sensor_model == "instruments" && run.air_data_delays_s.empty()) {
    // (A turbulent calibration's own delays are late, and none is used.)
    const std::array<double, 3> d = AirDataDelays(*in.calibration);
    run.air_data_delays_s.assign(d.begin(), d.end());
  }
  if (run.velocity_tau_s == 0.0)
    run.velocity_tau_s =
        VelocityTauForManeuvers(in.calibration ? &*in.calibration : nullptr, in.maneuvers);
  StructureSummary s = RunStructureOnManeuvers(run, aircraft, std::move(in.maneuvers), in.inputs,
                                               in.calibration ? &*in.calibration : nullptr);
  s.outcome.items += static_cast<int>(read.failures.size());
  s.outcome.failures.insert(s.outcome.failures.begin(), read.failures.begin(), read.failures.end());
  return s;
}

namespace {

// An excitation share at or below this is no information (rounding).
constexpr double kNoInformationShare = 1e-12;

// The knots beyond the flown envelope of every term that has a knot in
// `chosen`, where the search or the excitation rule left them out (but not
// the dependence test, nor a knot without information):
// StructureOptions::keep_knots_beyond_envelope.
// `envelope` receives the envelope's text.
std::vector<int> KnotsToKeepBeyondEnvelope(const AeroProblem& problem,
                                           const StructureOptions& options,
                                           const std::vector<CandidateGroup>& groups,
                                           const std::vector<EquationSelection>& equations,
                                           const std::vector<int>& chosen, std::string* envelope) {
  const IncrementModel& m = problem.model();
  const FlownEnvelope e =
      FindFlownEnvelope(problem, options.envelope_tail_share, options.num_threads);
  *envelope = e.Text();
  const std::vector<bool> beyond = KnotsBeyondEnvelope(m, e);
  const std::set<int> in(chosen.begin(), chosen.end());
  std::set<int> kept_terms;
  for (int j : chosen)
    if (j < m.parameter_count()) kept_terms.insert(m.parameter_term(j));
  auto listed = [](const std::vector<int>& v, int j) {
    return std::find(v.begin(), v.end(), j) != v.end();
  };
  // A knot the excitation rule left out is kept too (its small share is what
  // being beyond the envelope means; held at zero it bends the spline as
  // much), unless the data hold nothing of it at all.
  auto no_information = [](const EquationSelection& e, int j) {
    for (size_t i = 0; i < e.not_excited.size(); ++i)
      if (e.not_excited[i] == j) return !(e.not_excited_share[i] > kNoInformationShare);
    return false;
  };
  std::vector<int> keep;
  for (const CandidateGroup& g : groups) {
    const auto sel = std::find_if(equations.begin(), equations.end(),
                                  [&](const EquationSelection& x) { return x.name == g.name; });
    for (int j : g.columns) {
      if (!beyond[j] || in.count(j) || !kept_terms.count(m.parameter_term(j))) continue;
      if (sel != equations.end() && (no_information(*sel, j) || listed(sel->dependent, j)))
        continue;
      keep.push_back(j);
    }
  }
  std::sort(keep.begin(), keep.end());
  return keep;
}

}  // namespace

StructureSummary RunStructureOnManeuvers(const StructureOptions& options,
                                         const Aircraft& apriori_aircraft,
                                         std::vector<Maneuver> maneuvers,
                                         std::vector<InputRecord> inputs,
                                         const Calibration* calibration) {
  const auto start = std::chrono::steady_clock::now();
  std::string error;
  if (!options.IsValid(&error)) throw InputError("structure options", error, "Fix the option");
  if (!options.output.empty())
    CheckOutputFile(options.output, "output", std::filesystem::file_time_type::clock::now());
  IncrementModel model = LoadModelStructure(options.structure);
  inputs.insert(inputs.begin(), {options.structure, Sha256OfFile(options.structure), "structure"});
  const std::vector<InputRecord> aircraft_inputs = AircraftConfigInputs(apriori_aircraft.source);
  inputs.insert(inputs.begin(), aircraft_inputs.begin(), aircraft_inputs.end());
  std::vector<int> all(model.parameter_count());
  for (int j = 0; j < model.parameter_count(); ++j) all[j] = j;
  model.SetFreeSet(all);  // every knot of every term is a candidate
  StructureSummary s;
  s.linearisation_point = "start values of " + options.structure;
  double engine_scale = apriori_aircraft.engine_scale;
  ModelArtifact point;
  if (!options.model.empty()) {
    point = ReadModelArtifact(options.model);
    TakeModelArtifact(point, &model, &engine_scale);
    inputs.push_back({options.model, Sha256OfFile(options.model), "model"});
    s.linearisation_point = "estimates of " + options.model;
  }
  Aircraft aircraft = WithIncrement(apriori_aircraft, model, model.parameter_values());
  aircraft.increment = BoundModel{};
  aircraft.engine_scale = engine_scale;

  AeroProblemConfig config = ProblemConfig(options);
  if (calibration && options.calibration_uncertainty && options.sensor_model == "instruments")
    for (const Eigen::VectorXd& c : CalibrationCovarianceFactors(*calibration))
      config.calibration_perturbations.push_back(PerturbationOfCalibration(*calibration, c));
  std::map<std::string, double> given;
  for (size_t i = 0; i < options.noise_channels.size(); ++i)
    given[options.noise_channels[i]] = options.noise_rms[i];
  const std::map<std::string, double> weights = ChannelWeights(maneuvers, config, given);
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
    throw InputError("structure", "no usable maneuver", "See the failures: " + s.outcome.Report());

  s.unmodelled_controls = FindUnmodelledControls(model, apriori_aircraft, maneuvers);
  AeroProblem problem(aircraft, std::move(model), std::move(data), config);
  problem.SetTau(options.tau_s);
  MultiManeuverEstimate at = problem.InitialEstimate();
  if (!options.model.empty() && point.local_names == problem.LocalNames())
    for (int k = 0; k < problem.num_maneuvers(); ++k)
      for (size_t i = 0; i < point.maneuvers.size(); ++i)
        if (point.maneuvers[i] == problem.data(k).id)
          at.local[k] = point.local_values.row(static_cast<Eigen::Index>(i)).transpose();
  if (options.fit_iterations > 0) {
    LmOptions lm;
    lm.max_iterations = options.fit_iterations;
    lm.function_tolerance = options.fit_tolerance;
    lm.num_threads = options.num_threads;
    // Progress: a line after each LM iteration, as the estimate stage's.
    const auto fit_start = std::chrono::steady_clock::now();
    lm.on_iteration = [&](const LmIteration& it) {
      ProgressLine(fmt::format(
          "structure: fit with every candidate free, iteration {} of at most {}: cost {:.6g}, "
          "damping {:.2g} ({:.1f} s)",
          it.iteration, lm.max_iterations, it.cost, it.lambda,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - fit_start).count()));
    };
    const LmSummary fit = SolveMultiManeuver(problem, lm, &at);
    s.start_cost = fit.initial_cost;
    s.fit_iterations = fit.iterations;
    s.linearisation_point +=
        fmt::format(" after {} LM iterations with every candidate free (from cost {:.6g})",
                    fit.iterations, fit.initial_cost);
  }

  LinearisedArchive lin = LineariseArchive(problem, at, options.num_threads);
  s.outcome.succeeded -= static_cast<int>(lin.outcome.failures.size());
  s.outcome.failures.insert(s.outcome.failures.end(), lin.outcome.failures.begin(),
                            lin.outcome.failures.end());
  if (lin.maneuvers.empty())
    throw InputError("structure", "no maneuver could be linearised",
                     "See the failures: " + s.outcome.Report());
  s.maneuvers = static_cast<int>(lin.maneuvers.size());
  s.cost = lin.cost;

  // Columns: the increment parameters (all free, model order), then K_e and
  // the instrument biases (forced in).
  const IncrementModel& m = problem.model();
  const std::vector<std::string> names = problem.GlobalNames();
  const int num_increment = m.parameter_count();
  std::vector<std::string> column_equations(names.size(), "forced");
  std::vector<CandidateGroup> groups;
  std::vector<int> forced;
  for (int c = 0; c < kCoefficientCount; ++c) {
    const std::string name(CoefficientName(static_cast<Coefficient>(c)));
    CandidateGroup g{name, {}, {}};
    for (int j = 0; j < num_increment; ++j)
      if (static_cast<int>(m.parameter_coefficient(j)) == c) {
        g.columns.push_back(j);
        g.terms.push_back(m.parameter_term(j));
      }
    if (g.columns.empty()) continue;
    const bool searched = options.equations.empty() ||
                          std::find(options.equations.begin(), options.equations.end(), name) !=
                              options.equations.end();
    if (!searched) {
      forced.insert(forced.end(), g.columns.begin(), g.columns.end());
      continue;
    }
    for (int j : g.columns) column_equations[j] = name;
    s.candidates += static_cast<int>(g.columns.size());
    groups.push_back(std::move(g));
  }
  for (int j = num_increment; j < static_cast<int>(names.size()); ++j) forced.push_back(j);
  if (groups.empty())
    throw InputError(options.structure, "has no parameter in the equations searched",
                     "Add terms to the structure or search other equations");
  for (const std::string& text : options.sizes) {
    const std::string name = text.substr(0, text.find('='));
    if (std::none_of(groups.begin(), groups.end(), [&](const auto& g) { return g.name == name; }))
      throw InputError("structure options: sizes", "'" + text + "' names an equation without terms",
                       "Give sizes only for equations the structure has terms in");
  }

  SubsetSelectionOptions selection = options.Selection();
  selection.size.residual_autocorrelation = lin.residual_autocorrelation;
  const Eigen::MatrixXd middle = lin.colored_middle + lin.calibration_middle;
  s.selection = SelectSubsets(lin.maneuvers, names, groups, forced, selection, middle);
  std::vector<int> chosen;
  for (EquationSelection& e : s.selection.equations) {
    OverruleSize(options, &e);
    const int k = e.choice.recommended_size;
    if (k >= 0 && !e.search.sizes[k].best.empty())
      chosen.insert(chosen.end(), e.search.sizes[k].best.front().columns.begin(),
                    e.search.sizes[k].best.front().columns.end());
  }
  for (int j : forced)
    if (j < num_increment) chosen.push_back(j);
  if (options.keep_knots_beyond_envelope)
    for (int j : KnotsToKeepBeyondEnvelope(problem, options, groups, s.selection.equations, chosen,
                                           &s.envelope)) {
      chosen.push_back(j);
      s.kept_beyond_envelope.push_back(names[j]);
    }
  std::sort(chosen.begin(), chosen.end());
  for (int j : chosen) s.selected.push_back(names[j]);
  if (options.whole_problem) {
    CandidateGroup whole{"all", {}, {}};
    for (const auto& g : groups) {
      whole.columns.insert(whole.columns.end(), g.columns.begin(), g.columns.end());
      whole.terms.insert(whole.terms.end(), g.terms.begin(), g.terms.end());
    }
    SubsetSelectionSummary w =
        SelectSubsets(lin.maneuvers, names, {whole}, forced, selection, middle);
    s.selection.all_proven = s.selection.all_proven && w.all_proven;
    s.selection.equations.push_back(std::move(w.equations.front()));
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  s.selection.seconds = s.seconds;

  if (!options.output.empty()) {
    StructureArtifact a;
    a.aircraft_name = apriori_aircraft.name;
    a.aircraft_source = apriori_aircraft.source;
    a.structure_toml = WriteModelStructureToml(m);
    a.linearisation_point = s.linearisation_point;
    a.tau_s = options.tau_s;
    a.cost = s.cost;
    a.maneuvers = s.maneuvers;
    a.column_names = names;
    a.column_equations = column_equations;
    a.equations = s.selection.equations;
    a.selected = s.selected;
    a.envelope = s.envelope;
    a.kept_beyond_envelope = s.kept_beyond_envelope;
    for (const EquationSelection& e : a.equations) a.report += e.Table() + "\n";
    // A write that fails now (disk full) must not lose the search: the
    // summary carries the result and says the artifact is missing.
    try {
      WriteStructureArtifact(
          options.output, a,
          Provenance{"structure", std::move(inputs), ResultOptions(OptionFields(options))});
      s.artifact = options.output;
    } catch (const InputError& e) {
      s.outcome.output_failures.push_back({options.output, e.what()});
    }
  }
  return s;
}

}  // namespace aeroid
