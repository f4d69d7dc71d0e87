// Central differences agree with closed-form Jacobians to O(h^2).
#include "core/numeric_diff.h"

#include <gtest/gtest.h>

namespace aeroid {
namespace {

TEST(CentralDifferenceJacobian, MatchesTheClosedFormJacobianOfASmoothMap) {
  auto f = [](const Eigen::VectorXd& x) {
    Eigen::VectorXd y(2);
    y << std::sin(x[0]) * x[1], std::exp(0.5 * x[1]) + x[0] * x[0] * x[2];
    return y;
  };
  Eigen::VectorXd x(3);
  x << 0.3, -1.2, 2.0;
  Eigen::MatrixXd exact(2, 3);
  exact << std::cos(x[0]) * x[1], std::sin(x[0]), 0.0, 2 * x[0] * x[2], 0.5 * std::exp(0.5 * x[1]),
      x[0] * x[0];
  EXPECT_LT(MaxRelativeError(CentralDifferenceJacobian(f, x), exact), 1e-8);
}

TEST(MaxRelativeError, IsRelativeForLargeEntriesAndAbsoluteForSmallOnes) {
  Eigen::MatrixXd a(1, 2), b(1, 2);
  a << 1000.5, 0.25;
  b << 1000.0, 0.0;
  EXPECT_NEAR(MaxRelativeError(a, b), 0.25, 1e-12);
}

}  // namespace
}  // namespace aeroid
