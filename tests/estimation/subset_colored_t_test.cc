// The coloured t-ratio criterion (colored_t, subset_selection_criteria.h):
// its t-ratios against the dense Morelli-Klein covariance of the subset's fit
// formed directly from the regressors, and the criterion against BIC on a
// problem whose noise is strongly coloured: a slowly varying candidate that
// is absent in truth looks significant to the white statistics and not to
// the coloured ones.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/LU>
#include <Eigen/QR>

#include "core/error.h"
#include "estimation/colored_residuals.h"
#include "estimation/subset_selection.h"
#include "subset_test_problems.h"

namespace aeroid {
namespace {

TEST(ColoredTRatios, EqualTheDenseMorelliKleinCovarianceOfTheSubsetFit) {
  const int n = 300, p = 6;
  const auto problem = testing::RandomProblem(n, p, 7);
  QrAccumulator acc(p);
  acc.AddRows(problem.x.topRows(170), problem.y.head(170));
  acc.AddRows(problem.x.bottomRows(130), problem.y.tail(130));
  // Any symmetric positive semi-definite middle matrix will do here: the
  // regressors seen through a random correlation S = L L'.
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  Eigen::MatrixXd l(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) l(i, j) = j <= i ? g(rng) / std::sqrt(double(n)) : 0.0;
  const Eigen::MatrixXd middle = problem.x.transpose() * (l * l.transpose()) * problem.x;

  const std::vector<int> forced = {5}, subset = {1, 3, 4};
  const SubsetTRatios t = ColoredTRatios(acc, middle, forced, subset);
  ASSERT_EQ(t.colored.size(), subset.size());
  ASSERT_EQ(t.white.size(), subset.size());

  const std::vector<int> cols = {5, 1, 3, 4};
  const int q = static_cast<int>(cols.size());
  Eigen::MatrixXd xa(n, q), mid(q, q);
  for (int j = 0; j < q; ++j) xa.col(j) = problem.x.col(cols[j]);
  for (int i = 0; i < q; ++i)
    for (int j = 0; j < q; ++j) mid(i, j) = middle(cols[i], cols[j]);
  const Eigen::MatrixXd m_inv = (xa.transpose() * xa).inverse();
  const Eigen::VectorXd b = m_inv * xa.transpose() * problem.y;
  const double s2 = (problem.y - xa * b).squaredNorm() / (n - q);
  const Eigen::MatrixXd colored = double(n) / (n - q) * m_inv * mid * m_inv;
  for (int j = 1; j < q; ++j) {
    EXPECT_NEAR(t.colored[j - 1], std::abs(b[j]) / std::sqrt(colored(j, j)),
                1e-9 * std::abs(b[j]) / std::sqrt(colored(j, j)))
        << j;
    EXPECT_NEAR(t.white[j - 1], std::abs(b[j]) / std::sqrt(s2 * m_inv(j, j)),
                1e-9 * std::abs(b[j]) / std::sqrt(s2 * m_inv(j, j)))
        << j;
  }
}

TEST(ColoredTRatios, GiveACandidateInANullDirectionNoSignificance) {
  const int n = 200;
  auto problem = testing::RandomProblem(n, 4, 11);
  problem.x.col(3) = 2.0 * problem.x.col(1);  // candidate 3 duplicates candidate 1
  QrAccumulator acc(4);
  acc.AddRows(problem.x, problem.y);
  const Eigen::MatrixXd middle = problem.x.transpose() * problem.x;
  const SubsetTRatios t = ColoredTRatios(acc, middle, {0}, {1, 3});
  EXPECT_EQ(t.colored[0], 0.0);
  EXPECT_EQ(t.colored[1], 0.0);
  EXPECT_EQ(t.white[1], 0.0);
}

// y = x1 + e with e an AR(1) of lag-1 correlation 0.995 (a gust's colour),
// candidates x1 (white) and x2 (a slow oscillation, absent in truth): the
// noise's slow wander projects on x2, and white statistics count every
// sample as independent.
struct ColouredCase {
  QrAccumulator total{3};
  std::vector<QrAccumulator> maneuvers;
  Eigen::MatrixXd middle;
};

ColouredCase MakeColouredCase(uint32_t seed) {
  const int n = 4000, groups = 4;
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Eigen::MatrixXd x(n, 3);
  Eigen::VectorXd e(n);
  double ar = 0.0;
  for (int i = 0; i < n; ++i) {
    x(i, 0) = 1.0;  // forced intercept
    x(i, 1) = g(rng);
    x(i, 2) = std::sin(2.0 * M_PI * i / 1500.0);
    ar = 0.995 * ar + std::sqrt(1.0 - 0.995 * 0.995) * g(rng);
    e[i] = 0.5 * ar + 0.05 * g(rng);
  }
  const Eigen::VectorXd y = x.col(1) + e;
  ColouredCase c;
  for (int k = 0; k < groups; ++k) {
    c.maneuvers.emplace_back(3);
    c.maneuvers.back().AddRows(x.middleRows(k * n / groups, n / groups),
                               y.segment(k * n / groups, n / groups));
  }
  c.total = MergeAll(c.maneuvers);
  // The middle matrix from the full fit's residuals, as the structure stage
  // forms it from the residuals at its linearisation point.
  const Eigen::VectorXd b = x.colPivHouseholderQr().solve(y);
  c.middle = ColoredResidualMiddle(y - x * b, 1, {}, x);
  return c;
}

TEST(ChooseSubsetSize, ColoredTLeavesOutASlowCandidateThatBicTakesUnderColouredNoise) {
  const ColouredCase c = MakeColouredCase(5);
  SubsetSearchOptions search;
  const SubsetSearchResult r = FindBestSubsets(c.total, {1, 2}, {0}, search);
  ASSERT_EQ(r.sizes.size(), 3u);
  SizeSelectionOptions options;
  options.recommend = "colored_t";
  ColoredInformation colour;
  colour.total = &c.total;
  colour.middle = &c.middle;
  const SizeChoice choice = ChooseSubsetSize(r, c.maneuvers, options, colour);
  // White statistics take the slow candidate in; the coloured t-ratio does not.
  EXPECT_EQ(choice.bic_size, 2);
  EXPECT_GT(choice.rows[2].weakest_t_white, 3.0);
  EXPECT_LT(choice.rows[2].weakest_t_colored, 3.0);
  EXPECT_EQ(choice.rows[2].weakest, 2);
  EXPECT_GT(choice.rows[1].weakest_t_colored, 3.0);
  EXPECT_EQ(choice.colored_t_size, 1);
  EXPECT_EQ(choice.recommended_size, 1);
  EXPECT_EQ(choice.criterion, "colored_t");
  EXPECT_NE(choice.reason.find("coloured bounds"), std::string::npos) << choice.reason;

  // Without coloured information the criterion cannot run and says so.
  const SizeChoice plain = ChooseSubsetSize(r, c.maneuvers, options);
  EXPECT_EQ(plain.colored_t_size, -1);
  EXPECT_EQ(plain.criterion, "bic_effective");
  EXPECT_NE(plain.reason.find("no coloured information"), std::string::npos) << plain.reason;
}

// The same colour with five slow candidates: BIC takes several, colored_t
// none of them, and the choice says so and why.
TEST(ChooseSubsetSize, SaysWhenTheCriteriaDisagreeAndWhy) {
  const int n = 4000, p = 7;
  std::mt19937 rng(9);
  std::normal_distribution<double> g;
  Eigen::MatrixXd x(n, p);
  Eigen::VectorXd e(n);
  double ar = 0.0;
  for (int i = 0; i < n; ++i) {
    x(i, 0) = 1.0;
    x(i, 1) = g(rng);
    for (int j = 2; j < p; ++j) x(i, j) = std::sin(2.0 * M_PI * i / (700.0 + 300.0 * j) + j);
    ar = 0.995 * ar + std::sqrt(1.0 - 0.995 * 0.995) * g(rng);
    e[i] = 0.5 * ar + 0.05 * g(rng);
  }
  const Eigen::VectorXd y = x.col(1) + e;
  std::vector<QrAccumulator> parts;
  for (int k = 0; k < 4; ++k) {
    parts.emplace_back(p);
    parts.back().AddRows(x.middleRows(k * n / 4, n / 4), y.segment(k * n / 4, n / 4));
  }
  const QrAccumulator total = MergeAll(parts);
  const Eigen::VectorXd b = x.colPivHouseholderQr().solve(y);
  const Eigen::MatrixXd middle = ColoredResidualMiddle(y - x * b, 1, {}, x);
  const std::vector<std::string> names = {"one", "x1", "s2", "s3", "s4", "s5", "s6"};
  const SubsetSelectionSummary s = SelectSubsets(parts, names, {{"CL", {1, 2, 3, 4, 5, 6}}}, {0},
                                                 SubsetSelectionOptions{}, middle);
  const SizeChoice& c = s.equations[0].choice;
  EXPECT_EQ(c.colored_t_size, 1);
  EXPECT_GE(c.bic_size, 5);
  ASSERT_FALSE(c.disagreement.empty()) << s.FullReport();
  EXPECT_NE(c.disagreement.find("BIC keeps " + std::to_string(c.bic_size)), std::string::npos)
      << c.disagreement;
  EXPECT_NE(c.disagreement.find("white bounds from zero"), std::string::npos) << c.disagreement;
  const int weakest = c.rows[2].weakest;
  ASSERT_GE(weakest, 2);
  EXPECT_NE(c.disagreement.find(names[weakest]), std::string::npos) << c.disagreement;
  EXPECT_NE(s.FullReport().find("criteria disagree"), std::string::npos);
}

TEST(SelectSubsets, RejectsAColoredMiddleMatrixOfTheWrongSize) {
  const ColouredCase c = MakeColouredCase(5);
  SubsetSelectionOptions options;
  EXPECT_THROW(SelectSubsets(c.maneuvers, {}, {{"CL", {1, 2}}}, {0}, options,
                             Eigen::MatrixXd::Identity(2, 2)),
               InputError);
  const SubsetSelectionSummary s =
      SelectSubsets(c.maneuvers, {"one", "x1", "x2"}, {{"CL", {1, 2}}}, {0}, options, c.middle);
  ASSERT_EQ(s.equations.size(), 1u);
  EXPECT_EQ(s.equations[0].choice.colored_t_size, 1);
  EXPECT_NE(s.equations[0].Table().find("t_col"), std::string::npos);
}

TEST(SizeSelectionOptions, RejectsANonPositiveColoredTThreshold) {
  SizeSelectionOptions o;
  o.recommend = "colored_t";
  std::string error;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  o.colored_t_min = 0.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("colored_t_min"), std::string::npos) << error;
}

}  // namespace
}  // namespace aeroid
