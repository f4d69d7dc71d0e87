// The multi-maneuver Levenberg-Marquardt loop (see multi_maneuver_lm.h).
#include "estimation/multi_maneuver_lm.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <Eigen/Cholesky>

#include "core/error.h"
#include "estimation/maneuver_normal_equations.h"

namespace aeroid {

using internal::ManeuverNormals;

bool LmOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    *error = m;
    return false;
  };
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  if (!(function_tolerance > 0 && function_tolerance < 1))
    return fail("function_tolerance must be in (0, 1)");
  if (!(parameter_tolerance > 0)) return fail("parameter_tolerance must be > 0");
  if (!(gradient_tolerance >= 0)) return fail("gradient_tolerance must be >= 0");
  if (!(initial_lambda > 0)) return fail("initial_lambda must be > 0");
  if (!(max_lambda > initial_lambda)) return fail("max_lambda must exceed initial_lambda");
  return true;
}

MultiManeuverEstimate ZeroEstimate(const MultiManeuverProblem& problem) {
  MultiManeuverEstimate e;
  e.global = Eigen::VectorXd::Zero(problem.num_global());
  for (int k = 0; k < problem.num_maneuvers(); ++k)
    e.local.push_back(Eigen::VectorXd::Zero(problem.num_local(k)));
  return e;
}

std::string LmSummary::BriefReport() const {
  static const char* names[] = {"converged", "stopped at the iteration limit",
                                "no further progress", "failed"};
  std::string s = fmt::format("LM {} after {} iterations: cost {:.6g} -> {:.6g} ({} residuals)",
                              names[static_cast<int>(termination)], iterations, initial_cost,
                              final_cost, num_residuals);
  if (!failed_maneuvers.empty())
    s += fmt::format(", {} maneuvers left out (diverged at the start)", failed_maneuvers.size());
  if (!message.empty()) s += ": " + message;
  return s;
}

namespace {

double Clamp(double x, double lo, double hi) { return std::min(std::max(x, lo), hi); }

void CheckShapes(const MultiManeuverProblem& p, const MultiManeuverEstimate& e) {
  AEROID_CHECK(e.global.size() == p.num_global());
  AEROID_CHECK(static_cast<int>(e.local.size()) == p.num_maneuvers());
  for (int k = 0; k < p.num_maneuvers(); ++k) AEROID_CHECK(e.local[k].size() == p.num_local(k));
  AEROID_CHECK(e.global_fixed.empty() || static_cast<int>(e.global_fixed.size()) == p.num_global());
  AEROID_CHECK(e.local_fixed.empty() ||
               static_cast<int>(e.local_fixed.size()) == p.num_maneuvers());
  AEROID_CHECK(e.global_lower.size() == 0 || e.global_lower.size() == p.num_global());
  AEROID_CHECK(e.global_upper.size() == 0 || e.global_upper.size() == p.num_global());
}

}  // namespace

LmSummary SolveMultiManeuver(const MultiManeuverProblem& problem, const LmOptions& options,
                             MultiManeuverEstimate* estimate) {
  std::string error;
  AEROID_CHECK_MSG(options.IsValid(&error), error);
  CheckShapes(problem, *estimate);
  const int m = problem.num_maneuvers(), g = problem.num_global();
  const int threads = options.num_threads;
  LmSummary summary;

  Eigen::VectorXd lower = estimate->global_lower.size() ? estimate->global_lower
                                                        : Eigen::VectorXd::Constant(g, -INFINITY);
  Eigen::VectorXd upper = estimate->global_upper.size() ? estimate->global_upper
                                                        : Eigen::VectorXd::Constant(g, INFINITY);
  for (int i = 0; i < g; ++i) estimate->global[i] = Clamp(estimate->global[i], lower[i], upper[i]);
  std::vector<bool> fixed =
      estimate->global_fixed.empty() ? std::vector<bool>(g, false) : estimate->global_fixed;

  // Start: maneuvers that diverge at the start point are left out, each reported.
  std::vector<bool> skip(m, false);
  std::vector<ManeuverNormals> normals;
  internal::EvaluateNormals(problem, *estimate, skip, threads, &normals);
  for (int k = 0; k < m; ++k)
    if (!normals[k].ok) {
      skip[k] = true;
      summary.failed_maneuvers.push_back(k);
    }
  if (static_cast<int>(summary.failed_maneuvers.size()) == m) {
    summary.message = "every maneuver diverged at the start point";
    return summary;
  }
  auto total_cost = [&] {
    double c = 0.0;
    int n = 0;
    for (int k = 0; k < m; ++k)
      if (!skip[k]) c += normals[k].cost, n += normals[k].num_residuals;
    summary.num_residuals = n;
    return c;
  };
  double cost = total_cost();
  summary.initial_cost = summary.final_cost = cost;
  double lambda = options.initial_lambda, nu = 2.0;

  for (int it = 1; it <= options.max_iterations; ++it) {
    // Gradient of the globals (ordered sum) and the active bound set.
    Eigen::VectorXd grad = Eigen::VectorXd::Zero(g);
    double max_grad = 0.0;
    for (int k = 0; k < m; ++k)
      if (!skip[k]) {
        grad += normals[k].g_g;
        if (normals[k].g_l.size())
          max_grad = std::max(max_grad, normals[k].g_l.cwiseAbs().maxCoeff());
      }
    std::vector<bool> active = fixed;
    for (int i = 0; i < g; ++i) {
      if (fixed[i]) continue;
      if ((estimate->global[i] <= lower[i] && grad[i] > 0) ||
          (estimate->global[i] >= upper[i] && grad[i] < 0))
        active[i] = true;
      else
        max_grad = std::max(max_grad, std::abs(grad[i]));
    }
    if (max_grad <= options.gradient_tolerance) {
      summary.termination = LmTermination::kConverged;
      summary.message = "gradient below tolerance";
      break;
    }

    // Diagonal of the global Hessian, for the predicted decrease of each trial.
    Eigen::VectorXd diag_h = Eigen::VectorXd::Zero(g);
    for (int k = 0; k < m; ++k)
      if (!skip[k]) diag_h += normals[k].h_gg.diagonal();

    LmIteration record;
    record.iteration = it;
    bool accepted = false;
    while (!accepted) {
      if (lambda > options.max_lambda) break;
      internal::ReducedSystem sys =
          internal::ReduceToGlobals(normals, skip, active, lambda, threads);
      Eigen::LDLT<Eigen::MatrixXd> ldlt(sys.s);
      Eigen::VectorXd dg = g ? Eigen::VectorXd(ldlt.solve(sys.b)) : Eigen::VectorXd();
      if (!dg.allFinite()) {
        lambda *= nu, nu *= 2, ++record.rejected_steps;
        continue;
      }
      MultiManeuverEstimate trial = *estimate;
      for (int i = 0; i < g; ++i)
        trial.global[i] = Clamp(estimate->global[i] + dg[i], lower[i], upper[i]);
      Eigen::VectorXd dg_taken = trial.global - estimate->global;
      // Predicted decrease 1/2 (lambda d'Dd - g'd), summed over globals and locals.
      double predicted = 0.0, step_sq = dg_taken.squaredNorm(),
             x_sq = estimate->global.squaredNorm();
      predicted +=
          0.5 * (lambda * dg_taken.dot(diag_h.cwiseProduct(dg_taken)) - grad.dot(dg_taken));
      for (int k = 0; k < m; ++k) {
        if (skip[k]) continue;
        Eigen::VectorXd dl = internal::BackSubstituteLocal(normals[k], dg_taken, lambda);
        trial.local[k] = estimate->local[k] + dl;
        predicted += 0.5 * (lambda * dl.dot(normals[k].h_ll.diagonal().cwiseProduct(dl)) -
                            normals[k].g_l.dot(dl));
        step_sq += dl.squaredNorm();
        x_sq += estimate->local[k].squaredNorm();
      }
      const double step_norm = std::sqrt(step_sq);
      if (step_norm <=
          options.parameter_tolerance * (std::sqrt(x_sq) + options.parameter_tolerance)) {
        summary.termination = LmTermination::kConverged;
        summary.message = "step below parameter tolerance";
        summary.iterations = it - 1;
        summary.final_cost = cost;
        return summary;
      }
      double trial_cost = 0.0;
      int n_res = 0;
      const bool ok = internal::EvaluateCost(problem, trial, skip, threads, &trial_cost, &n_res);
      if (!ok) ++summary.diverged_evaluations;
      const double rho = (ok && predicted > 0) ? (cost - trial_cost) / predicted : -1.0;
      if (ok && std::isfinite(trial_cost) && trial_cost < cost && rho > 0) {
        const double relative_decrease = (cost - trial_cost) / std::max(cost, 1e-300);
        *estimate = std::move(trial);
        lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
        nu = 2.0;
        record.lambda = lambda;
        record.step_norm = step_norm;
        cost = trial_cost;
        accepted = true;
        // Converged: the Jacobians at the new point would go unused (the
        // caller's statistics evaluate their own), so they are not evaluated;
        // the cost is the trial's (the Jet pass's value part agrees with it
        // to rounding).
        const bool converged = relative_decrease < options.function_tolerance;
        if (!converged) {
          internal::EvaluateNormals(problem, *estimate, skip, threads, &normals);
          for (int k = 0; k < m; ++k)
            AEROID_CHECK_MSG(skip[k] || normals[k].ok,
                             "maneuver evaluated without Jacobians but failed with them");
          cost = total_cost();
        }
        record.cost = cost;
        summary.history.push_back(record);
        if (options.on_iteration) options.on_iteration(record);
        summary.iterations = it;
        summary.final_cost = cost;
        if (converged) {
          summary.num_residuals = n_res;
          summary.termination = LmTermination::kConverged;
          summary.message = "relative cost decrease below tolerance";
          return summary;
        }
      } else {
        lambda *= nu;
        nu *= 2.0;
        ++record.rejected_steps;
      }
    }
    if (!accepted) {
      summary.termination = LmTermination::kNoProgress;
      summary.message = "no step lowers the cost (damping limit reached)";
      summary.iterations = it;
      return summary;
    }
    if (it == options.max_iterations) {
      summary.termination = LmTermination::kMaxIterations;
      summary.message = "iteration limit reached";
    }
  }
  if (options.max_iterations == 0) summary.termination = LmTermination::kMaxIterations;
  summary.final_cost = cost;
  return summary;
}

}  // namespace aeroid
