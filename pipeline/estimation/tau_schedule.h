// The tau schedule (METHOD.md "The tau schedule"): Levenberg-Marquardt runs
// of the aerodynamic problem at increasing filter time constants, each case
// starting from the previous case's estimates. Small tau (high filter gain,
// equation error) converges from poor starts in a few iterations; large tau
// approaches the filter-error optimum. After the last case the Cramer-Rao
// bounds (white and coloured) and correlations of the final estimates are
// computed, and the parameters whose coloured bound exceeds their value are
// flagged. Each estimate's move between the last two cases, in units of its
// coloured bound, says how much it depends on the filter's time constant:
// a move larger than the bound means the bound does not cover that choice.
//
//   TauScheduleOptions options;              // taus 0.05, 0.5, 1, 3 s
//   TauScheduleResult result = RunTauSchedule(&problem, options, &estimate);
//   for (const TauCase& c : result.cases) ... c.tau_s, c.lm.iterations, c.fit.cost
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimation/aero_problem.h"
#include "estimation/noise_bias.h"
#include "estimation/ml_noise.h"
#include "estimation/multi_maneuver_lm.h"

namespace aeroid {

struct TauScheduleOptions {
  std::vector<double> taus_s = {0.05, 0.5, 1.0, 3.0};  // s, each > 0 (inf = output error)
  LmOptions lm;                                        // per case
  // The relative cost decrease that ends each case before the last, in
  // (0, 1) (lm.function_tolerance where that is larger). Those cases are
  // steps of a continuation: each only starts the next, and the last alone
  // gives the estimates and bounds, to lm.function_tolerance. On
  // bench_pipeline 40's first estimate the tau = 0.05 s case took 17
  // iterations to 1e-6, the last 9 of them lowering its cost by 5e-5
  // together. If the last case diverges, the case whose estimates are kept
  // is resumed to lm.function_tolerance.
  double continuation_tolerance = 1e-4;
  // A case whose final cost exceeds this many times the previous case's is
  // reported as a cost jump (its fit is far worse than the last one's: the
  // model or the data do not support the larger tau). > 1.
  double cost_jump_ratio = 10.0;
  // Estimate the measurement-noise covariance by maximum likelihood in every
  // case (estimation/ml_noise.h) instead of holding the problem's weights.
  bool ml_noise = false;
  MlNoiseOptions ml;  // its options (validated when ml_noise)
  // Called as each case starts (0-based index, tau), e.g. to show progress.
  std::function<void(int index, double tau_s)> on_case;
  // An estimate that moved by more than this many of its coloured bounds
  // between the last two cases is reported tau-sensitive. > 0.
  double tau_sensitivity_limit = 1.0;
  // The move is measured only when the last-but-one case's tau is within
  // this factor of the last's (1 and 3 s: yes; an equation-error start of
  // 0.05 s before 0.5 s, or anything before output error: no, those are
  // other estimators, not another choice of the filter's time constant). > 1.
  double tau_sensitivity_max_ratio = 5.0;
  // Antithetic pairs of added noise that estimate the final estimates' bias
  // from the data's noise fed back by the filter's updates, removed from
  // them (noise_bias.h); 0 = none, >= 0. Only after a case with updates (a
  // finite tau): output error feeds back nothing.
  int noise_bias_pairs = 0;
};

// How one case ended, as a user reads it.
enum class TauCaseOutcome {
  kConverged,       // the LM met a convergence tolerance
  kIterationLimit,  // stopped at max_iterations, still improving
  kNoProgress,      // no step lowered the cost (damping ran out)
  kDiverged,        // the filter departed at the start point: the case was dropped
};
const char* TauCaseOutcomeName(TauCaseOutcome o);

struct TauCase {
  double tau_s = 0.0;
  LmSummary lm;
  TauCaseOutcome outcome = TauCaseOutcome::kDiverged;
  bool cost_jump = false;  // final cost > cost_jump_ratio x the previous case's
  std::string message;     // one line: how it ended and what was done about it
  ArchiveFit fit;          // per channel at the case's estimate
  Eigen::VectorXd global;  // estimates after the case
  // The relative cost decrease its LM ended at: the continuation's for a
  // case before the last, unless it was resumed (the last case diverged).
  double function_tolerance = 0.0;
};

struct TauScheduleResult {
  std::vector<TauCase> cases;
  // The case the final estimates and statistics come from: the last one that
  // did not diverge (a diverged case keeps the estimates of the case before).
  int final_case = -1;
  ParameterStatistics statistics;  // at the final estimate, the final case's tau
  std::vector<int> flagged;        // globals with crlb_colored > |value|
  // |final - previous case| / crlb_colored per global, the previous case
  // being the last one before final_case that did not diverge; NaN for a
  // held global, a zero bound, or when there is no such case or its tau is
  // not within tau_sensitivity_max_ratio of the final case's.
  std::vector<double> tau_shift;
  // Tau-sensitive globals: tau_shift > options.tau_sensitivity_limit. Their
  // estimate depends on the filter's time constant by more than the bound
  // says (e.g. the aerodynamic mode's air-data delays over a large archive:
  // BENCHMARKS.md, "air-data delays").
  std::vector<int> tau_sensitive;
  double tau_previous_s = 0.0;  // the case tau_shift compares with, 0 when none
  // The noise bias removed from the final case's estimates (pairs = 0: none,
  // and message says why when pairs were asked for); its covariance is
  // counted in the coloured bounds. cases[final_case].global keeps the
  // values before the correction (tau_shift compares those).
  NoiseBias noise_bias;
  // Every case converged. An iteration limit, no progress, a divergence or a
  // cost jump makes it false, and `message` says which cases.
  bool converged = false;
  std::string message;
};

// Sets the problem's tau per case; `estimate` holds the start and receives
// the final estimates. Throws InputError for an empty schedule or a tau <= 0.
TauScheduleResult RunTauSchedule(AeroProblem* problem, const TauScheduleOptions& options,
                                 MultiManeuverEstimate* estimate);

}  // namespace aeroid
