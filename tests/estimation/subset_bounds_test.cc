// The separable drop bounds (subset_bounds.h) against the exact cost of
// dropping every subset D of the columns of small correlated problems, and
// the replacement search (subset_incumbents.h) against direct refits.
#include "estimation/subset_bounds.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "estimation/leaps_tree.h"
#include "estimation/subset_incumbents.h"
#include "estimation/subset_regression.h"
#include "subset_test_problems.h"

namespace aeroid {
namespace {

using internal::ExchangeSearch;
using internal::RefinedDropWeights;
using internal::ScaledCorrelationLambdaMax;
using internal::SchurTestFactors;

struct Reduced {
  Eigen::MatrixXd r;
  Eigen::VectorXd z;
  double base = 0.0;
  Eigen::VectorXd b;  // coefficients of the full fit
};

Reduced Reduce(const testing::DenseProblem& p) {
  const QrAccumulator acc = testing::AccumulateInBlocks(p, 29);
  Reduced out;
  out.r = acc.r_factor().triangularView<Eigen::Upper>();
  out.z = acc.qt_residual();
  out.base = acc.residual_sum_of_squares();
  out.b = out.r.triangularView<Eigen::Upper>().solve(out.z);
  return out;
}

// RSS of the fit on the columns not in `drop_mask`, from the dense problem
// (normal-equation free: a Householder QR of X(:,kept)).
double DenseRss(const testing::DenseProblem& p, unsigned drop_mask) {
  std::vector<int> kept;
  for (int j = 0; j < p.x.cols(); ++j)
    if (!(drop_mask >> j & 1u)) kept.push_back(j);
  if (kept.empty()) return p.y.squaredNorm();
  Eigen::MatrixXd a(p.x.rows(), kept.size());
  for (size_t j = 0; j < kept.size(); ++j) a.col(j) = p.x.col(kept[j]);
  const Eigen::VectorXd coef = a.colPivHouseholderQr().solve(p.y);
  return (p.y - a * coef).squaredNorm();
}

// Every D: cost(D) = RSS(all but D) - RSS(all) >= sum_{j in D} w_j.
void ExpectBoundHoldsForEveryDropSet(const testing::DenseProblem& p, const Eigen::VectorXd& w) {
  const int m = static_cast<int>(p.x.cols());
  const double full = DenseRss(p, 0u);
  int tight = 0;
  for (unsigned mask = 1; mask < (1u << m); ++mask) {
    double bound = 0.0;
    for (int j = 0; j < m; ++j)
      if (mask >> j & 1u) bound += w[j];
    const double cost = DenseRss(p, mask) - full;
    ASSERT_GE(cost, bound - 1e-9 * full) << "drop set " << mask;
    if (bound > 0.5 * cost) ++tight;
  }
  // Not vacuous: the bound is more than half the cost for some sets.
  EXPECT_GT(tight, 0);
}

TEST(SubsetSeparableDropBound, SchurTestFactorsBoundTheCostOfDroppingEverySet) {
  for (uint32_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    const auto p = testing::CorrelatedProblem(300, 10, 0.85, seed);
    const Reduced red = Reduce(p);
    const int m = 10;
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rinv =
        red.r.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(m, m));
    std::vector<double> v(m * m), t(m);
    SchurTestFactors(rinv.data(), m, v.data(), t.data());
    const Eigen::MatrixXd vv = rinv * rinv.transpose();
    Eigen::VectorXd w(m);
    for (int j = 0; j < m; ++j) {
      ASSERT_GT(t[j], 0.0);
      ASSERT_LE(t[j], 1.0);
      w[j] = t[j] * red.b[j] * red.b[j] / vv(j, j);
    }
    ExpectBoundHoldsForEveryDropSet(p, w);
  }
}

TEST(SubsetSeparableDropBound, RefinedWeightsAreBelowTheGramMatrixAndBoundEveryDropSet) {
  for (uint32_t seed : {4u, 5u, 6u}) {
    SCOPED_TRACE(seed);
    const auto p = testing::CorrelatedProblem(300, 11, 0.9, seed);
    const Reduced red = Reduce(p);
    const Eigen::VectorXd delta = RefinedDropWeights(red.r);
    // Delta <= R'R: the smallest eigenvalue of R'R - Delta is >= 0 (up to
    // rounding relative to the Gram matrix).
    const Eigen::MatrixXd gram = red.r.transpose() * red.r;
    Eigen::MatrixXd diff = gram;
    diff.diagonal() -= delta;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(diff);
    EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-10 * gram.diagonal().maxCoeff());
    // At least as strong on average as the Schur test it starts from.
    const Eigen::MatrixXd v = gram.inverse();
    Eigen::VectorXd w(11), schur_t(11), t(11);
    const Eigen::VectorXd sd = v.diagonal().cwiseSqrt();
    const Eigen::MatrixXd c = sd.cwiseInverse().asDiagonal() * v * sd.cwiseInverse().asDiagonal();
    for (int j = 0; j < 11; ++j) {
      w[j] = delta[j] * red.b[j] * red.b[j];
      t[j] = delta[j] * v(j, j);
      schur_t[j] = 1.0 / c.row(j).cwiseAbs().sum();
    }
    EXPECT_LE(ScaledCorrelationLambdaMax(c, t), 1.0 + 1e-9);
    EXPECT_GE(t.sum(), schur_t.sum());
    ExpectBoundHoldsForEveryDropSet(p, w);
  }
}

TEST(SubsetExchangeSearch, ReportsTheTrueRssAndEndsWhereNoSingleSwapImproves) {
  const auto p = testing::CorrelatedProblem(250, 12, 0.8, 7);
  const Reduced red = Reduce(p);
  for (int k : {1, 3, 6, 11}) {
    SCOPED_TRACE(k);
    std::vector<int> start;
    for (int j = 0; j < k; ++j) start.push_back(j);  // a poor start on purpose
    const auto got = ExchangeSearch(red.r, red.z, red.base, start);
    ASSERT_EQ(static_cast<int>(got.positions.size()), k);
    unsigned in_mask = 0;
    for (int j : got.positions) in_mask |= 1u << j;
    const unsigned all = (1u << 12) - 1;
    EXPECT_NEAR(got.rss, DenseRss(p, all & ~in_mask), 1e-9 * got.rss);
    for (int i : got.positions)
      for (int j = 0; j < 12; ++j) {
        if (in_mask >> j & 1u) continue;
        const unsigned swapped = (in_mask & ~(1u << i)) | (1u << j);
        EXPECT_GE(DenseRss(p, all & ~swapped), got.rss * (1 - 1e-9)) << "swap " << i << "->" << j;
      }
  }
}

TEST(SubsetSeparableDropBound, PrunesNodesWithoutChangingAnyBestSubset) {
  // 30 columns: on smaller problems the tree's own RSS bounds already leave
  // too few nodes for the separable bound to remove.
  const int m = 30;
  const auto p = testing::CorrelatedProblem(600, m, 0.9, 21);
  const Reduced red = Reduce(p);
  internal::LeapsTreeInput in;
  in.r = red.r;
  in.z = red.z;
  in.base_rss = red.base;
  for (int j = 0; j < m; ++j) in.ids.push_back(j);
  in.max_size = m;
  in.num_best = 2;
  const internal::LeapsTreeOutput with = internal::RunLeapsTree(in);
  in.separable_bounds = false;
  const internal::LeapsTreeOutput without = internal::RunLeapsTree(in);
  ASSERT_TRUE(with.completed && without.completed);
  for (int k = 0; k <= m; ++k) {
    ASSERT_EQ(with.best[k].size(), without.best[k].size()) << "size " << k;
    for (size_t r = 0; r < with.best[k].size(); ++r) {
      EXPECT_EQ(with.best[k][r].columns, without.best[k][r].columns) << "size " << k;
      EXPECT_NEAR(with.best[k][r].rss, without.best[k][r].rss, 1e-12 * red.base) << "size " << k;
    }
  }
  EXPECT_LT(with.nodes_expanded, without.nodes_expanded)
      << with.nodes_expanded << " vs " << without.nodes_expanded;
}

}  // namespace
}  // namespace aeroid
