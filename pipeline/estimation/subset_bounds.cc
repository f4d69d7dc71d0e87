// Separable lower bounds on the cost of dropping columns (see
// subset_bounds.h for the argument): Schur-test factors at a node, and the
// refined factors computed once for the root model.
#include "estimation/subset_bounds.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "core/error.h"

namespace aeroid::internal {

void SchurTestFactors(const double* rinv, int m, double* v, double* t) {
  // V = R^-1 R^-T; row j of R^-1 is nonzero from column j on.
  for (int j = 0; j < m; ++j) {
    const double* xj = rinv + static_cast<size_t>(j) * m;
    for (int k = j; k < m; ++k) {
      const double* xk = rinv + static_cast<size_t>(k) * m;
      double s = 0.0;
      for (int l = k; l < m; ++l) s += xj[l] * xk[l];
      v[static_cast<size_t>(j) * m + k] = s;
      v[static_cast<size_t>(k) * m + j] = s;
    }
  }
  for (int j = 0; j < m; ++j) t[j] = 0.0;
  for (int j = 0; j < m; ++j) {
    const double sj = std::sqrt(v[static_cast<size_t>(j) * m + j]);
    for (int k = j; k < m; ++k) {
      const double sk = std::sqrt(v[static_cast<size_t>(k) * m + k]);
      const double c = std::abs(v[static_cast<size_t>(j) * m + k]) / (sj * sk);
      t[j] += c;
      if (k != j) t[k] += c;
    }
  }
  // Row sums are >= 1 (the unit diagonal); the factor is 1 / row sum, a
  // hair smaller so rounding in V cannot make the bound exceed the cost.
  for (int j = 0; j < m; ++j) t[j] = (1.0 - 1e-9) / t[j];
}

double ScaledCorrelationLambdaMax(const Eigen::MatrixXd& c, const Eigen::VectorXd& t) {
  const Eigen::VectorXd s = t.cwiseSqrt();
  const Eigen::MatrixXd q = s.asDiagonal() * c * s.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(q, Eigen::EigenvaluesOnly);
  return eig.eigenvalues().maxCoeff();
}

namespace {

// True when I - T^1/2 C T^1/2 is positive definite; *m gets its inverse.
bool Interior(const Eigen::MatrixXd& c, const Eigen::VectorXd& x, Eigen::MatrixXd* m) {
  const Eigen::VectorXd s = (0.5 * x.array()).exp().matrix();
  const int n = static_cast<int>(x.size());
  Eigen::MatrixXd a = -(s.asDiagonal() * c * s.asDiagonal());
  a.diagonal().array() += 1.0;
  Eigen::LLT<Eigen::MatrixXd> llt(a);
  if (llt.info() != Eigen::Success) return false;
  if (m) *m = llt.solve(Eigen::MatrixXd::Identity(n, n));
  return true;
}

}  // namespace

Eigen::VectorXd RefinedDropWeights(const Eigen::MatrixXd& r) {
  const int m = static_cast<int>(r.rows());
  AEROID_CHECK(r.cols() == m);
  if (m == 0) return Eigen::VectorXd();
  const Eigen::MatrixXd rinv =
      r.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(m, m));
  const Eigen::MatrixXd v = rinv * rinv.transpose();
  const Eigen::VectorXd sd = v.diagonal().cwiseSqrt();
  const Eigen::MatrixXd c = sd.cwiseInverse().asDiagonal() * v * sd.cwiseInverse().asDiagonal();

  // Start: the Schur-test factors, pulled inside the feasible set.
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rinv_rows = rinv;
  std::vector<double> v_scratch(static_cast<size_t>(m) * m), schur(m);
  SchurTestFactors(rinv_rows.data(), m, v_scratch.data(), schur.data());
  Eigen::VectorXd x(m);
  for (int j = 0; j < m; ++j) x[j] = std::log(0.5 * schur[j]);
  // Barrier ascent of sum_j x_j + mu log det(I - Q), x = log t, Q = T^1/2 C T^1/2.
  // With M = (I - Q)^-1: gradient 1 - mu (M_jj - 1), Hessian -mu M o (M - I)
  // (Hadamard product of positive definite matrices: concave), damped Newton.
  Eigen::MatrixXd minv;
  if (Interior(c, x, &minv)) {
    for (double mu : {1.0, 0.3, 0.1, 0.03, 0.01, 0.003}) {
      for (int it = 0; it < 12; ++it) {
        Eigen::VectorXd g(m);
        for (int j = 0; j < m; ++j) g[j] = 1.0 - mu * (minv(j, j) - 1.0);
        Eigen::MatrixXd h = mu * minv.cwiseProduct(minv - Eigen::MatrixXd::Identity(m, m));
        h.diagonal().array() += 1e-12;
        const Eigen::VectorXd d = h.ldlt().solve(g);
        if (!d.allFinite()) break;
        double step = 1.0;
        bool moved = false;
        for (int ls = 0; ls < 30 && !moved; ++ls, step *= 0.5) {
          const Eigen::VectorXd xn = x + step * d;
          Eigen::MatrixXd mn;
          if (Interior(c, xn, &mn)) x = xn, minv = std::move(mn), moved = true;
        }
        if (!moved || step * d.cwiseAbs().maxCoeff() < 1e-6) break;
      }
    }
  }
  Eigen::VectorXd t = x.array().exp().matrix();
  // Whatever the ascent did, scale onto the boundary with a safety margin:
  // lambda_max(T^1/2 C T^1/2) = 1 - 1e-6 after this (eigenvalues are
  // backward stable to ~m eps, far inside the margin).
  const double lmax = ScaledCorrelationLambdaMax(c, t);
  AEROID_CHECK(lmax > 0.0 && std::isfinite(lmax));
  t *= (1.0 - 1e-6) / lmax;
  Eigen::VectorXd delta(m);
  for (int j = 0; j < m; ++j) delta[j] = std::min(t[j], 1.0) / v(j, j);
  return delta;
}

}  // namespace aeroid::internal
