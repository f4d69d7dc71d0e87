// Cramer-Rao bounds, white and coloured, correlations and identifiability of
// the global parameters (see ComputeParameterStatistics in multi_maneuver_lm.h).
//
// The information matrix of the globals with the locals eliminated is the
// undamped Schur complement S. It is scaled to unit diagonal (so the test is
// on correlations, not units), eigen-decomposed, and eigenvalues below
// 1e-12 of the largest count as null directions: globals with a large share in
// a null direction are reported unidentifiable and get an infinite bound
// instead of a meaningless number.
//
// The coloured bound (colored_residuals.h) needs each maneuver's Jacobian
// once more: it is formed in the same parallel pass that forms the normals,
// on the global columns projected off the maneuver's local ones
// (Jt = Jg - Jl H_ll^-1 H_lg, so that Jt'Jt is that maneuver's share of S and
// the covariance is that of the globals with the locals estimated), and the
// per-maneuver middle matrices are summed in maneuver order.
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "core/error.h"
#include "estimation/colored_residuals.h"
#include "estimation/maneuver_normal_equations.h"
#include "estimation/multi_maneuver_lm.h"

namespace aeroid {

ParameterStatistics ComputeParameterStatistics(const MultiManeuverProblem& problem,
                                               const MultiManeuverEstimate& estimate,
                                               const LmOptions& options) {
  const int m = problem.num_maneuvers(), g = problem.num_global();
  std::vector<bool> fixed =
      estimate.global_fixed.empty() ? std::vector<bool>(g, false) : estimate.global_fixed;
  std::vector<int> free_index;
  for (int i = 0; i < g; ++i)
    if (!fixed[i]) free_index.push_back(i);
  const int p = static_cast<int>(free_index.size());

  // Normals, and each maneuver's coloured middle matrix on the free globals.
  std::vector<bool> skip(m, false);
  std::vector<internal::ManeuverNormals> normals;
  std::vector<Eigen::MatrixXd> middle(m);
  const int draws = problem.num_input_noise_draws();
  std::vector<Eigen::MatrixXd> input_gradient(m);
  const int perturbations = problem.num_data_perturbations();
  std::vector<Eigen::MatrixXd> calibration_gradient(m);
  auto colored = [&](int k, const ManeuverResiduals& r, const internal::ManeuverNormals& n) {
    if (p == 0) return;
    Eigen::MatrixXd jt(r.residuals.size(), p);
    for (int a = 0; a < p; ++a) jt.col(a) = r.jac_global.col(free_index[a]);
    if (n.h_ll.rows() > 0) {
      const Eigen::MatrixXd x = internal::LocalEliminationGain(n);
      Eigen::MatrixXd x_free(x.rows(), p);
      for (int a = 0; a < p; ++a) x_free.col(a) = x.col(free_index[a]);
      jt.noalias() -= r.jac_local * x_free;
    }
    middle[k] = ColoredResidualMiddle(r.residuals, r.channels_per_sample, r.measured, jt);
    // Input-noise draws: Jt' (r(draw) - r) per draw, at the same estimate.
    if (draws > 0) {
      input_gradient[k].setZero(p, draws);
      ManeuverResiduals rb;
      for (int d = 0; d < draws; ++d)
        if (problem.EvaluateWithInputNoise(k, d, estimate.global, estimate.local[k], &rb) &&
            rb.residuals.size() == r.residuals.size())
          input_gradient[k].col(d).noalias() = jt.transpose() * (rb.residuals - r.residuals);
    }
    // Data perturbations: Jt' (r(+j) - r(-j)) / 2 per direction.
    if (perturbations > 0) {
      calibration_gradient[k].setZero(p, perturbations);
      ManeuverResiduals plus, minus;
      for (int j = 0; j < perturbations; ++j)
        if (problem.EvaluateWithDataPerturbation(k, j, +1.0, estimate.global, estimate.local[k],
                                                 &plus) &&
            problem.EvaluateWithDataPerturbation(k, j, -1.0, estimate.global, estimate.local[k],
                                                 &minus) &&
            plus.residuals.size() == r.residuals.size() &&
            minus.residuals.size() == r.residuals.size())
          calibration_gradient[k].col(j).noalias() =
              0.5 * (jt.transpose() * (plus.residuals - minus.residuals));
    }
  };
  internal::EvaluateNormals(problem, estimate, skip, options.num_threads, &normals, colored);
  double cost = 0.0;
  int n_res = 0, n_free = 0;
  for (int k = 0; k < m; ++k) {
    if (!normals[k].ok) {
      skip[k] = true;
      continue;
    }
    cost += normals[k].cost;
    n_res += normals[k].num_residuals;
    for (int j = 0; j < problem.num_local(k); ++j)
      if (estimate.local_fixed.empty() || !estimate.local_fixed[k][j]) ++n_free;
  }
  ParameterStatistics st;
  st.crlb_white = Eigen::VectorXd::Zero(g);
  st.crlb_colored = Eigen::VectorXd::Zero(g);
  st.covariance_white = Eigen::MatrixXd::Zero(g, g);
  st.covariance_colored = Eigen::MatrixXd::Zero(g, g);
  st.crlb_input = Eigen::VectorXd::Zero(g);
  st.covariance_input = Eigen::MatrixXd::Zero(g, g);
  st.crlb_calibration = Eigen::VectorXd::Zero(g);
  st.covariance_calibration = Eigen::MatrixXd::Zero(g, g);
  st.correlation = Eigen::MatrixXd::Zero(g, g);
  st.num_free = p;
  n_free += p;
  st.num_residuals = n_res;
  st.num_parameters = n_free;
  st.residual_variance = n_res > n_free ? 2.0 * cost / (n_res - n_free) : 0.0;
  if (p == 0 || n_res == 0) return st;

  internal::ReducedSystem sys =
      internal::ReduceToGlobals(normals, skip, fixed, 0.0, options.num_threads);
  Eigen::MatrixXd s(p, p);
  for (int a = 0; a < p; ++a)
    for (int b = 0; b < p; ++b) s(a, b) = sys.s(free_index[a], free_index[b]);
  Eigen::VectorXd scale(p);
  // Information the per-maneuver parameters leave to a global one: its
  // reduced diagonal against its own. A global that some local reproduces
  // exactly (a heading bias and the free initial heading) keeps only the
  // rounding of the elimination, of order 1e-16 of its own; the unit
  // diagonal of c below would make that residue look like information.
  Eigen::VectorXd own = Eigen::VectorXd::Zero(g);
  for (int k = 0; k < m; ++k)
    if (!skip[k] && normals[k].ok) own += normals[k].h_gg.diagonal();
  for (int a = 0; a < p; ++a)
    scale[a] = s(a, a) > 1e-10 * own[free_index[a]] ? 1.0 / std::sqrt(s(a, a)) : 0.0;
  Eigen::MatrixXd c = scale.asDiagonal() * s * scale.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(c);
  const Eigen::VectorXd& ev = eig.eigenvalues();
  const double tol = 1e-12 * std::max(ev.maxCoeff(), 1e-300);
  Eigen::VectorXd inv(p);
  std::vector<bool> null_param(p, false);
  for (int j = 0; j < p; ++j) {
    if (ev[j] > tol) {
      inv[j] = 1.0 / ev[j];
      ++st.rank;
    } else {
      inv[j] = 0.0;
      for (int a = 0; a < p; ++a)
        if (std::abs(eig.eigenvectors()(a, j)) > 0.1) null_param[a] = true;
    }
  }
  for (int a = 0; a < p; ++a)
    if (scale[a] == 0.0) null_param[a] = true;  // no information at all
  // S^+ (the pseudo-inverse on the identifiable directions).
  const Eigen::MatrixXd s_inv = scale.asDiagonal() * eig.eigenvectors() * inv.asDiagonal() *
                                eig.eigenvectors().transpose() * scale.asDiagonal();
  Eigen::MatrixXd mid = Eigen::MatrixXd::Zero(p, p);
  for (int k = 0; k < m; ++k)
    if (!skip[k] && middle[k].size() > 0) mid += middle[k];
  // The same degrees-of-freedom factor as s^2 = 2L / (N - p), so that white
  // residuals of equal variance on every channel give the white covariance.
  const double dof = n_res > n_free ? static_cast<double>(n_res) / (n_res - n_free) : 1.0;
  Eigen::MatrixXd cov_colored = dof * s_inv * mid * s_inv;
  // The estimates' scatter from data changes: each column of the maneuvers'
  // summed gradients Jt' dr is one Gauss-Newton step S^-1 Jt' dr, and the
  // covariance is sum d d' / divisor (input-noise draws: their mean;
  // calibration directions: their sum).
  auto step_covariance = [&](const std::vector<Eigen::MatrixXd>& gradient, int columns,
                             double divisor) {
    Eigen::MatrixXd grad = Eigen::MatrixXd::Zero(p, columns);
    for (int k = 0; k < m; ++k)
      if (!skip[k] && gradient[k].size() > 0) grad += gradient[k];
    const Eigen::MatrixXd step = s_inv * grad;
    return Eigen::MatrixXd(step * step.transpose() / divisor);
  };
  const Eigen::MatrixXd cov_input =
      draws > 0 ? step_covariance(input_gradient, draws, draws) : Eigen::MatrixXd::Zero(p, p);
  const Eigen::MatrixXd cov_calibration = perturbations > 0
                                              ? step_covariance(calibration_gradient, perturbations, 1.0)
                                              : Eigen::MatrixXd::Zero(p, p);
  cov_colored += cov_input + cov_calibration;
  cov_colored = 0.5 * (cov_colored + cov_colored.transpose()).eval();
  const double inf = std::numeric_limits<double>::infinity();
  for (int a = 0; a < p; ++a) {
    const int i = free_index[a];
    if (null_param[a]) st.unidentifiable.push_back(i);
    for (int b = 0; b < p; ++b) {
      st.covariance_white(i, free_index[b]) = st.residual_variance * s_inv(a, b);
      st.covariance_colored(i, free_index[b]) = cov_colored(a, b);
      st.covariance_input(i, free_index[b]) = cov_input(a, b);
      st.covariance_calibration(i, free_index[b]) = cov_calibration(a, b);
    }
    st.crlb_input[i] = null_param[a] ? inf : std::sqrt(std::max(cov_input(a, a), 0.0));
    st.crlb_calibration[i] =
        null_param[a] ? inf : std::sqrt(std::max(cov_calibration(a, a), 0.0));
    st.crlb_white[i] = null_param[a] ? inf : std::sqrt(std::max(st.covariance_white(i, i), 0.0));
    st.crlb_colored[i] =
        null_param[a] ? inf : std::sqrt(std::max(st.covariance_colored(i, i), 0.0));
  }
  for (int a = 0; a < p; ++a)
    for (int b = 0; b < p; ++b) {
      const int i = free_index[a], j = free_index[b];
      const double d = std::sqrt(s_inv(a, a) * s_inv(b, b));
      st.correlation(i, j) =
          (d > 0 && !null_param[a] && !null_param[b]) ? s_inv(a, b) / d : (i == j ? 1.0 : 0.0);
    }
  return st;
}

}  // namespace aeroid
