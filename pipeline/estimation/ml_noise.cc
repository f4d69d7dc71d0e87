// The relaxation of ml_noise.h: Gauss-Newton steps on the normal equations
// of the problem weighted by the current R, each step accepted when det R
// (re-estimated at the trial point) falls, else halved, as ml_oem2 does. The
// trial point's residuals give the next R. A relaxation costs one
// residual-and-Jacobian simulation: the full step's trial point is simulated
// with its Jacobians, which the next relaxation's normals take from the
// problem's memo (evaluation_memo.h) under the new R; a problem too large to
// keep Jacobians simulates the trial's residuals alone and the next point's
// Jacobians again.
#include "estimation/ml_noise.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "core/error.h"
#include "estimation/maneuver_normal_equations.h"

namespace aeroid {
namespace {

struct NoiseAt {
  std::map<std::string, double> rms;  // per fitted channel, SI
  double log_det = 0.0;               // ln det R
  double cost = 0.0;                  // 1/2 sum e^2 / R_jj = half the residual count
  int diverged = 0;
};

// R at `estimate`: each channel's mean squared residual over every maneuver
// whose simulation did not diverge. With `jacobians` (and a problem that
// keeps them) the maneuvers are simulated with their Jacobians, which the
// next relaxation's normals then take from the problem's memo instead of
// simulating the same point a second time.
NoiseAt NoiseOf(const AeroProblem& problem, const MultiManeuverEstimate& estimate,
                const std::map<std::string, double>& start, double min_relative_rms,
                int num_threads, bool jacobians) {
  if (jacobians && problem.KeepsJacobians()) {
    std::vector<internal::ManeuverNormals> unused;
    internal::EvaluateNormals(problem, estimate, std::vector<bool>(problem.num_maneuvers(), false),
                              num_threads, &unused);
  }
  const ArchiveFit fit = ComputeArchiveFit(problem, estimate, num_threads);
  NoiseAt n;
  n.rms = problem.Weights();
  n.diverged = fit.diverged;
  for (const ChannelFit& c : fit.channels) {
    auto it = n.rms.find(c.channel);
    if (it == n.rms.end()) continue;
    it->second = std::max(c.rms, min_relative_rms * start.at(c.channel));
    n.log_det += 2.0 * std::log(it->second);
    n.cost += 0.5 * c.samples * (c.rms / it->second) * (c.rms / it->second);
  }
  return n;
}

}  // namespace

LmSummary SolveWithMlNoise(AeroProblem* problem, const LmOptions& lm, const MlNoiseOptions& options,
                           MultiManeuverEstimate* estimate, MlNoiseSummary* summary) {
  AEROID_CHECK(options.tolerance > 0.0 && options.tolerance < 1.0);
  AEROID_CHECK(options.initial_lambda > 0.0);
  const int m = problem->num_maneuvers(), g = problem->num_global();
  const int threads = lm.num_threads;
  const std::map<std::string, double> start = problem->Weights();
  const Eigen::VectorXd lower = estimate->global_lower.size()
                                    ? estimate->global_lower
                                    : Eigen::VectorXd::Constant(g, -INFINITY);
  const Eigen::VectorXd upper = estimate->global_upper.size()
                                    ? estimate->global_upper
                                    : Eigen::VectorXd::Constant(g, INFINITY);
  const std::vector<bool> fixed =
      estimate->global_fixed.empty() ? std::vector<bool>(g, false) : estimate->global_fixed;
  LmSummary total;
  MlNoiseSummary ml;
  NoiseAt noise = NoiseOf(*problem, *estimate, start, options.min_relative_rms, threads, true);
  if (noise.diverged == m) {
    total.message = "the simulation diverges in every maneuver at the start";
    if (summary) *summary = ml;
    return total;
  }
  total.termination = LmTermination::kMaxIterations;
  total.message = "iteration limit before det R settled";
  std::vector<internal::ManeuverNormals> normals;
  for (int it = 1; it <= lm.max_iterations; ++it) {
    // 1. R held: the normal equations weighted by it.
    problem->SetWeights(noise.rms);
    ++ml.relaxations;
    std::vector<bool> skip(m, false);
    internal::EvaluateNormals(*problem, *estimate, skip, threads, &normals);
    double cost = 0.0;
    int residuals = 0;
    for (int k = 0; k < m; ++k) {
      if (!normals[k].ok) {
        skip[k] = true;
        continue;
      }
      cost += normals[k].cost;
      residuals += normals[k].num_residuals;
    }
    if (it == 1) total.initial_cost = cost;
    total.num_residuals = residuals;
    // 2. The Gauss-Newton step (a little damping keeps the system regular).
    const internal::ReducedSystem sys =
        internal::ReduceToGlobals(normals, skip, fixed, options.initial_lambda, threads);
    const Eigen::VectorXd dg = g ? Eigen::VectorXd(sys.s.ldlt().solve(sys.b)) : Eigen::VectorXd();
    std::vector<Eigen::VectorXd> dl(m);
    for (int k = 0; k < m; ++k)
      if (!skip[k]) dl[k] = internal::BackSubstituteLocal(normals[k], dg, options.initial_lambda);
    // 3. Accept when det R falls at the trial point; else halve (10 times at most).
    LmIteration record;
    record.iteration = it;
    record.lambda = options.initial_lambda;
    bool accepted = false;
    double scale = 1.0, change = 0.0;
    NoiseAt trial_noise;
    MultiManeuverEstimate trial;
    for (int half = 0; half <= 10 && !accepted; ++half, scale *= 0.5) {
      trial = *estimate;
      for (int i = 0; i < g; ++i)
        trial.global[i] = std::clamp(estimate->global[i] + scale * dg[i], lower[i], upper[i]);
      for (int k = 0; k < m; ++k)
        if (!skip[k]) trial.local[k] = estimate->local[k] + scale * dl[k];
      // The full step is nearly always kept: its Jacobians are simulated now
      // (when the problem keeps them); a halved one's only if it is kept.
      trial_noise =
          NoiseOf(*problem, trial, start, options.min_relative_rms, threads, half == 0);
      change = std::abs(std::expm1(trial_noise.log_det - noise.log_det));
      accepted = dg.allFinite() && trial_noise.diverged <= noise.diverged &&
                 trial_noise.log_det <= noise.log_det;
      if (!accepted) ++record.rejected_steps;
    }
    if (!accepted) {
      // At the optimum a step can only add rounding: det R has settled.
      const bool settled = change < options.tolerance;
      total.termination = settled ? LmTermination::kConverged : LmTermination::kNoProgress;
      total.message = settled ? "det R settled" : "no step lowers det R (10 halvings)";
      ml.converged = settled;
      break;
    }
    Eigen::VectorXd step(g);
    step = trial.global - estimate->global;
    record.step_norm = step.norm();
    *estimate = std::move(trial);
    noise = trial_noise;
    record.cost = noise.cost;
    total.history.push_back(record);
    total.iterations = it;
    total.final_cost = noise.cost;
    if (change < options.tolerance) {
      total.termination = LmTermination::kConverged;
      total.message = "det R settled";
      ml.converged = true;
      break;
    }
  }
  // The weights of the bounds and fits: R at the final estimate.
  problem->SetWeights(noise.rms);
  ml.log_det_r = noise.log_det;
  if (summary) *summary = ml;
  return total;
}

}  // namespace aeroid
