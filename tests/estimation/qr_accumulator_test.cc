// The streaming QR accumulator against a dense Householder least-squares fit:
// same RSS and coefficients whatever the block size, exact merges and
// leave-one-out merges, and an InputError for non-finite rows.
#include "estimation/qr_accumulator.h"

#include <gtest/gtest.h>
#include <Eigen/QR>

#include "core/error.h"
#include "estimation/subset_regression.h"
#include "subset_test_problems.h"

namespace aeroid {
namespace {

TEST(QrAccumulator, GivesTheDenseLeastSquaresFitWhateverTheBlockSize) {
  const auto problem = testing::IllConditionedProblem(1500, 12, 1e6, 11);
  const Eigen::VectorXd dense = problem.x.colPivHouseholderQr().solve(problem.y);
  const double dense_rss = (problem.x * dense - problem.y).squaredNorm();
  for (int block : {1, 7, 100, 1500}) {
    const QrAccumulator acc = testing::AccumulateInBlocks(problem, block);
    EXPECT_EQ(acc.num_rows(), 1500);
    // Condition ~1e9 with the near-collinear pairs: RSS agrees to ~1e-8.
    EXPECT_NEAR(acc.residual_sum_of_squares(), dense_rss, 1e-7 * dense_rss) << block;
    EXPECT_NEAR(acc.total_sum_of_squares(), problem.y.squaredNorm(),
                1e-12 * problem.y.squaredNorm());
    std::vector<int> all;
    for (int j = 0; j < 12; ++j) all.push_back(j);
    const SubsetFit fit = FitColumns(acc, all);
    EXPECT_LT((fit.coefficients - dense).norm(), 1e-6 * dense.norm()) << block;
    // R'R = X'X (to rounding), R upper triangular.
    const Eigen::MatrixXd& r = acc.r_factor();
    EXPECT_EQ(r.triangularView<Eigen::StrictlyLower>().toDenseMatrix().norm(), 0.0);
    const Eigen::MatrixXd xtx = problem.x.transpose() * problem.x;
    EXPECT_LT((r.transpose() * r - xtx).norm(), 1e-10 * xtx.norm());
  }
}

TEST(QrAccumulator, SumOfSquaresAtMatchesTheDenseResidualForAnyCoefficients) {
  const auto problem = testing::RandomProblem(300, 6, 12);
  const QrAccumulator acc = testing::AccumulateInBlocks(problem, 64);
  Eigen::VectorXd b(3);
  b << 0.3, -1.2, 2.0;
  const std::vector<int> cols = {4, 0, 2};
  Eigen::VectorXd pred = Eigen::VectorXd::Zero(300);
  for (int i = 0; i < 3; ++i) pred += problem.x.col(cols[i]) * b[i];
  const double want = (pred - problem.y).squaredNorm();
  EXPECT_NEAR(acc.SumOfSquaresAt(cols, b), want, 1e-10 * want);
}

TEST(QrAccumulator, MergesExactlyAndLeavesEachPartOut) {
  const auto problem = testing::RandomProblem(400, 5, 13);
  std::vector<QrAccumulator> parts;
  for (int g = 0; g < 4; ++g) {
    parts.emplace_back(5);
    parts.back().AddRows(problem.x.middleRows(100 * g, 100), problem.y.segment(100 * g, 100));
  }
  const QrAccumulator whole = testing::AccumulateInBlocks(problem, 400);
  const QrAccumulator merged = MergeAll(parts);
  EXPECT_EQ(merged.num_rows(), 400);
  EXPECT_NEAR(merged.residual_sum_of_squares(), whole.residual_sum_of_squares(),
              1e-10 * whole.residual_sum_of_squares());
  const auto loo = LeaveOneOutMerges(parts);
  ASSERT_EQ(loo.size(), 4u);
  for (int g = 0; g < 4; ++g) {
    Eigen::MatrixXd x(300, 5);
    Eigen::VectorXd y(300);
    for (int h = 0, row = 0; h < 4; ++h) {
      if (h == g) continue;
      x.middleRows(row, 100) = problem.x.middleRows(100 * h, 100);
      y.segment(row, 100) = problem.y.segment(100 * h, 100);
      row += 100;
    }
    const double want = (x * x.colPivHouseholderQr().solve(y) - y).squaredNorm();
    EXPECT_EQ(loo[g].num_rows(), 300);
    EXPECT_NEAR(loo[g].residual_sum_of_squares(), want, 1e-10 * want) << g;
  }
}

TEST(QrAccumulator, RejectsANonFiniteJacobianEntryNamingRowAndColumn) {
  QrAccumulator acc(3);
  Eigen::MatrixXd j = Eigen::MatrixXd::Ones(4, 3);
  j(2, 1) = std::numeric_limits<double>::quiet_NaN();
  try {
    acc.AddRows(j, Eigen::VectorXd::Ones(4));
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.where().find("row 2, column 1"), std::string::npos) << e.what();
  }
  EXPECT_EQ(acc.num_rows(), 0);
}

}  // namespace
}  // namespace aeroid
