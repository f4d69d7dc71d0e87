// The structure search's excitation rule (a candidate whose information is a
// tiny share of its term's best-excited knot's is not searched) and BIC with
// the effective sample size of autocorrelated residuals, against direct
// computations on dense problems.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "estimation/subset_selection.h"

namespace aeroid {
namespace {

// 400 rows, 6 columns: term 0 = columns 0-2 (column 2 a knot the data barely
// reach, 1e-3 of the others' size), term 1 = columns 3-4, term 2 = column 5
// (a constant never excited: a zero column). y = 2 x0 - x1 + 0.5 x3 + noise.
struct Problem {
  Eigen::MatrixXd x;
  Eigen::VectorXd y;
};
Problem MakeProblem() {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  Problem p{Eigen::MatrixXd(400, 6), Eigen::VectorXd(400)};
  for (int i = 0; i < 400; ++i) {
    for (int j = 0; j < 5; ++j) p.x(i, j) = g(rng);
    p.x(i, 2) *= 1e-3;
    p.x(i, 5) = 0.0;
    p.y[i] = 2 * p.x(i, 0) - p.x(i, 1) + 0.5 * p.x(i, 3) + 0.01 * g(rng);
  }
  return p;
}

std::vector<QrAccumulator> Maneuvers(const Problem& p) {
  std::vector<QrAccumulator> m;
  for (int k = 0; k < 4; ++k) {
    m.emplace_back(6);
    m.back().AddRows(p.x.middleRows(100 * k, 100), p.y.segment(100 * k, 100));
  }
  return m;
}

TEST(ExcitationShares, AreEachColumnsInformationOverItsTermsBestKnot) {
  const Problem p = MakeProblem();
  QrAccumulator total(6);
  total.AddRows(p.x, p.y);
  const CandidateGroup group{"CL", {0, 1, 2, 3, 4, 5}, {0, 0, 0, 1, 1, 2}};
  const std::vector<double> share = ExcitationShares(total, group);
  const Eigen::VectorXd info = (p.x.transpose() * p.x).diagonal();  // directly, J'J
  const double best0 = std::max({info[0], info[1], info[2]}), best1 = std::max(info[3], info[4]);
  EXPECT_NEAR(share[0], info[0] / best0, 1e-12);
  EXPECT_NEAR(share[2], info[2] / best0, 1e-12);
  EXPECT_LT(share[2], 1e-5);
  EXPECT_NEAR(share[3], info[3] / best1, 1e-12);
  EXPECT_EQ(share[5], 0.0);
  // Without terms, each column is its own term: share 1 unless unexcited.
  const std::vector<double> own = ExcitationShares(total, CandidateGroup{"CL", {0, 2, 5}, {}});
  EXPECT_EQ(own[0], 1.0);
  EXPECT_EQ(own[1], 1.0);
  EXPECT_EQ(own[2], 0.0);
}

TEST(SelectSubsets, LeavesOutAndReportsTheKnotsTheDataDoNotExcite) {
  const Problem p = MakeProblem();
  const std::vector<std::string> names = {"CL.a[0]", "CL.a[1]", "CL.a[2]",
                                          "CL.m[0]", "CL.m[1]", "CL.c"};
  SubsetSelectionOptions options;
  options.size.num_threads = 1;
  options.size.recommend = "bic";
  options.min_excitation = 0.01;  // the barely reached knot has less than 1 % of the others'
  const auto s = SelectSubsets(Maneuvers(p), names,
                               {CandidateGroup{"CL", {0, 1, 2, 3, 4, 5}, {0, 0, 0, 1, 1, 2}}},
                               {}, options);
  const EquationSelection& e = s.equations[0];
  EXPECT_EQ(e.not_excited, (std::vector<int>{2, 5}));
  EXPECT_EQ(e.search.candidates.size(), 4u);
  EXPECT_EQ(e.RecommendedTerms(), (std::vector<std::string>{"CL.a[0]", "CL.a[1]", "CL.m[0]"}));
  EXPECT_NE(e.Table().find("not searched, the data do not excite them"), std::string::npos);
  EXPECT_NE(e.Table().find("CL.a[2]"), std::string::npos);
  // With the rule off, the barely reached knot is a candidate again (the zero
  // column never is).
  options.min_excitation = 0.0;
  const auto all = SelectSubsets(Maneuvers(p), names,
                                 {CandidateGroup{"CL", {0, 1, 2, 3, 4, 5}, {0, 0, 0, 1, 1, 2}}},
                                 {}, options);
  EXPECT_EQ(all.equations[0].not_excited, (std::vector<int>{5}));
}

TEST(ChooseSubsetSize, BicWithTheEffectiveSampleSizeIsBicAtWhiteResiduals) {
  const Problem p = MakeProblem();
  QrAccumulator total(6);
  total.AddRows(p.x, p.y);
  SubsetSearchOptions search;
  const SubsetSearchResult r = FindBestSubsets(total, {0, 1, 2, 3, 4}, {}, search);
  SizeSelectionOptions white;
  white.num_threads = 1;
  const SizeChoice w = ChooseSubsetSize(r, {}, white);
  for (const auto& row : w.rows) EXPECT_DOUBLE_EQ(row.bic_effective, row.bic);
  // rho = 0.8: N_e = 400 * 0.2 / 1.8 = 44.44; BICe_k = N_e ln(RSS_k/N) + n_k ln N_e.
  SizeSelectionOptions coloured = white;
  coloured.residual_autocorrelation = 0.8;
  coloured.recommend = "bic_effective";
  const SizeChoice c = ChooseSubsetSize(r, {}, coloured);
  EXPECT_NEAR(c.effective_samples, 400 * 0.2 / 1.8, 1e-9);
  for (const auto& row : c.rows)
    EXPECT_NEAR(row.bic_effective,
                44.444444444444 * std::log(row.rss / 400) + row.num_parameters * std::log(44.4444444444),
                1e-6);
  EXPECT_EQ(c.recommended_size, c.bic_effective_size);
  EXPECT_EQ(c.criterion, "bic_effective");
  EXPECT_NE(c.reason.find("N_e = 44 of N = 400"), std::string::npos) << c.reason;
}

}  // namespace
}  // namespace aeroid
