// The difference-based noise estimate recovers the rms of white noise added
// to a smooth manoeuvre-like signal.
#include "estimation/noise_level.h"

#include <random>

#include <gtest/gtest.h>

namespace aeroid {
namespace {

TEST(EstimateNoiseRms, RecoversTheRmsOfWhiteNoiseOnASmoothSignal) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  const int n = 2000;
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    double t = i * 0.05;
    y[i] = 0.2 * std::sin(0.8 * t) + 0.05 * std::sin(2.5 * t) + noise(rng);
  }
  EXPECT_NEAR(EstimateNoiseRms(y), 0.01, 0.001);
}

TEST(EstimateNoiseRms, IsZeroForANoiseFreeRampAndForTooFewSamples) {
  Eigen::VectorXd ramp = Eigen::VectorXd::LinSpaced(100, 0.0, 3.0);
  EXPECT_NEAR(EstimateNoiseRms(ramp), 0.0, 1e-12);
  EXPECT_EQ(EstimateNoiseRms(Eigen::VectorXd::Ones(3)), 0.0);
}

}  // namespace
}  // namespace aeroid
