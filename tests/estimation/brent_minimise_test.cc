// Brent's minimiser against minima known in closed form, and against golden
// section (the independent reference: the search the noise levels used
// before) for the number of evaluations a given precision takes.
#include "estimation/brent_minimise.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace aeroid {
namespace {

// Golden section on [lo, hi] until the bracket is narrower than width;
// returns the evaluations it took.
int GoldenEvaluations(const std::function<double(double)>& f, double lo, double hi,
                      double width) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  int n = 2;
  while (hi - lo > width) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = f(x2);
    }
    ++n;
  }
  return n;
}

TEST(BrentMinimise, FindsTheVertexOfAParabolaInAFewEvaluations) {
  auto f = [](double x) { return 3.0 * (x - 0.7) * (x - 0.7) + 1.0; };
  BrentOptions o;
  o.tolerance = 1e-6;
  o.max_evaluations = 50;
  const BrentResult r = BrentMinimise(f, -2.3, 2.3, 0.0, f(0.0), o);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.x, 0.7, 2e-6);
  EXPECT_NEAR(r.f, 1.0, 1e-10);
  EXPECT_LE(r.evaluations, 8);
}

TEST(BrentMinimise, MatchesTheClosedFormMinimumOfASmoothFunctionWithFewerEvaluationsThanGoldenSection) {
  // exp(x) - 2x - x^3/10 near ln 2: not a parabola; its minimum by Newton's
  // method on f' = exp(x) - 2 - 0.3 x^2 (the reference).
  auto f = [](double x) { return std::exp(x) - 2.0 * x - 0.1 * x * x * x; };
  double xs = std::log(2.0);
  for (int i = 0; i < 50; ++i) xs -= (std::exp(xs) - 2.0 - 0.3 * xs * xs) / (std::exp(xs) - 0.6 * xs);
  for (double tol : {1e-2, 1e-4}) {
    BrentOptions o;
    o.tolerance = tol;
    o.max_evaluations = 100;
    const double lo = -1.6, hi = 1.6, x0 = 0.0;
    const BrentResult r = BrentMinimise(f, lo, hi, x0, f(x0), o);
    EXPECT_TRUE(r.converged);
    EXPECT_NEAR(r.x, xs, 2.0 * tol) << "tolerance " << tol;
    const int golden = GoldenEvaluations(f, lo, hi, 4.0 * tol);
    EXPECT_LT(r.evaluations, golden) << "tolerance " << tol;
  }
}

TEST(BrentMinimise, EndsAtTheBracketsEdgeForAMonotoneFunction) {
  auto f = [](double x) { return -x; };
  BrentOptions o;
  o.tolerance = 1e-3;
  o.max_evaluations = 100;
  const BrentResult r = BrentMinimise(f, -1.0, 1.0, 0.0, 0.0, o);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.x, 1.0, 3e-3);
  EXPECT_LE(r.x, 1.0);
}

TEST(BrentMinimise, TreatsInfiniteAndNanValuesAsWorseThanAnyFiniteOne) {
  // A diverging filter answers +inf (or NaN) beyond x = 0.5.
  auto f = [](double x) {
    if (x > 0.8) return std::numeric_limits<double>::quiet_NaN();
    if (x > 0.5) return std::numeric_limits<double>::infinity();
    return (x - 0.4) * (x - 0.4);
  };
  BrentOptions o;
  o.tolerance = 1e-4;
  o.max_evaluations = 60;
  const BrentResult r = BrentMinimise(f, -1.0, 1.0, -0.5, f(-0.5), o);
  EXPECT_TRUE(std::isfinite(r.f));
  EXPECT_NEAR(r.x, 0.4, 2e-4);
}

TEST(BrentMinimise, KeepsTheStartWhenNothingIsBetterAndStopsAtItsEvaluationLimit) {
  auto f = [](double x) { return x * x; };
  BrentOptions o;
  o.tolerance = 1e-12;
  o.max_evaluations = 3;
  const BrentResult r = BrentMinimise(f, -1.0, 1.0, 0.0, 0.0, o);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.evaluations, 3);
  EXPECT_EQ(r.x, 0.0);
  EXPECT_EQ(r.f, 0.0);
}

}  // namespace
}  // namespace aeroid
