// The schedule's loop.
#include "estimation/tau_schedule.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"
#include "estimation/ml_noise.h"

namespace aeroid {

const char* TauCaseOutcomeName(TauCaseOutcome o) {
  switch (o) {
    case TauCaseOutcome::kConverged:
      return "converged";
    case TauCaseOutcome::kIterationLimit:
      return "iteration limit";
    case TauCaseOutcome::kNoProgress:
      return "no progress";
    case TauCaseOutcome::kDiverged:
      return "diverged";
  }
  return "?";
}

namespace {
TauCaseOutcome OutcomeOf(LmTermination t) {
  switch (t) {
    case LmTermination::kConverged:
      return TauCaseOutcome::kConverged;
    case LmTermination::kMaxIterations:
      return TauCaseOutcome::kIterationLimit;
    case LmTermination::kNoProgress:
      return TauCaseOutcome::kNoProgress;
    case LmTermination::kFailed:
      break;
  }
  return TauCaseOutcome::kDiverged;
}
}  // namespace

TauScheduleResult RunTauSchedule(AeroProblem* problem, const TauScheduleOptions& options,
                                 MultiManeuverEstimate* estimate) {
  if (options.taus_s.empty())
    throw InputError("tau schedule", "is empty", "Give at least one tau in seconds");
  for (double tau : options.taus_s) {
    if (!(tau > 0.0))
      throw InputError("tau schedule", "tau " + std::to_string(tau) + " s is not positive",
                       "Give time constants > 0 (inf for output error)");
  }
  std::string error;
  if (!options.lm.IsValid(&error)) throw InputError("LM options", error, "Fix the value");
  if (!(options.cost_jump_ratio > 1.0))
    throw InputError("tau schedule", "cost_jump_ratio must be > 1", "Fix the value");
  if (options.ml_noise && !(options.ml.tolerance > 0.0 && options.ml.tolerance < 1.0))
    throw InputError("tau schedule", "the ML tolerance must be in (0, 1)", "Fix the value");
  if (!(options.tau_sensitivity_limit > 0.0 && options.tau_sensitivity_max_ratio > 1.0))
    throw InputError("tau schedule",
                     "the tau-sensitivity limit must be > 0 and its tau ratio > 1", "Fix the value");
  if (!(options.continuation_tolerance > 0.0 && options.continuation_tolerance < 1.0))
    throw InputError("tau schedule", "the continuation tolerance must be in (0, 1)",
                     "Fix the value");
  auto solve = [&](const LmOptions& lm) {
    return options.ml_noise ? SolveWithMlNoise(problem, lm, options.ml, estimate)
                            : SolveMultiManeuver(*problem, lm, estimate);
  };
  TauScheduleResult result;
  result.converged = true;
  const int num_cases = static_cast<int>(options.taus_s.size());
  for (double tau : options.taus_s) {
    const int index = static_cast<int>(result.cases.size());
    if (options.on_case) options.on_case(index, tau);
    problem->SetTau(tau);
    TauCase c;
    c.tau_s = tau;
    LmOptions lm = options.lm;
    if (index + 1 < num_cases)
      lm.function_tolerance = std::max(lm.function_tolerance, options.continuation_tolerance);
    c.function_tolerance = lm.function_tolerance;
    const MultiManeuverEstimate before = *estimate;
    c.lm = solve(lm);
    c.outcome = OutcomeOf(c.lm.termination);
    if (c.outcome == TauCaseOutcome::kDiverged || !std::isfinite(c.lm.final_cost)) {
      // Nothing to keep: the next case (or the statistics) start from the
      // last good estimates.
      c.outcome = TauCaseOutcome::kDiverged;
      *estimate = before;
      c.message = "diverged (" + c.lm.message + "); kept the previous case's estimates";
    } else {
      const TauCase* prev = nullptr;
      for (auto it = result.cases.rbegin(); it != result.cases.rend(); ++it)
        if (it->outcome != TauCaseOutcome::kDiverged) {
          prev = &*it;
          break;
        }
      c.cost_jump = prev && c.lm.final_cost > options.cost_jump_ratio * prev->lm.final_cost;
      c.message = TauCaseOutcomeName(c.outcome);
      if (c.outcome != TauCaseOutcome::kConverged && !c.lm.message.empty())
        c.message += " (" + c.lm.message + ")";
      else if (c.function_tolerance > options.lm.function_tolerance)
        c.message += fmt::format(" (a continuation step: to {:g})", c.function_tolerance);
      if (c.cost_jump)
        c.message += fmt::format(", but its cost {:.4g} is {:.0f} x the tau = {:g} s case's", c.lm.final_cost,
                                 c.lm.final_cost / prev->lm.final_cost, prev->tau_s);
      result.final_case = static_cast<int>(result.cases.size());
    }
    c.fit = ComputeArchiveFit(*problem, *estimate, options.lm.num_threads);
    c.global = estimate->global;
    if (c.outcome != TauCaseOutcome::kConverged || c.cost_jump) {
      result.converged = false;
      result.message += fmt::format("{}tau {:g} s: {}", result.message.empty() ? "" : "; ", tau,
                                    c.message);
    }
    result.cases.push_back(std::move(c));
  }
  if (result.final_case < 0)
    throw InputError("tau schedule", "every case diverged",
                     "Check the a priori model and the data; start from better values");
  TauCase& last = result.cases[result.final_case];
  problem->SetTau(last.tau_s);
  if (last.function_tolerance > options.lm.function_tolerance) {
    // The estimates come from a continuation step (every later case
    // diverged): converge it to the final tolerance from where it stopped.
    const LmSummary more = solve(options.lm);
    last.lm.iterations += more.iterations;
    last.lm.final_cost = more.final_cost;
    last.lm.termination = more.termination;
    last.function_tolerance = options.lm.function_tolerance;
    last.fit = ComputeArchiveFit(*problem, *estimate, options.lm.num_threads);
    last.global = estimate->global;
    last.message += fmt::format("; resumed to the final tolerance {:g} ({})",
                                options.lm.function_tolerance,
                                more.termination == LmTermination::kConverged
                                    ? "converged"
                                    : more.message);
    if (more.termination != LmTermination::kConverged) {
      last.outcome = OutcomeOf(more.termination);
      result.converged = false;
      result.message += fmt::format("{}tau {:g} s: {}", result.message.empty() ? "" : "; ",
                                    last.tau_s, last.message);
    }
  }
  if (options.noise_bias_pairs > 0) {
    if (std::isinf(last.tau_s)) {
      result.noise_bias.message = "output error: the filter feeds back no noise";
    } else {
      result.noise_bias =
          EstimateNoiseBias(*problem, *estimate, options.noise_bias_pairs, options.lm.num_threads);
      const NoiseBias& b = result.noise_bias;
      if (b.pairs > 0) {
        for (int j = 0; j < problem->num_global(); ++j) {
          double v = estimate->global[j] - b.global[j];
          if (estimate->global_lower.size() > 0) v = std::max(v, estimate->global_lower[j]);
          if (estimate->global_upper.size() > 0) v = std::min(v, estimate->global_upper[j]);
          estimate->global[j] = v;
        }
        for (int k = 0; k < problem->num_maneuvers(); ++k) estimate->local[k] -= b.local[k];
      }
    }
  }
  result.statistics = ComputeParameterStatistics(*problem, *estimate, options.lm);
  if (result.noise_bias.pairs > 1) {
    // The bias estimate's own scatter, in the coloured bounds.
    ParameterStatistics& st = result.statistics;
    st.covariance_colored += result.noise_bias.covariance;
    for (int j = 0; j < problem->num_global(); ++j)
      if (std::isfinite(st.crlb_colored[j]) && st.crlb_colored[j] > 0.0)
        st.crlb_colored[j] = std::sqrt(std::max(st.covariance_colored(j, j), 0.0));
  }
  for (int j = 0; j < problem->num_global(); ++j) {
    const bool fixed = !estimate->global_fixed.empty() && estimate->global_fixed[j];
    // The coloured bound: the one reported and compared with (schemas/model.md).
    if (!fixed && result.statistics.crlb_colored[j] > std::abs(estimate->global[j]))
      result.flagged.push_back(j);
  }
  const TauCase* previous = nullptr;
  for (int i = result.final_case - 1; i >= 0 && !previous; --i)
    if (result.cases[i].outcome != TauCaseOutcome::kDiverged) previous = &result.cases[i];
  result.tau_shift.assign(problem->num_global(), std::numeric_limits<double>::quiet_NaN());
  const double final_tau = result.cases[result.final_case].tau_s;
  if (previous && std::isfinite(final_tau) &&
      previous->tau_s * options.tau_sensitivity_max_ratio >= final_tau) {
    result.tau_previous_s = previous->tau_s;
    for (int j = 0; j < problem->num_global(); ++j) {
      const bool fixed = !estimate->global_fixed.empty() && estimate->global_fixed[j];
      const double bound = result.statistics.crlb_colored[j];
      if (fixed || !(bound > 0.0) || !std::isfinite(bound)) continue;
      result.tau_shift[j] = std::abs(last.global[j] - previous->global[j]) / bound;
      if (result.tau_shift[j] > options.tau_sensitivity_limit) result.tau_sensitive.push_back(j);
    }
  }
  return result;
}

}  // namespace aeroid
