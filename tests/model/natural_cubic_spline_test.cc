// Natural cubic spline weights against an independent dense solve of the
// spline equations, a closed-form case, and finite differences.
#include "model/natural_cubic_spline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Dense>

namespace aeroid {
namespace {

// The spline by its definition: a cubic a + b dx + c dx^2 + d dx^3 on each
// interval, interpolating at both ends, C1 and C2 at interior knots, zero
// second derivative at both ends; 4(n-1) equations solved densely.
struct DenseSpline {
  std::vector<double> knots;
  Eigen::VectorXd coef;  // 4 per interval
  DenseSpline(const std::vector<double>& x, const std::vector<double>& y) : knots(x) {
    const int n = static_cast<int>(x.size()), u = 4 * (n - 1);
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(u, u);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(u);
    int row = 0;
    for (int k = 0; k + 1 < n; ++k) {
      const double h = x[k + 1] - x[k];
      a(row, 4 * k) = 1;
      rhs[row++] = y[k];
      a(row, 4 * k) = 1, a(row, 4 * k + 1) = h, a(row, 4 * k + 2) = h * h,
                 a(row, 4 * k + 3) = h * h * h;
      rhs[row++] = y[k + 1];
      if (k + 2 < n) {  // continuity of S' and S'' at x[k+1]
        a(row, 4 * k + 1) = 1, a(row, 4 * k + 2) = 2 * h, a(row, 4 * k + 3) = 3 * h * h;
        a(row++, 4 * (k + 1) + 1) = -1;
        a(row, 4 * k + 2) = 2, a(row, 4 * k + 3) = 6 * h;
        a(row++, 4 * (k + 1) + 2) = -2;
      }
    }
    a(row++, 2) = 2;  // S''(x0) = 0
    const double h = x[n - 1] - x[n - 2];
    a(row, 4 * (n - 2) + 2) = 2, a(row++, 4 * (n - 2) + 3) = 6 * h;  // S''(xn) = 0
    EXPECT_EQ(row, u);
    coef = a.fullPivLu().solve(rhs);
  }
  double Value(double xv, double* slope) const {
    int k = 0;
    while (k + 2 < static_cast<int>(knots.size()) && xv > knots[k + 1]) ++k;
    const double d = xv - knots[k];
    const double* c = coef.data() + 4 * k;
    *slope = c[1] + 2 * c[2] * d + 3 * c[3] * d * d;
    return c[0] + c[1] * d + c[2] * d * d + c[3] * d * d * d;
  }
};

TEST(NaturalCubicSpline, AgreesWithADenseSolveOfTheSplineEquations) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n : {3, 4, 5, 7}) {
    std::vector<double> x{-0.3}, y;
    for (int i = 1; i < n; ++i) x.push_back(x.back() + 0.1 + std::abs(u(rng)));
    for (int i = 0; i < n; ++i) y.push_back(u(rng));
    NaturalCubicSpline spline(x);
    DenseSpline reference(x, y);
    for (int s = 0; s <= 200; ++s) {
      const double xv = x.front() + (x.back() - x.front()) * s / 200.0;
      double slope_ref, slope;
      const double ref = reference.Value(xv, &slope_ref);
      EXPECT_NEAR(spline.Evaluate(y, xv, Extrapolation::kClamp, &slope), ref, 1e-12) << n;
      EXPECT_NEAR(slope, slope_ref, 1e-10) << n;
    }
  }
}

TEST(NaturalCubicSpline, MatchesTheClosedFormThroughThreeKnots) {
  // Through (0,0), (1,1), (2,0): m1 = -3, so S(0.5) = 0.5 + (1/6)(3/8)(3) = 0.6875.
  NaturalCubicSpline spline({0.0, 1.0, 2.0});
  const std::vector<double> y{0.0, 1.0, 0.0};
  EXPECT_NEAR(spline.Evaluate(y, 0.5, Extrapolation::kClamp), 0.6875, 1e-15);
  EXPECT_NEAR(spline.SecondDerivativeMap(1, 0) * 0 + spline.SecondDerivativeMap(1, 1) * 1 +
                  spline.SecondDerivativeMap(1, 2) * 0,
              -3.0, 1e-15);
  double slope;
  spline.Evaluate(y, 0.0, Extrapolation::kClamp, &slope);
  EXPECT_NEAR(slope, 1.5, 1e-15);  // y1/h - h/6 m1 = 1 + 0.5
}

TEST(NaturalCubicSpline, WeightsAreTheUnitVectorAtEachKnot) {
  NaturalCubicSpline spline({-0.07, 0.0, 0.2, 0.45, 0.7});
  double w[5], dw[5];
  for (int k = 0; k < 5; ++k) {
    spline.Weights(spline.knots()[k], Extrapolation::kLinear, w, dw);
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(w[i], i == k ? 1.0 : 0.0, 1e-15) << k << " " << i;
  }
}

TEST(NaturalCubicSpline, ReproducesStraightLinesExactly) {
  NaturalCubicSpline spline({0.3, 0.5, 0.7, 0.85, 0.95});
  std::vector<double> y;
  for (double x : spline.knots()) y.push_back(2.0 - 3.0 * x);
  for (double x = 0.0; x < 1.2; x += 0.013) {
    double slope;
    EXPECT_NEAR(spline.Evaluate(y, x, Extrapolation::kLinear, &slope), 2.0 - 3.0 * x, 1e-13);
    EXPECT_NEAR(slope, -3.0, 1e-12);
  }
}

TEST(NaturalCubicSpline, IsTwiceContinuouslyDifferentiableAtInteriorKnots) {
  NaturalCubicSpline spline({0.0, 0.1, 0.35, 0.5, 1.0});
  const std::vector<double> y{0.2, -0.4, 0.9, 0.1, 0.5};
  const double h = 1e-5;
  for (int k = 1; k < 4; ++k) {
    const double x = spline.knots()[k];
    double s_left, s_mid, s_right;
    spline.Evaluate(y, x - h, Extrapolation::kClamp, &s_left);
    spline.Evaluate(y, x, Extrapolation::kClamp, &s_mid);
    spline.Evaluate(y, x + h, Extrapolation::kClamp, &s_right);
    const double m =
        spline.SecondDerivativeMap(k, 0) * y[0] + spline.SecondDerivativeMap(k, 1) * y[1] +
        spline.SecondDerivativeMap(k, 2) * y[2] + spline.SecondDerivativeMap(k, 3) * y[3] +
        spline.SecondDerivativeMap(k, 4) * y[4];
    EXPECT_NEAR((s_mid - s_left) / h, m, 1e-3 * std::max(1.0, std::abs(m))) << k;
    EXPECT_NEAR((s_right - s_mid) / h, m, 1e-3 * std::max(1.0, std::abs(m))) << k;
  }
  // Natural ends: the second derivative vanishes at the first and last knot
  // (one-sided differences of the slope, with a step small against the
  // third derivative, which is large on the short first interval).
  const double he = 1e-7;
  double s0, s1, s4, s3;
  spline.Evaluate(y, 0.0, Extrapolation::kClamp, &s0);
  spline.Evaluate(y, he, Extrapolation::kClamp, &s1);
  spline.Evaluate(y, 1.0, Extrapolation::kClamp, &s4);
  spline.Evaluate(y, 1.0 - he, Extrapolation::kClamp, &s3);
  EXPECT_NEAR((s1 - s0) / he, 0.0, 1e-3);
  EXPECT_NEAR((s4 - s3) / he, 0.0, 1e-3);
}

TEST(NaturalCubicSpline, WeightSlopesMatchCentralDifferencesInsideAndOutside) {
  NaturalCubicSpline spline({-0.0698, 0.0873, 0.2443, 0.4363, 0.6981});
  double w_plus[5], w_minus[5], w[5], dw[5], scratch[5];
  for (Extrapolation e : {Extrapolation::kClamp, Extrapolation::kLinear}) {
    for (double x : {-0.3, -0.05, 0.01, 0.2, 0.3, 0.5, 0.69, 0.9}) {
      const double h = 1e-6;
      spline.Weights(x, e, w, dw);
      spline.Weights(x + h, e, w_plus, scratch);
      spline.Weights(x - h, e, w_minus, scratch);
      for (int i = 0; i < 5; ++i)
        EXPECT_NEAR(dw[i], (w_plus[i] - w_minus[i]) / (2 * h), 1e-7) << x << " " << i;
    }
  }
}

TEST(NaturalCubicSpline, ClampsOrExtendsWithTheEndSlopeOutsideTheKnots) {
  NaturalCubicSpline spline({0.0, 1.0, 2.0, 4.0});
  const std::vector<double> y{1.0, 3.0, 2.0, 5.0};
  double end_slope_lo, end_slope_hi, slope;
  const double lo = spline.Evaluate(y, 0.0, Extrapolation::kLinear, &end_slope_lo);
  const double hi = spline.Evaluate(y, 4.0, Extrapolation::kLinear, &end_slope_hi);
  EXPECT_DOUBLE_EQ(spline.Evaluate(y, -2.0, Extrapolation::kClamp, &slope), lo);
  EXPECT_EQ(slope, 0.0);
  EXPECT_DOUBLE_EQ(spline.Evaluate(y, 7.0, Extrapolation::kClamp, &slope), hi);
  EXPECT_EQ(slope, 0.0);
  EXPECT_NEAR(spline.Evaluate(y, -2.0, Extrapolation::kLinear, &slope), lo - 2.0 * end_slope_lo,
              1e-14);
  EXPECT_DOUBLE_EQ(slope, end_slope_lo);
  EXPECT_NEAR(spline.Evaluate(y, 7.0, Extrapolation::kLinear, &slope), hi + 3.0 * end_slope_hi,
              1e-14);
  EXPECT_DOUBLE_EQ(slope, end_slope_hi);
}

TEST(NaturalCubicSpline, WithTwoKnotsIsLinearInterpolation) {
  NaturalCubicSpline spline({1.0, 3.0});
  const std::vector<double> y{2.0, 6.0};
  EXPECT_NEAR(spline.Evaluate(y, 1.5, Extrapolation::kClamp), 3.0, 1e-15);
  EXPECT_NEAR(spline.Evaluate(y, 4.0, Extrapolation::kLinear), 8.0, 1e-15);
}

TEST(NaturalCubicSpline, PropagatesANotANumberInput) {
  NaturalCubicSpline spline({0.0, 1.0, 2.0});
  EXPECT_TRUE(
      std::isnan(spline.Evaluate(std::vector<double>{1, 2, 3},
                                 std::numeric_limits<double>::quiet_NaN(), Extrapolation::kClamp)));
}

}  // namespace
}  // namespace aeroid
