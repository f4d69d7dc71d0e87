// Linear resampling: exact on linear signals, end values held, grid sizes.
#include "io/resample.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace aeroid {
namespace {

TEST(InterpolateLinear, ReproducesALinearSignalExactlyOnJitteredTimes) {
  std::vector<double> t, x;
  for (int i = 0; i < 200; ++i) {
    t.push_back(0.025 * i + ((i % 3) - 1) * 2e-4);  // jitter like the HARV lateral file
    x.push_back(3.0 - 2.0 * t.back());
  }
  const Eigen::VectorXd grid =
      UniformGrid(t.front(), 0.025, UniformGridSize(t.front(), t.back(), 0.025));
  const Eigen::VectorXd y = InterpolateLinear(t, x, grid);
  for (Eigen::Index k = 0; k < grid.size(); ++k) EXPECT_NEAR(y[k], 3.0 - 2.0 * grid[k], 1e-12);
}

TEST(InterpolateLinear, MatchesAHandComputedValueAndHoldsTheEnds) {
  const std::vector<double> t{0.0, 1.0, 3.0}, x{0.0, 10.0, 0.0};
  Eigen::VectorXd at(5);
  at << -1.0, 0.5, 2.0, 2.5, 4.0;
  const Eigen::VectorXd y = InterpolateLinear(t, x, at);
  EXPECT_DOUBLE_EQ(y[0], 0.0);
  EXPECT_DOUBLE_EQ(y[1], 5.0);
  EXPECT_DOUBLE_EQ(y[2], 5.0);
  EXPECT_DOUBLE_EQ(y[3], 2.5);
  EXPECT_DOUBLE_EQ(y[4], 0.0);
}

TEST(UniformGridSize, CountsAnEndPointThatFallsOnTheGrid) {
  EXPECT_EQ(UniformGridSize(0.0, 60.0, 0.1), 601);
  EXPECT_EQ(UniformGridSize(0.0, 59.99, 0.1), 600);
  const Eigen::VectorXd g = UniformGrid(1.0, 0.5, 3);
  EXPECT_DOUBLE_EQ(g[2], 2.0);
}

}  // namespace
}  // namespace aeroid
