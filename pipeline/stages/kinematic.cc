// The kinematic stage (see kinematic.h): data -> layout -> alternate LM fits
// of the instrument parameters with noise-likelihood updates -> statistics,
// flags, calibration artifact.
#include "stages/kinematic.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "core/error.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/sha256.h"
#include "estimation/kinematic_data.h"
#include "estimation/kinematic_noise.h"
#include "estimation/kinematic_problem.h"
#include "io/maneuver_artifact.h"
#include "io/output_check.h"
#include "io/provenance.h"
#include "stages/model_delays.h"

namespace aeroid {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? kNaN : v[v.size() / 2];
}

// Innovation rms per channel of maneuver k (NaN where not fitted), its cost and residual count.
struct Fit {
  std::array<double, kKinOutputs> rms{}, sum2{};
  std::array<int, kKinOutputs> count{};
  double cost = 0.0;
  int residuals = 0;
  bool ok = false;
};
Fit FitOf(const KinematicProblem& p, int k, KinematicFilterOutput<double>* out) {
  Fit f;
  f.rms.fill(kNaN);
  f.ok = p.RunFilter(k, true, out);
  if (!f.ok) return f;
  for (int j : p.channels(k)) {
    if (j >= kKinOutputs) continue;  // a force pseudo-measurement, not an instrument
    for (int i = 0; i < out->variance.rows(); ++i) {
      if (out->variance(i, j) <= 0.0) continue;
      const double v = out->innovation(i, j);
      f.sum2[j] += v * v, ++f.count[j];
    }
    f.rms[j] = f.count[j] ? std::sqrt(f.sum2[j] / f.count[j]) : kNaN;
    f.cost += 0.5 * f.sum2[j] / (p.weights()[j] * p.weights()[j]);
    f.residuals += f.count[j];
  }
  return f;
}

// The maneuvers of the noise cycles: the n whose ids hash lowest (FNV-1a,
// ties by position), in input order. A fixed pseudo-random sample: the same
// maneuvers whatever the input order, spread over the archive's maneuver
// types and flight conditions (every k-th maneuver would pick only some types
// of an archive flown in test blocks).
std::vector<int> NoiseCycleSubset(const std::vector<KinematicData>& data, int n) {
  std::vector<std::pair<uint64_t, int>> keyed;
  for (int k = 0; k < static_cast<int>(data.size()); ++k) {
    uint64_t h = 14695981039346656037ull;
    for (const unsigned char c : data[k].id) h = (h ^ c) * 1099511628211ull;
    keyed.push_back({h, k});
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<int> pick;
  for (int i = 0; i < n; ++i) pick.push_back(keyed[i].second);
  std::sort(pick.begin(), pick.end());
  return pick;
}

// The warm start (KinematicOptions::start_calibration): the free
// instrument parameters, the free initial states of the maneuvers the
// calibration fitted (by id) and the noise levels it ended with. A maneuver
// whose filter diverges at its warm start keeps its start from the
// measurements.
void WarmStart(const std::string& path, const std::vector<KinematicData>& data, bool gusts,
               KinematicLayout* layout, KinematicNoise* noise) {
  const Calibration from = ReadCalibrationArtifact(path);
  auto usable = [](double x) { return std::isfinite(x) && x > 0.0; };
  for (int j = 0; j < kKinOutputs; ++j)
    if (usable(from.output_noise[j])) noise->output_rms[j] = from.output_noise[j];
  for (int a = 0; a < kKinInputs; ++a)
    if (usable(from.input_noise[a])) noise->input_rms[a] = from.input_noise[a];
  if (gusts)
    for (int a = 0; a < 3; ++a)
      if (usable(from.gust_rms[a])) noise->gust_rms[a] = from.gust_rms[a];
  for (int g : layout->free_global)
    if (std::isfinite(from.value[g])) layout->global[g] = from.value[g];
  std::map<std::string, const ManeuverFit*> fitted;
  for (const ManeuverFit& f : from.maneuvers)
    if (f.local.size() == kin::kNumLocal && f.local.allFinite()) fitted[f.id] = &f;
  for (size_t k = 0; k < data.size(); ++k) {
    const auto it = fitted.find(data[k].id);
    if (it == fitted.end()) continue;
    Eigen::VectorXd l = layout->local[k];
    for (int i : layout->free_local) l[i] = it->second->local[i];
    KinematicFilterOutput<double> out;
    if (RunKinematicFilter<double>(data[k], layout->global.data(), l.data(), *noise, false, &out))
      layout->local[k] = l;
  }
}

std::vector<int> Indices(const std::vector<std::string>& names, int (*find)(const std::string&)) {
  std::vector<int> idx;
  for (const auto& n : names) idx.push_back(find(n));
  std::sort(idx.begin(), idx.end());
  idx.erase(std::unique(idx.begin(), idx.end()), idx.end());
  return idx;
}
// Up front: every output channel fitted (and every input) must be in at least
// one maneuver, else the stage refuses, naming the channel, rather than fit
// without it and report its parameters as not identifiable.
void RequireChannelsSomeManeuverHas(const KinematicOptions& options,
                                    const std::vector<Maneuver>& maneuvers) {
  if (maneuvers.empty()) return;
  std::vector<std::string> needed(kKinInputChannels.begin(), kKinInputChannels.end());
  needed.insert(needed.end(), options.outputs.begin(), options.outputs.end());
  for (const std::string& c : needed) {
    bool any = false;
    for (const Maneuver& m : maneuvers) any |= m.has(c);
    if (any) continue;
    const bool output =
        std::find(options.outputs.begin(), options.outputs.end(), c) != options.outputs.end();
    throw InputError(
        "kinematic stage: channel '" + c + "'",
        "none of the " + std::to_string(maneuvers.size()) + " maneuvers (first: " +
            maneuvers.front().info.id + ") has channel '" + c + "', which the stage " +
            (output ? "fits as an output" : "integrates as an input"),
        "Map it at ingest (a data system without true airspeed can derive it from CAS or "
        "Mach and temperature: schemas/channel_map.md, derive)" +
            std::string(output ? ", or remove it from outputs and its b_/k_/tau_ parameters "
                                 "from free"
                               : ""));
  }
}

}  // namespace

KinematicSummary RunKinematicOnManeuvers(const KinematicOptions& options,
                                         const std::vector<Maneuver>& maneuvers,
                                         std::vector<ItemFailure> failures) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("kinematic options", error, "Fix the option");
  RequireChannelsSomeManeuverHas(options, maneuvers);
  // Before any work: a result that cannot be saved fails now, not after the fit.
  if (!options.output.empty())
    CheckOutputFile(options.output, "output", std::filesystem::file_time_type::clock::now());
  const auto start = std::chrono::steady_clock::now();
  KinematicSummary s;
  s.rms_before.fill(kNaN);
  s.rms_after.fill(kNaN);
  s.gust_rms.fill(kNaN);
  s.force_rms.fill(kNaN);
  s.outcome.items = static_cast<int>(maneuvers.size() + failures.size());

  // Data of every maneuver that loads; one bad maneuver fails alone.
  std::vector<KinematicData> all;
  for (const Maneuver& m : maneuvers) {
    try {
      all.push_back(
          KinematicDataFromManeuver(m, options.outputs, options.use_angular_accelerations));
    } catch (const InputError& e) {
      failures.push_back({m.info.id, e.what()});
    }
  }

  // Layout: start values, free sets, initial states from the measurements.
  KinematicLayout layout;
  layout.global = Eigen::VectorXd::Zero(kin::kNumGlobal);
  for (const auto& v : options.values) {
    const size_t eq = v.find('=');
    layout.global[FindKinematicGlobal(v.substr(0, eq))] = std::stod(v.substr(eq + 1));
  }
  std::vector<std::string> free_names = options.free;
  if (!options.delays_from_model.empty()) {
    // The model's air-data delays, held (they override free and values).
    const std::array<ModelAirDataDelay, 3> d = ModelAirDataDelays(options.delays_from_model);
    const char* names[3] = {"tau_V", "tau_alpha", "tau_beta"};
    s.delays_model = options.delays_from_model;
    for (int c = 0; c < 3; ++c) {
      layout.global[FindKinematicGlobal(names[c])] = d[c].value;
      std::erase(free_names, std::string(names[c]));
      s.held_delays.push_back({names[c], d[c].value, d[c].estimated, d[c].crlb_white,
                               d[c].crlb_colored, d[c].tau_sensitive});
    }
  }
  layout.free_global = Indices(free_names, FindKinematicGlobal);
  layout.max_delay_s = options.max_delay;
  layout.free_local = Indices(options.free_local, FindKinematicLocal);
  // Delayed channels: a fixed comparison window (see KinematicData::delayed).
  std::array<bool, kKinOutputs> delayed{};
  for (int j = 0; j < kKinOutputs; ++j) {
    const int tau = kin::kDelayOut + j;
    delayed[j] = layout.global[tau] != 0.0 ||
                 std::binary_search(layout.free_global.begin(), layout.free_global.end(), tau);
    if (std::abs(layout.global[tau]) > options.max_delay)
      throw InputError("kinematic options",
                       "the start value of " + KinematicGlobalNames()[tau] + " exceeds max_delay",
                       "Raise max_delay or give a smaller delay");
  }
  for (KinematicData& d : all) {
    d.delayed = delayed;
    d.delay_margin = static_cast<int>(std::ceil(options.max_delay / d.dt));
  }
  const double sv = options.initial_velocity_sigma, sa = options.initial_angle_sigma;
  KinematicNoise noise0 =
      InitialKinematicNoise(all, {sv, sv, sv, sa, sa, sa, options.initial_altitude_sigma});
  noise0.prediction = options.Prediction();
  if (options.gust_states) {
    noise0.gust_length = options.gust_scale_length;
    noise0.gust_rms.fill(options.gust_rms);
    if (options.force_states) {
      noise0.force_walk.fill(options.force_walk);
      // Start: the median over maneuvers of the least-squares fit's rms.
      for (int axis = 0; axis < 2; ++axis) {
        std::vector<double> rms;
        for (const KinematicData& d : all)
          if (d.has_force[axis]) rms.push_back(d.force_fit_rms[axis]);
        if (rms.empty()) continue;
        std::nth_element(rms.begin(), rms.begin() + rms.size() / 2, rms.end());
        noise0.force_rms[axis] = std::max(rms[rms.size() / 2], 1e-3);
      }
    }
  }

  // Maneuvers whose filter diverges at the start point fail alone.
  std::vector<KinematicData> data;
  for (KinematicData& d : all) {
    Eigen::VectorXd l = Eigen::VectorXd::Zero(kin::kNumLocal);
    l.head<kKinStates>() = KinematicStateFromMeasurements(d, 0);
    KinematicFilterOutput<double> out;
    if (!RunKinematicFilter<double>(d, layout.global.data(), l.data(), noise0, false, &out)) {
      failures.push_back({d.id, "the kinematic filter diverges at sample " +
                                    std::to_string(out.diverged_at) +
                                    " with the start values; check the channel units and signs"});
      continue;
    }
    layout.local.push_back(l);
    data.push_back(std::move(d));
  }
  s.outcome.failures = failures;
  s.maneuvers_used = static_cast<int>(data.size());
  s.outcome.succeeded = s.maneuvers_used;
  s.num_free_global = static_cast<int>(layout.free_global.size());
  s.num_free_local = static_cast<int>(layout.free_local.size());
  if (data.empty()) {
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return s;
  }

  // The a priori start: the "before" statistics, and the values the
  // unidentifiable parameters are held at.
  const KinematicLayout start_layout = layout;
  KinematicNoise noise = noise0;
  if (!options.start_calibration.empty())
    WarmStart(options.start_calibration, data, options.gust_states, &layout, &noise);
  s.start_calibration = options.start_calibration;
  LmOptions lm;
  lm.max_iterations = options.max_iterations;
  lm.num_threads = options.num_threads;
  std::vector<bool> held(layout.free_global.size(), false);  // unidentifiable -> held at start
  ParameterStatistics stats;
  Progress progress("kinematic", options.noise_cycles + 1, "fits");
  // A fit before the last stops at the continuation tolerance.
  LmOptions lm_continuation = lm;
  lm_continuation.function_tolerance =
      std::max(lm.function_tolerance, options.continuation_tolerance);
  // One cycle on `p`: weights from its filter, the LM fit (refitted once
  // with the unidentifiable parameters held at their start), and, unless it
  // is the last, the noise-likelihood update.
  auto cycle = [&](KinematicProblem& p, bool last) {
    p.set_weights(InnovationWeights(p, options.num_threads));
    p.set_force_weights(ForceInnovationWeights(p, options.num_threads));
    for (int attempt = 0; attempt < 2; ++attempt) {
      MultiManeuverEstimate est = p.InitialEstimate();
      est.global_fixed = held;
      s.lm = SolveMultiManeuver(p, last ? lm : lm_continuation, &est);
      s.fit_iterations.push_back(s.lm.iterations);
      p.Adopt(est);
      stats = ComputeParameterStatistics(p, est, lm);
      bool newly = false;
      for (int m : stats.unidentifiable) newly |= !held[m], held[m] = true;
      if (!newly) break;
      // Not silently estimated: put the unidentifiable ones back and refit.
      MultiManeuverEstimate reset = p.InitialEstimate();
      for (int m = 0; m < p.num_global(); ++m)
        if (held[m]) reset.global[m] = start_layout.global[start_layout.free_global[m]];
      p.Adopt(reset);
    }
    if (!last) {
      NoiseSearchOptions no;
      no.sweeps = options.noise_sweeps;
      no.num_threads = options.num_threads;
      const NoiseSearchResult found = MaximiseNoiseLikelihood(p, no);
      s.noise_evaluations.push_back(found.evaluations);
      p.set_noise(found.noise);
    }
    progress.Advance();
  };
  // The noise cycles on a fixed subset when the archive is larger
  // (noise_cycle_maneuvers); the last fit on every maneuver, from the
  // subset's instrument parameters, initial states and noise levels.
  const int n_all = static_cast<int>(data.size());
  const int n_sub = options.noise_cycle_maneuvers;
  if (options.noise_cycles > 0 && n_sub > 0 && n_all > n_sub) {
    const std::vector<int> pick = NoiseCycleSubset(data, n_sub);
    std::vector<KinematicData> sub_data;
    KinematicLayout sub_layout = layout;
    sub_layout.local.clear();
    for (int k : pick) sub_data.push_back(data[k]), sub_layout.local.push_back(layout.local[k]);
    KinematicProblem sub(&sub_data, sub_layout, noise, {1, 1, 1, 1, 1, 1, 1});
    for (int c = 0; c < options.noise_cycles; ++c) cycle(sub, false);
    layout.global = sub.layout().global;
    for (int i = 0; i < n_sub; ++i) layout.local[pick[i]] = sub.layout().local[i];
    noise = sub.noise();
    s.noise_cycle_maneuvers = n_sub;
    // The other maneuvers' initial states at the subset's instrument
    // parameters, fitted alone first (one Jet pass per evaluation instead of
    // one per 8 columns of globals and locals), so that the last fit starts
    // near its optimum and needs fewer iterations of all columns.
    KinematicLayout locals_layout = layout;
    locals_layout.free_global.clear();
    KinematicProblem locals(&data, locals_layout, noise, {1, 1, 1, 1, 1, 1, 1});
    locals.set_weights(InnovationWeights(locals, options.num_threads));
    locals.set_force_weights(ForceInnovationWeights(locals, options.num_threads));
    MultiManeuverEstimate est = locals.InitialEstimate();
    SolveMultiManeuver(locals, lm_continuation, &est);
    locals.Adopt(est);
    layout.local = locals.layout().local;
  }
  KinematicProblem problem(&data, layout, noise, {1, 1, 1, 1, 1, 1, 1});
  for (int c = s.noise_cycle_maneuvers > 0 ? options.noise_cycles : 0; c <= options.noise_cycles;
       ++c)
    cycle(problem, c == options.noise_cycles);
  progress.Finish();

  // Fit statistics before (start values, final noise and weights) and after.
  KinematicProblem before(&data, start_layout, problem.noise(), problem.weights());
  const int n = problem.num_maneuvers();
  std::vector<Fit> fit_before(n), fit_after(n);
  std::vector<KinematicFilterOutput<double>> out_after(n);
  ParallelFor(n, options.num_threads, [&](int k) {
    KinematicFilterOutput<double> b;
    fit_before[k] = FitOf(before, k, &b);
    fit_after[k] = FitOf(problem, k, &out_after[k]);
  });
  Calibration& cal = s.calibration;
  std::array<double, kKinOutputs> sb{}, sa2{};
  std::array<int, kKinOutputs> cb{}, ca{};
  std::vector<double> rms_weighted(n, kNaN);
  for (int k = 0; k < n; ++k) {
    ManeuverFit f;
    f.id = data[k].id;
    f.local = problem.layout().local[k];
    f.rms_before = fit_before[k].rms;
    f.rms_after = fit_after[k].rms;
    f.cost = fit_after[k].cost;
    f.num_residuals = fit_after[k].residuals;
    s.initial_cost += fit_before[k].cost;
    s.final_cost += fit_after[k].cost;
    for (int j = 0; j < kKinOutputs; ++j) {
      sb[j] += fit_before[k].sum2[j], cb[j] += fit_before[k].count[j];
      sa2[j] += fit_after[k].sum2[j], ca[j] += fit_after[k].count[j];
    }
    if (!fit_after[k].ok) {
      f.flagged = true;
      f.flag_reason = "the filter diverges at the final estimates";
    } else if (f.num_residuals > 0) {
      rms_weighted[k] = std::sqrt(2.0 * f.cost / f.num_residuals);
    }
    if (options.keep_states && fit_after[k].ok) {
      f.time = Eigen::VectorXd::LinSpaced(data[k].n, data[k].start_time,
                                          data[k].start_time + (data[k].n - 1) * data[k].dt);
      f.states = out_after[k].state;
    }
    cal.maneuvers.push_back(std::move(f));
  }
  for (int j = 0; j < kKinOutputs; ++j) {
    s.rms_before[j] = cb[j] ? std::sqrt(sb[j] / cb[j]) : kNaN;
    s.rms_after[j] = ca[j] ? std::sqrt(sa2[j] / ca[j]) : kNaN;
  }

  // Flags: a maneuver fitting much worse than the median of all (needs >= 3),
  // overall (weighted innovation rms) or on any one channel.
  if (n >= 3) {
    std::vector<double> finite;
    for (double r : rms_weighted)
      if (std::isfinite(r)) finite.push_back(r);
    const double med = Median(finite);
    std::array<double, kKinOutputs> channel_median;
    for (int j = 0; j < kKinOutputs; ++j) {
      std::vector<double> v;
      for (int k = 0; k < n; ++k)
        if (std::isfinite(cal.maneuvers[k].rms_after[j]))
          v.push_back(cal.maneuvers[k].rms_after[j]);
      channel_median[j] = v.size() >= 3 ? Median(v) : kNaN;
    }
    for (int k = 0; k < n; ++k) {
      ManeuverFit& f = cal.maneuvers[k];
      if (!std::isfinite(rms_weighted[k])) continue;
      std::string why;
      if (rms_weighted[k] > options.flag_ratio * med)
        why = fmt::format("weighted innovation rms {:.3g} is {:.1f} x the median of all",
                          rms_weighted[k], rms_weighted[k] / med);
      int worst = -1;
      double worst_ratio = 0.0;
      for (int j : problem.channels(k)) {
        if (j >= kKinOutputs) continue;
        const double ratio = f.rms_after[j] / channel_median[j];
        if (!std::isfinite(ratio)) continue;
        if (ratio > worst_ratio) worst = j, worst_ratio = ratio;
        if (ratio > options.flag_ratio)
          why += fmt::format("{}{} innovation rms {:.3g} {} is {:.1f} x the median of all",
                             why.empty() ? "" : "; ", kKinOutputChannels[j], f.rms_after[j],
                             KinematicGlobalUnit(kin::kBiasOut + j), ratio);
      }
      if (!why.empty() && worst >= 0 && worst_ratio <= options.flag_ratio)
        why += fmt::format("; worst channel {} ({:.1f} x its median)", kKinOutputChannels[worst],
                           worst_ratio);
      if (why.empty()) continue;
      f.flagged = true;
      f.flag_reason = why;
    }
  }
  for (const ManeuverFit& f : cal.maneuvers)
    if (f.flagged) s.flagged.push_back({f.id, f.flag_reason});

  // Calibration and summary lines.
  cal.value = problem.layout().global;
  s.rank = cal.rank = stats.rank;
  for (int m = 0; m < problem.num_global(); ++m) {
    const int g = layout.free_global[m];
    cal.free[g] = held[m] ? 0 : 1;
    cal.identifiable[g] = held[m] ? 0 : 1;
    cal.crlb_white[g] = stats.crlb_white.size() > m ? stats.crlb_white[m] : 0.0;
    cal.crlb_colored[g] = stats.crlb_colored.size() > m ? stats.crlb_colored[m] : 0.0;
    for (int m2 = 0; m2 < problem.num_global(); ++m2)
      if (stats.correlation.rows() > m && stats.correlation.cols() > m2)
        cal.correlation(g, layout.free_global[m2]) = stats.correlation(m, m2);
    s.estimates.push_back({KinematicGlobalNames()[g], KinematicGlobalUnit(g), cal.value[g],
                           cal.crlb_white[g], cal.crlb_colored[g], !held[m]});
    if (held[m]) s.unidentifiable.push_back(KinematicGlobalNames()[g]);
  }
  for (int a = 0; a < 3; ++a)
    s.gust_rms[a] = problem.noise().gusts() ? problem.noise().gust_rms[a] : kNaN;
  for (int a = 0; a < 2; ++a)
    s.force_rms[a] = problem.noise().forces() && problem.noise().force_rms[a] > 0.0
                         ? problem.noise().force_rms[a]
                         : kNaN;
  if (problem.noise().gusts()) {
    cal.gust_rms = problem.noise().gust_rms;
    cal.gust_scale_length = problem.noise().gust_length;
  }
  cal.delays_model = s.delays_model;
  for (const KinematicHeldDelay& h : s.held_delays) {
    const int g = FindKinematicGlobal(h.name);
    cal.from_model[g] = 1;
    cal.crlb_white[g] = h.crlb_white;
    cal.crlb_colored[g] = h.crlb_colored;
  }
  MarkKnownBiases(&cal);
  for (KinematicEstimateLine& e : s.estimates) e.biased = cal.biased[FindKinematicGlobal(e.name)];
  cal.output_noise = problem.noise().output_rms;
  cal.input_noise = problem.noise().input_rms;
  cal.weights = problem.weights();
  for (const auto& f : failures)
    cal.failed_ids.push_back(f.item), cal.failed_reasons.push_back(f.reason);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  cal.summary = s.ResultReport();
  if (!options.output.empty()) {
    Provenance prov{"kinematic", {}, ResultOptions(OptionFields(options))};
    for (const auto& in : options.inputs) {
      std::string sha;
      try {
        sha = Sha256OfFile(in);
      } catch (const InputError&) {  // unreadable input: already listed as failed
      }
      prov.inputs.push_back({in, sha, "maneuver"});
    }
    if (!options.delays_from_model.empty())
      prov.inputs.push_back(
          {options.delays_from_model, Sha256OfFile(options.delays_from_model), "model"});
    if (!options.start_calibration.empty())
      prov.inputs.push_back({options.start_calibration, Sha256OfFile(options.start_calibration),
                             "calibration"});
    // A write that fails now (disk full) must not lose the fit: the summary
    // carries the result and says the artifact is missing.
    try {
      WriteCalibrationArtifact(options.output, cal, prov);
    } catch (const InputError& e) {
      s.outcome.output_failures.push_back({options.output, e.what()});
    }
  }
  return s;
}

KinematicOptions SecondCalibrationOptions(KinematicOptions first,
                                          const std::string& first_calibration,
                                          const std::string& first_model,
                                          const std::string& output) {
  first.output = output;
  first.delays_from_model = first_model;
  first.start_calibration = first_calibration;
  first.noise_cycles = 0;
  return first;
}

KinematicSummary RunKinematic(const KinematicOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("kinematic options", error, "Fix the option");
  if (options.inputs.empty())
    throw InputError("kinematic options", "no input maneuver artifacts",
                     "Give the maneuver artifacts written by aeroid_ingest");
  if (!options.output.empty())
    CheckOutputFile(options.output, "output", std::filesystem::file_time_type::clock::now());
  std::vector<Maneuver> maneuvers;
  std::vector<ItemFailure> failures;
  for (const std::string& path : options.inputs) {
    try {
      maneuvers.push_back(ReadManeuverArtifact(path));
    } catch (const InputError& e) {
      failures.push_back({path, e.what()});
    }
  }
  return RunKinematicOnManeuvers(options, maneuvers, std::move(failures));
}

}  // namespace aeroid
