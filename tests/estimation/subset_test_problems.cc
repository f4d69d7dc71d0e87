// Synthetic problems and the exhaustive reference (see subset_test_problems.h).
#include "subset_test_problems.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Householder>
#include <Eigen/QR>
#include <Eigen/SVD>

namespace aeroid::testing {

DenseProblem RandomProblem(int n, int p, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  DenseProblem out;
  out.x.resize(n, p);
  for (int j = 0; j < p; ++j)
    for (int i = 0; i < n; ++i) out.x(i, j) = g(rng);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(p);
  for (int j = 0; j < p; j += 3) b[j] = (j % 2 ? 1.0 : -0.7) * (1.0 + 0.3 * j);
  out.y = out.x * b;
  for (int i = 0; i < n; ++i) out.y[i] += 0.8 * g(rng);
  return out;
}

DenseProblem IllConditionedProblem(int n, int p, double condition, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd a(n, p), b(p, p);
  for (int j = 0; j < p; ++j)
    for (int i = 0; i < n; ++i) a(i, j) = g(rng);
  for (int j = 0; j < p; ++j)
    for (int i = 0; i < p; ++i) b(i, j) = g(rng);
  Eigen::HouseholderQR<Eigen::MatrixXd> qa(a), qb(b);
  Eigen::MatrixXd u = qa.householderQ() * Eigen::MatrixXd::Identity(n, p);
  Eigen::MatrixXd v = qb.householderQ() * Eigen::MatrixXd::Identity(p, p);
  Eigen::VectorXd s(p);
  for (int j = 0; j < p; ++j) s[j] = std::pow(condition, -double(j) / (p - 1));
  DenseProblem out;
  out.x = u * s.asDiagonal() * v.transpose() * std::sqrt(double(n));
  // Near-collinear pairs: column 2j+1 close to column 2j.
  for (int j = 0; j + 1 < p; j += 4) out.x.col(j + 1) = out.x.col(j) + 1e-3 * out.x.col(j + 1);
  Eigen::VectorXd coef = Eigen::VectorXd::Zero(p);
  for (int j = 0; j < p; j += 2) coef[j] = 1.0 + 0.1 * j;
  out.y = out.x * coef;
  for (int i = 0; i < n; ++i) out.y[i] += 0.05 * g(rng);
  return out;
}

DenseProblem CorrelatedProblem(int n, int p, double rho, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  DenseProblem out;
  out.x.resize(n, p);
  const double s = std::sqrt(1.0 - rho * rho);
  for (int i = 0; i < n; ++i) {
    out.x(i, 0) = g(rng);
    for (int j = 1; j < p; ++j) out.x(i, j) = rho * out.x(i, j - 1) + s * g(rng);
  }
  Eigen::VectorXd b = Eigen::VectorXd::Zero(p);
  for (int j = 1; j < p; j += 4) b[j] = (j % 3 ? 0.5 : -0.4);
  out.y = out.x * b;
  for (int i = 0; i < n; ++i) out.y[i] += 0.3 * g(rng);
  return out;
}

QrAccumulator AccumulateInBlocks(const DenseProblem& problem, int block_rows) {
  QrAccumulator acc(static_cast<int>(problem.x.cols()));
  for (Eigen::Index i = 0; i < problem.x.rows(); i += block_rows) {
    const Eigen::Index m = std::min<Eigen::Index>(block_rows, problem.x.rows() - i);
    acc.AddRows(problem.x.middleRows(i, m), problem.y.segment(i, m));
  }
  return acc;
}

std::vector<std::vector<ExhaustiveEntry>> ExhaustiveBestSubsets(const DenseProblem& problem,
                                                                const std::vector<int>& candidates,
                                                                const std::vector<int>& forced,
                                                                int num_best) {
  const int m = static_cast<int>(candidates.size());
  const int f = static_cast<int>(forced.size());
  // Reduce once to the (f+m) x (f+m) triangle by an independent Householder
  // QR of the dense [X(:, forced+candidates) y]; each subset is then a small QR.
  const Eigen::Index n = problem.x.rows();
  Eigen::MatrixXd a(n, f + m + 1);
  for (int j = 0; j < f; ++j) a.col(j) = problem.x.col(forced[j]);
  for (int j = 0; j < m; ++j) a.col(f + j) = problem.x.col(candidates[j]);
  a.col(f + m) = problem.y;
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  const int q = f + m + 1;
  Eigen::MatrixXd t = qr.matrixQR().topRows(q).triangularView<Eigen::Upper>();
  const double tail = t(f + m, f + m) * t(f + m, f + m);  // rss with all columns
  std::vector<std::vector<ExhaustiveEntry>> best(m + 1);
  auto record = [&](double rss, const std::vector<int>& picked) {
    ExhaustiveEntry e{rss, {}};
    for (int j : picked) e.columns.push_back(candidates[j]);
    std::sort(e.columns.begin(), e.columns.end());
    auto& list = best[e.columns.size()];
    list.insert(std::upper_bound(list.begin(), list.end(), rss,
                                 [](double v, const ExhaustiveEntry& x) { return v < x.rss; }),
                std::move(e));
    if (static_cast<int>(list.size()) > num_best) list.pop_back();
  };
  // Inclusion tree: at depth d the picked columns are triangularised in the
  // first f + d rows by Householder reflections; the RSS is the norm of the
  // rest of the right-hand side. Every subset is one node.
  const int rows = q - 1;
  Eigen::MatrixXd work = t.topRows(rows);
  for (int j = 0; j < f; ++j) {  // forced columns first
    Eigen::VectorXd ess;
    double tau, beta;
    work.col(j).tail(rows - j).makeHouseholder(ess, tau, beta);
    Eigen::VectorXd ws(q);
    work.bottomRows(rows - j).applyHouseholderOnTheLeft(ess, tau, ws.data());
  }
  std::vector<Eigen::MatrixXd> level(m + 1, work);
  std::vector<int> picked;
  auto visit = [&](auto&& self, int d, int next) -> void {
    const Eigen::MatrixXd& w = level[d];
    record(tail + w.col(f + m).tail(rows - f - d).squaredNorm(), picked);
    for (int j = next; j < m; ++j) {
      Eigen::MatrixXd& c = level[d + 1];
      c = w;
      const int row = f + d, col = f + j;
      Eigen::VectorXd ess, ws(q);
      double tau, beta;
      c.col(col).tail(rows - row).makeHouseholder(ess, tau, beta);
      c.bottomRows(rows - row).applyHouseholderOnTheLeft(ess, tau, ws.data());
      picked.push_back(j);
      self(self, d + 1, j + 1);
      picked.pop_back();
    }
  };
  visit(visit, 0, 0);
  return best;
}

}  // namespace aeroid::testing
