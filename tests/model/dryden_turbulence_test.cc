// Dryden turbulence: the discrete filters reproduce the analytic Dryden
// autocorrelation (MIL-F-8785C) at the sample times, the sampled gusts have
// that variance and correlation, and the scale lengths follow the standard.
#include "model/dryden_turbulence.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/units.h"

namespace aeroid {
namespace {

// Analytic autocorrelations of the Dryden spectra.
double LongitudinalR(double sigma, double length, double v, double tau) {
  return sigma * sigma * std::exp(-v * tau / length);
}
double LateralR(double sigma, double length, double v, double tau) {
  const double x = v * tau / length;
  return sigma * sigma * (1.0 - 0.5 * x) * std::exp(-x);
}

TEST(DrydenTurbulence, ReproducesTheAnalyticDrydenAutocorrelationAtTheSampleTimes) {
  DrydenTurbulence::Scales s{1.2, 0.9, 0.7, 500.0, 300.0, 150.0};
  const double v = 120.0, dt = 0.05;
  DrydenTurbulence g(s, v, dt, 1);
  for (int lag : {0, 1, 5, 20, 60}) {
    const double tau = lag * dt;
    EXPECT_NEAR(g.Autocorrelation(0, lag), LongitudinalR(1.2, 500.0, v, tau), 1e-10);
    EXPECT_NEAR(g.Autocorrelation(1, lag), LateralR(0.9, 300.0, v, tau), 1e-9);
    EXPECT_NEAR(g.Autocorrelation(2, lag), LateralR(0.7, 150.0, v, tau), 1e-9);
  }
}

TEST(DrydenTurbulence, SampledGustsHaveTheDrydenVarianceAndCorrelation) {
  DrydenTurbulence::Scales s{1.5, 1.5, 1.5, 200.0, 200.0, 100.0};
  const double v = 100.0, dt = 0.05;
  DrydenTurbulence g(s, v, dt, 42);
  const int n = 400000, lag = 10;
  std::vector<Eigen::Vector3d> x(n);
  for (auto& e : x) e = g.Next();
  for (int axis = 0; axis < 3; ++axis) {
    double r0 = 0, rl = 0;
    for (int i = 0; i + lag < n; ++i)
      r0 += x[i][axis] * x[i][axis], rl += x[i][axis] * x[i + lag][axis];
    r0 /= n - lag;
    rl /= n - lag;
    EXPECT_NEAR(r0, 2.25, 0.1) << "axis " << axis;
    EXPECT_NEAR(rl, g.Autocorrelation(axis, lag), 0.1) << "axis " << axis;
  }
}

TEST(DrydenTurbulence, GivesTheSameGustsForTheSameSeed) {
  DrydenTurbulence a(DrydenTurbulence::Intensity{}, 150.0, 3000.0, 0.05, 7);
  DrydenTurbulence b(DrydenTurbulence::Intensity{}, 150.0, 3000.0, 0.05, 7);
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(a.Next() == b.Next());
}

TEST(DrydenTurbulenceScales, FollowMilF8785CAboveAndBelowTheTransition) {
  DrydenTurbulence::Intensity in{2.0, 10.0};
  auto high = DrydenTurbulence::ScalesAt(in, 5000.0);
  EXPECT_NEAR(high.length_u, 1750.0 * kFtToM, 1e-9);
  EXPECT_EQ(high.sigma_w, 2.0);
  auto low = DrydenTurbulence::ScalesAt(in, 500.0 * kFtToM);
  const double k = 0.177 + 0.000823 * 500.0;
  EXPECT_NEAR(low.length_w, 500.0 * kFtToM, 1e-9);
  EXPECT_NEAR(low.length_u, 500.0 / std::pow(k, 1.2) * kFtToM, 1e-9);
  EXPECT_NEAR(low.sigma_w, 1.0, 1e-12);
  EXPECT_NEAR(low.sigma_u, 1.0 / std::pow(k, 0.4), 1e-12);
}

}  // namespace
}  // namespace aeroid
