// The per-maneuver normal equations' Gram matrix J^T J (SymmetricGram)
// against Eigen's general product.
#include "estimation/maneuver_normal_equations.h"

#include <random>
#include <utility>

#include <gtest/gtest.h>

namespace aeroid::internal {
namespace {

Eigen::MatrixXd RandomJacobian(Eigen::Index m, Eigen::Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> d(0.0, 1.0);
  Eigen::MatrixXd j(m, n);
  for (Eigen::Index i = 0; i < j.size(); ++i) j.data()[i] = d(rng) * (1.0 + (i % 7));
  return j;
}

TEST(SymmetricGram, IsJTransposeJOnEveryShapeOfBlock) {
  // Column counts that leave one, two or three columns after the four by
  // two blocks, and row counts that are not multiples of four.
  const std::pair<Eigen::Index, Eigen::Index> shapes[] = {{1003, 7}, {4, 1},  {3, 2}, {601, 90},
                                                          {10, 5},   {17, 6}, {1, 3}};
  for (auto [m, n] : shapes) {
    const Eigen::MatrixXd j = RandomJacobian(m, n, static_cast<unsigned>(m + n));
    const Eigen::MatrixXd g = SymmetricGram(j);
    const Eigen::MatrixXd want = j.transpose() * j;
    ASSERT_EQ(g.rows(), n);
    ASSERT_EQ(g.cols(), n);
    EXPECT_LT((g - want).cwiseAbs().maxCoeff(), 1e-13 * want.cwiseAbs().maxCoeff())
        << m << " x " << n;
    EXPECT_TRUE(g == g.transpose()) << m << " x " << n;  // symmetric to the bit
  }
}

TEST(SymmetricGram, IsEmptyForNoColumnsAndZeroForNoRows) {
  EXPECT_EQ(SymmetricGram(Eigen::MatrixXd(5, 0)).size(), 0);
  const Eigen::MatrixXd g = SymmetricGram(Eigen::MatrixXd(0, 3));
  ASSERT_EQ(g.rows(), 3);
  EXPECT_TRUE(g.isZero(0.0));
}

}  // namespace
}  // namespace aeroid::internal
