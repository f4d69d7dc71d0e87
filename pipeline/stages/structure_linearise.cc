// LineariseArchive (stages/structure.h): the aerodynamic problem at one point
// reduced, maneuver by maneuver and in parallel, to one QR accumulator each.
// With r(x, l) ~ r0 + J_g (x - x0) + J_l (l - l0), minimising over the locals
// l of that maneuver leaves ||P (J_g x - (J_g x0 - r0))||^2 with P the
// projector onto the complement of range(J_l): the rows of Q'[J_g, y] below
// the rank of J_l (Q from a pivoted QR of J_l). So a subset of globals means
// "these parameters nonzero, the rest zero", with the nuisance parameters of
// every maneuver refitted, and the whole Jacobian is never held.
//
// The same pass forms what the coloured bounds of any subset need
// (LinearisedArchive::colored_middle): each maneuver's Morelli-Klein middle
// matrix (estimation/colored_residuals.h) of the globals projected off its
// locals in the time domain (P J_g = J_g - J_l J_l^+ J_g, the rows kept in
// time order), plus G G' of the calibration directions the problem knows
// (G = sum over maneuvers of (P J_g)' (r(+j) - r(-j)) / 2, as
// ComputeParameterStatistics counts them), all summed in maneuver order.
#include <algorithm>
#include <cmath>

#include <Eigen/QR>

#include "core/error.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "estimation/colored_residuals.h"
#include "stages/structure.h"

namespace aeroid {

LinearisedArchive LineariseArchive(const AeroProblem& problem, const MultiManeuverEstimate& at,
                                   int num_threads) {
  const int num = problem.num_maneuvers(), p = problem.num_global();
  std::vector<QrAccumulator> parts(num, QrAccumulator(p));
  std::vector<double> cost(num, 0.0), lag_sum(num, 0.0), square_sum(num, 0.0);
  std::vector<Eigen::MatrixXd> middle(num), calibration_gradient(num);
  const int directions = problem.num_data_perturbations();
  std::vector<std::string> failure(num);
  Progress progress("structure: linearising", num, "maneuvers");
  ParallelFor(num, num_threads, [&](int k) {
    const std::string id = problem.data(k).id;
    try {
      ManeuverResiduals res;
      if (!problem.Evaluate(k, at.global, at.local[k], true, &res))
        throw InputError("maneuver " + id, "the filter diverged at the linearisation point",
                         "Check the maneuver, or linearise at a model artifact's estimates");
      Eigen::MatrixXd jg = res.jac_global;
      Eigen::VectorXd y = jg * at.global - res.residuals;
      cost[k] = 0.5 * res.residuals.squaredNorm();
      // Residuals are sample-major: e[i * nout + j] for channel j at sample i.
      const int nout = static_cast<int>(problem.data(k).fitted.size());
      const Eigen::Index samples = nout > 0 ? res.residuals.size() / nout : 0;
      for (int j = 0; j < nout; ++j)
        for (Eigen::Index i = 0; i < samples; ++i) {
          const double e = res.residuals[i * nout + j];
          square_sum[k] += e * e;
          if (i + 1 < samples) lag_sum[k] += e * res.residuals[(i + 1) * nout + j];
        }
      if (!std::isfinite(cost[k]))
        throw InputError("maneuver " + id, "non-finite residuals at the linearisation point",
                         "Check the maneuver's channels for NaN");
      const Eigen::Index m = jg.rows();
      Eigen::Index rank = 0;
      Eigen::MatrixXd projected = jg;  // P J_g, rows in time order
      if (res.jac_local.cols() > 0 && m > 0) {
        Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(res.jac_local);
        rank = qr.rank();
        projected.noalias() -= res.jac_local * qr.solve(jg);
        jg = qr.householderQ().adjoint() * jg;
        y = qr.householderQ().adjoint() * y;
      }
      middle[k] =
          ColoredResidualMiddle(res.residuals, res.channels_per_sample, res.measured, projected);
      if (directions > 0) {
        calibration_gradient[k].setZero(p, directions);
        ManeuverResiduals plus, minus;
        for (int j = 0; j < directions; ++j)
          if (problem.EvaluateWithDataPerturbation(k, j, +1.0, at.global, at.local[k], &plus) &&
              problem.EvaluateWithDataPerturbation(k, j, -1.0, at.global, at.local[k], &minus) &&
              plus.residuals.size() == res.residuals.size() &&
              minus.residuals.size() == res.residuals.size())
            calibration_gradient[k].col(j).noalias() =
                0.5 * (projected.transpose() * (plus.residuals - minus.residuals));
      }
      parts[k].AddRows(jg.bottomRows(m - rank), y.tail(m - rank));
    } catch (const InputError& e) {
      failure[k] = e.what();
    }
    progress.Advance();
  });
  progress.Finish();
  LinearisedArchive out;
  out.colored_middle = Eigen::MatrixXd::Zero(p, p);
  Eigen::MatrixXd gradient = Eigen::MatrixXd::Zero(p, directions);
  double lag = 0.0, square = 0.0;
  for (int k = 0; k < num; ++k) {
    if (failure[k].empty()) lag += lag_sum[k], square += square_sum[k];
  }
  if (square > 0.0) out.residual_autocorrelation = std::clamp(lag / square, 0.0, 0.999);
  for (int k = 0; k < num; ++k) {
    ++out.outcome.items;
    if (!failure[k].empty()) {
      out.outcome.failures.push_back({problem.data(k).id, failure[k]});
      continue;
    }
    ++out.outcome.succeeded;
    out.cost += cost[k];
    out.colored_middle += middle[k];
    if (directions > 0) gradient += calibration_gradient[k];
    out.ids.push_back(problem.data(k).id);
    out.maneuvers.push_back(std::move(parts[k]));
  }
  out.calibration_middle = gradient * gradient.transpose();
  out.calibration_directions = directions;
  return out;
}

}  // namespace aeroid
