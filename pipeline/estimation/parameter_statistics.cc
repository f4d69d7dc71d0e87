// Cramer-Rao bounds, correlations and identifiability of the global
// parameters (see ComputeParameterStatistics in multi_maneuver_lm.h).
//
// The information matrix of the globals with the locals eliminated is the
// undamped Schur complement S. It is scaled to unit diagonal (so the test is
// on correlations, not units), eigen-decomposed, and eigenvalues below
// 1e-12 of the largest count as null directions: globals with a large share in
// a null direction are reported unidentifiable and get an infinite bound
// instead of a meaningless number.
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "core/error.h"
#include "estimation/maneuver_normal_equations.h"
#include "estimation/multi_maneuver_lm.h"

namespace aeroid {

ParameterStatistics ComputeParameterStatistics(const MultiManeuverProblem& problem,
                                               const MultiManeuverEstimate& estimate,
                                               const LmOptions& options) {
  const int m = problem.num_maneuvers(), g = problem.num_global();
  std::vector<bool> skip(m, false);
  std::vector<internal::ManeuverNormals> normals;
  internal::EvaluateNormals(problem, estimate, skip, options.num_threads, &normals);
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
  std::vector<bool> fixed =
      estimate.global_fixed.empty() ? std::vector<bool>(g, false) : estimate.global_fixed;
  ParameterStatistics st;
  st.std_error = Eigen::VectorXd::Zero(g);
  st.std_error_scaled = Eigen::VectorXd::Zero(g);
  st.covariance = Eigen::MatrixXd::Zero(g, g);
  st.correlation = Eigen::MatrixXd::Zero(g, g);
  std::vector<int> free_index;
  for (int i = 0; i < g; ++i)
    if (!fixed[i]) free_index.push_back(i);
  st.num_free = static_cast<int>(free_index.size());
  n_free += st.num_free;
  st.residual_variance = n_res > n_free ? 2.0 * cost / (n_res - n_free) : 0.0;
  if (free_index.empty() || n_res == 0) return st;

  internal::ReducedSystem sys =
      internal::ReduceToGlobals(normals, skip, fixed, 0.0, options.num_threads);
  const int p = st.num_free;
  Eigen::MatrixXd s(p, p);
  for (int a = 0; a < p; ++a)
    for (int b = 0; b < p; ++b) s(a, b) = sys.s(free_index[a], free_index[b]);
  Eigen::VectorXd scale(p);
  for (int a = 0; a < p; ++a) scale[a] = s(a, a) > 0 ? 1.0 / std::sqrt(s(a, a)) : 0.0;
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
  Eigen::MatrixXd cov_scaled =
      eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
  Eigen::MatrixXd cov = scale.asDiagonal() * cov_scaled * scale.asDiagonal();
  for (int a = 0; a < p; ++a) {
    const int i = free_index[a];
    if (null_param[a]) st.unidentifiable.push_back(i);
    for (int b = 0; b < p; ++b) st.covariance(i, free_index[b]) = cov(a, b);
  }
  const double inf = std::numeric_limits<double>::infinity();
  for (int a = 0; a < p; ++a) {
    const int i = free_index[a];
    const double var = st.covariance(i, i);
    st.std_error[i] = null_param[a] ? inf : std::sqrt(std::max(var, 0.0));
    st.std_error_scaled[i] = st.std_error[i] * std::sqrt(st.residual_variance);
  }
  for (int a = 0; a < p; ++a)
    for (int b = 0; b < p; ++b) {
      const int i = free_index[a], j = free_index[b];
      const double d = std::sqrt(st.covariance(i, i) * st.covariance(j, j));
      st.correlation(i, j) = (d > 0 && !null_param[a] && !null_param[b]) ? st.covariance(i, j) / d
                                                                         : (i == j ? 1.0 : 0.0);
    }
  return st;
}

}  // namespace aeroid
