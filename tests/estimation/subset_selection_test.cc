// Size selection: leave-one-maneuver-out cross-validation against a direct
// refit, the knee of a closed-form curve, and recovery of the true structure
// of a synthetic spline increment (terms present vs absent) per equation.
#include "estimation/subset_selection.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/QR>

#include "model/natural_cubic_spline.h"
#include "subset_test_problems.h"

namespace aeroid {
namespace {

TEST(CrossValidationErrors, EqualsTheErrorOfADirectRefitOnTheOtherManeuvers) {
  const auto problem = testing::RandomProblem(240, 7, 21);
  std::vector<QrAccumulator> parts;
  for (int g = 0; g < 3; ++g) {
    parts.emplace_back(7);
    parts.back().AddRows(problem.x.middleRows(80 * g, 80), problem.y.segment(80 * g, 80));
  }
  const std::vector<int> forced = {6}, set = {0, 3};
  const auto err = CrossValidationErrors(parts, forced, {set}, 2);
  for (int g = 0; g < 3; ++g) {
    Eigen::MatrixXd x(160, 3), xt(80, 3);
    Eigen::VectorXd y(160);
    for (int h = 0, row = 0; h < 3; ++h) {
      if (h == g) continue;
      for (int c = 0; c < 3; ++c)
        x.col(c).segment(row, 80) = problem.x.col(std::vector<int>{6, 0, 3}[c]).segment(80 * h, 80);
      y.segment(row, 80) = problem.y.segment(80 * h, 80);
      row += 80;
    }
    for (int c = 0; c < 3; ++c)
      xt.col(c) = problem.x.col(std::vector<int>{6, 0, 3}[c]).segment(80 * g, 80);
    const Eigen::VectorXd b = x.colPivHouseholderQr().solve(y);
    const double want = (xt * b - problem.y.segment(80 * g, 80)).squaredNorm();
    EXPECT_NEAR(err[0][g], want, 1e-9 * want) << g;
  }
}

TEST(CrossValidationErrors, GiveACandidateTheOtherManeuversDoNotExciteNoWeight) {
  // Column 1 is excited in maneuver 0 only (rounding-level noise elsewhere):
  // refitted without maneuver 0 its coefficient is undetermined and must be
  // 0, so maneuver 0's error is that of the forced column alone.
  std::mt19937 rng(3);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<QrAccumulator> parts;
  std::vector<Eigen::MatrixXd> xs;
  std::vector<Eigen::VectorXd> ys;
  for (int g = 0; g < 3; ++g) {
    Eigen::MatrixXd x(50, 2);
    Eigen::VectorXd y(50);
    for (int i = 0; i < 50; ++i) {
      x(i, 0) = gauss(rng);
      x(i, 1) = g == 0 ? gauss(rng) : 1e-150 * gauss(rng);
      y[i] = 0.7 * x(i, 0) + 0.4 * x(i, 1) + 0.1 * gauss(rng);
    }
    parts.emplace_back(2);
    parts.back().AddRows(x, y);
    xs.push_back(x);
    ys.push_back(y);
  }
  const auto err = CrossValidationErrors(parts, {0}, {{1}}, 1);
  Eigen::VectorXd x0(100), y0(100);
  x0 << xs[1].col(0), xs[2].col(0);
  y0 << ys[1], ys[2];
  const double b = x0.dot(y0) / x0.squaredNorm();
  const double want = (ys[0] - b * xs[0].col(0)).squaredNorm();
  EXPECT_NEAR(err[0][0], want, 1e-9 * want);
}

TEST(KneeOfCurve, IsTheCornerOfABrokenLineInLogRss) {
  std::vector<double> rss;
  for (int k = 0; k <= 20; ++k)
    rss.push_back(k <= 6 ? std::pow(10.0, 4 - 0.5 * k) : 10.0 - 0.01 * k);
  EXPECT_EQ(KneeOfCurve(rss), 6);
}

// Two "equations" of spline-knot candidates on maneuver-like signals:
// A = CA(alpha) 6 knots + CA_d(M)*d 4 knots, B = CB(M)*e 5 knots + 5 random
// regressors; the truth uses 4 knots of A and 2 of B.
struct Synthetic {
  std::vector<QrAccumulator> maneuvers;
  std::vector<int> truth_a, truth_b;
};

Synthetic MakeSynthetic() {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  const NaturalCubicSpline sa({-0.1, 0.05, 0.2, 0.35, 0.5, 0.65}), sm({0.3, 0.45, 0.6, 0.75, 0.9});
  Eigen::VectorXd truth = Eigen::VectorXd::Zero(21);                 // column 20: forced bias
  truth[1] = 0.3, truth[3] = -0.2, truth[4] = 0.25, truth[7] = 0.8;  // A
  truth[12] = 0.15, truth[16] = 0.1;                                 // B
  truth[20] = 0.05;
  Synthetic s;
  s.truth_a = {1, 3, 4, 7};
  s.truth_b = {12, 16};
  for (int m = 0; m < 10; ++m) {
    const int n = 400;
    const double a0 = -0.05 + 0.5 * u(rng), mach0 = 0.35 + 0.5 * u(rng);
    Eigen::MatrixXd x(n, 21);
    for (int i = 0; i < n; ++i) {
      const double t = i * 0.05;
      const double alpha = std::clamp(a0 + 0.15 * std::sin(0.7 * t + m), -0.1, 0.65);
      const double mach = std::clamp(mach0 + 0.05 * std::sin(0.2 * t), 0.3, 0.9);
      const double d = 0.05 * std::sin(1.3 * t + 2 * m);
      double wa[6], wm[5], dd[6];
      sa.Weights(alpha, Extrapolation::kClamp, wa, dd);
      sm.Weights(mach, Extrapolation::kClamp, wm, dd);
      for (int j = 0; j < 6; ++j) x(i, j) = wa[j];
      for (int j = 0; j < 4; ++j) x(i, 6 + j) = wm[j + 1] * d;
      for (int j = 0; j < 5; ++j) x(i, 10 + j) = wm[j] * (0.02 + 0.04 * std::sin(0.9 * t + m));
      for (int j = 0; j < 5; ++j) x(i, 15 + j) = g(rng);
      x(i, 20) = t / 20.0;  // a drifting sensor bias: the forced nuisance column
    }
    Eigen::VectorXd y = x * truth;
    for (int i = 0; i < n; ++i) y[i] += 0.002 * g(rng);
    s.maneuvers.emplace_back(21);
    s.maneuvers.back().AddRows(x, y);
  }
  return s;
}

TEST(SelectSubsets, RecoversTheTrueStructureOfASyntheticIncrementPerEquation) {
  const Synthetic s = MakeSynthetic();
  std::vector<CandidateGroup> equations = {{"A", {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}},
                                           {"B", {10, 11, 12, 13, 14, 15, 16, 17, 18, 19}}};
  SubsetSelectionOptions options;
  options.size.num_threads = 2;
  const SubsetSelectionSummary summary = SelectSubsets(s.maneuvers, {}, equations, {20}, options);
  ASSERT_EQ(summary.equations.size(), 2u);
  EXPECT_TRUE(summary.all_proven);
  for (int e = 0; e < 2; ++e) {
    const EquationSelection& eq = summary.equations[e];
    const std::vector<int>& truth = e == 0 ? s.truth_a : s.truth_b;
    SCOPED_TRACE(eq.Table());
    EXPECT_EQ(eq.choice.criterion, "cv");
    ASSERT_EQ(eq.choice.recommended_size, static_cast<int>(truth.size()));
    EXPECT_EQ(eq.search.sizes[truth.size()].best[0].columns, truth);
    EXPECT_EQ(eq.choice.bic_size, static_cast<int>(truth.size()));
    EXPECT_NEAR(eq.choice.knee_size, static_cast<int>(truth.size()), 1);
    EXPECT_GE(eq.choice.pse_size, static_cast<int>(truth.size()));
    // The CV error is least near the truth and larger with terms missing.
    EXPECT_GT(eq.choice.rows[truth.size() - 1].cv, 2 * eq.choice.rows[truth.size()].cv);
  }
  EXPECT_NE(summary.FullReport().find("<== recommended"), std::string::npos);
}

TEST(ChooseSubsetSize, OneStandardErrorRuleIsPairedAcrossManeuversOfUnequalNoise) {
  // Two true columns of six; maneuver 0 is ten times noisier than the rest,
  // so the maneuvers' errors differ far more from one another than the sizes
  // differ on any one maneuver. Unpaired, one standard error of the CV would
  // exceed the whole gain of the true terms; paired, size 2 stands out.
  std::mt19937 rng(5);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<QrAccumulator> parts;
  for (int g = 0; g < 6; ++g) {
    Eigen::MatrixXd x(100, 6);
    Eigen::VectorXd y(100);
    const double sigma = g == 0 ? 2.0 : 0.2;
    for (int i = 0; i < 100; ++i) {
      for (int c = 0; c < 6; ++c) x(i, c) = gauss(rng);
      y[i] = 0.5 * x(i, 0) + 0.3 * x(i, 3) + sigma * gauss(rng);
    }
    parts.emplace_back(6);
    parts.back().AddRows(x, y);
  }
  const auto search =
      FindBestSubsets(MergeAll(parts), {0, 1, 2, 3, 4, 5}, {}, SubsetSearchOptions{});
  SizeSelectionOptions options;
  const SizeChoice choice = ChooseSubsetSize(search, parts, options);
  ASSERT_EQ(search.sizes[2].best.front().columns, (std::vector<int>{0, 3}));
  EXPECT_EQ(choice.cv_size, 2) << choice.reason;
  EXPECT_EQ(choice.recommended_size, 2);
  // The unpaired spread is indeed larger than the gain of the true terms.
  const int at_min =
      std::min_element(choice.rows.begin(), choice.rows.end(), [](const auto& a, const auto& b) {
        return a.cv < b.cv;
      })->size;
  EXPECT_LT(choice.rows[0].cv - choice.rows[at_min].cv, choice.rows[at_min].cv_standard_error);
}

TEST(SelectSubsets, FallsBackToBicWithASingleManeuver) {
  const Synthetic s = MakeSynthetic();
  const std::vector<QrAccumulator> one = {MergeAll(s.maneuvers)};
  const auto summary = SelectSubsets(one, {}, {{"A", {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}}}, {20}, {});
  const auto& eq = summary.equations[0];
  EXPECT_EQ(eq.choice.criterion, "bic");
  EXPECT_EQ(eq.choice.cv_size, -1);
  EXPECT_TRUE(std::isnan(eq.choice.rows[3].cv));
  EXPECT_EQ(eq.choice.recommended_size, 4);
  EXPECT_NE(eq.choice.reason.find("no cross-validation"), std::string::npos);
}

// Two splines of one equation (alpha and Mach) both sum to one: the column
// that closes the loop is left out of the search, and the table says which.
TEST(SelectSubsets, NamesTheColumnLeftOutAsLinearlyDependent) {
  auto problem = testing::RandomProblem(200, 5, 13);
  problem.x.col(4) = problem.x.col(0) + problem.x.col(1) - problem.x.col(3);
  QrAccumulator acc(5);
  acc.AddRows(problem.x, problem.y);
  const std::vector<std::string> names = {"CL.alpha[0]", "CL.alpha[1]", "CL.mach[0]",
                                          "CL.mach[1]", "CL.mach[2]"};
  const auto summary = SelectSubsets({acc}, names, {{"CL", {0, 1, 2, 3, 4}}}, {}, {});
  const auto& eq = summary.equations[0];
  EXPECT_EQ(eq.search.excluded_dependent, std::vector<int>{4});
  const std::string table = eq.Table();
  const auto line = table.find("linearly dependent");
  ASSERT_NE(line, std::string::npos) << table;
  EXPECT_NE(table.find("CL.mach[2]", line), std::string::npos) << table;
}

}  // namespace
}  // namespace aeroid
