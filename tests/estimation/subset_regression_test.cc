// Leaps and bounds against an exhaustive search of every subset (random and
// ill-conditioned designs, forced-in columns, several best per size), the
// time-budget fallback, and dependent columns.
#include "estimation/subset_regression.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"
#include "subset_test_problems.h"

namespace aeroid {
namespace {

using testing::DenseProblem;

std::vector<int> Range(int a, int b) {
  std::vector<int> v;
  for (int i = a; i < b; ++i) v.push_back(i);
  return v;
}

// Same RSS at every rank; same subset unless the reference has a near tie there.
SubsetSearchResult ExpectSameAsExhaustive(const DenseProblem& problem,
                                          const std::vector<int>& candidates,
                                          const std::vector<int>& forced, int num_best,
                                          int threads = 1) {
  const QrAccumulator acc = testing::AccumulateInBlocks(problem, 37);
  SubsetSearchOptions options;
  options.num_best = num_best;
  options.search_threads = threads;
  const SubsetSearchResult got = FindBestSubsets(acc, candidates, forced, options);
  const auto want = testing::ExhaustiveBestSubsets(problem, candidates, forced, num_best);
  EXPECT_TRUE(got.completed);
  EXPECT_TRUE(got.excluded_dependent.empty());
  EXPECT_EQ(got.sizes.size(), want.size());
  if (got.sizes.size() != want.size()) return got;
  for (size_t k = 0; k < want.size(); ++k) {
    const auto& g = got.sizes[k];
    EXPECT_TRUE(g.proven_optimal);
    EXPECT_EQ(g.best.size(), want[k].size()) << "size " << k;
    if (g.best.size() != want[k].size()) continue;
    for (size_t r = 0; r < want[k].size(); ++r) {
      const double tol = 1e-9 * want[0][0].rss;
      EXPECT_NEAR(g.best[r].rss, want[k][r].rss, tol) << "size " << k << " rank " << r;
      const bool tie_before = r > 0 && want[k][r].rss - want[k][r - 1].rss < tol;
      const bool tie_after = r + 1 < want[k].size() && want[k][r + 1].rss - want[k][r].rss < tol;
      if (!tie_before && !tie_after) {
        EXPECT_EQ(g.best[r].columns, want[k][r].columns) << "size " << k << " rank " << r;
      }
    }
  }
  return got;
}

void ExpectIdentical(const SubsetSearchResult& a, const SubsetSearchResult& b) {
  ASSERT_EQ(a.sizes.size(), b.sizes.size());
  for (size_t k = 0; k < a.sizes.size(); ++k) {
    ASSERT_EQ(a.sizes[k].best.size(), b.sizes[k].best.size()) << "size " << k;
    for (size_t r = 0; r < a.sizes[k].best.size(); ++r) {
      EXPECT_EQ(a.sizes[k].best[r].columns, b.sizes[k].best[r].columns) << "size " << k;
      EXPECT_EQ(a.sizes[k].best[r].rss, b.sizes[k].best[r].rss) << "size " << k;  // bitwise
    }
    EXPECT_EQ(a.sizes[k].subsets_evaluated, b.sizes[k].subsets_evaluated) << "size " << k;
  }
  EXPECT_EQ(a.nodes_expanded, b.nodes_expanded);
}

TEST(FindBestSubsets, MatchesExhaustiveSearchAtEverySizeOnCorrelatedProblems) {
  // Spline-like correlated columns, a sparse truth: most sizes are in the
  // flat part of the RSS curve, where the per-size bounds do the pruning.
  for (uint32_t seed : {11u, 12u, 13u}) {
    SCOPED_TRACE(seed);
    const DenseProblem problem = testing::CorrelatedProblem(400, 16, 0.9, seed);
    ExpectSameAsExhaustive(problem, Range(0, 16), {}, seed == 12u ? 3 : 1);
  }
  ExpectSameAsExhaustive(testing::CorrelatedProblem(500, 18, 0.95, 14), Range(0, 18), {}, 2);
}

TEST(FindBestSubsets, EvaluatesEverySubsetExactlyOnceWhenEveryOneIsKept) {
  // With num_best = C(11, 5) no size's list fills before the tree has seen
  // all of its subsets, so nothing is pruned: every subset must come out of
  // the tree once (as a single drop, a prefix or a prefix plus one or two
  // columns) with its exact RSS.
  const int p = 11, keep = 462;
  const DenseProblem problem = testing::CorrelatedProblem(300, p, 0.9, 16);
  const SubsetSearchResult got = ExpectSameAsExhaustive(problem, Range(0, p), {}, keep);
  int64_t choose = 1;
  for (int k = 0; k <= p; ++k) {
    EXPECT_EQ(static_cast<int64_t>(got.sizes[k].best.size()), std::min<int64_t>(choose, keep));
    EXPECT_EQ(got.sizes[k].subsets_evaluated, choose) << "size " << k;
    choose = choose * (p - k) / (k + 1);
  }
}

TEST(FindBestSubsets, GivesIdenticalResultsOnOneAndTwoThreads) {
  const DenseProblem problem = testing::CorrelatedProblem(400, 17, 0.9, 15);
  const SubsetSearchResult one = ExpectSameAsExhaustive(problem, Range(0, 17), {}, 2, 1);
  const SubsetSearchResult two = ExpectSameAsExhaustive(problem, Range(0, 17), {}, 2, 2);
  ExpectIdentical(one, two);
}

TEST(FindBestSubsets, MatchesExhaustiveSearchOnRandomProblemsOfUpTo20Candidates) {
  ExpectSameAsExhaustive(testing::RandomProblem(200, 12, 1), Range(0, 12), {}, 1);
  ExpectSameAsExhaustive(testing::RandomProblem(150, 15, 2), Range(0, 15), {}, 3);
  ExpectSameAsExhaustive(testing::RandomProblem(300, 20, 3), Range(0, 20), {}, 1);
}

TEST(FindBestSubsets, MatchesExhaustiveSearchOnIllConditionedProblems) {
  for (double condition : {1e4, 1e6}) {
    SCOPED_TRACE(condition);
    ExpectSameAsExhaustive(testing::IllConditionedProblem(400, 14, condition, 4), Range(0, 14), {},
                           2);
    ExpectSameAsExhaustive(testing::IllConditionedProblem(500, 17, condition, 5), Range(0, 17), {},
                           1);
  }
}

TEST(FindBestSubsets, KeepsForcedColumnsInEveryModelAndSearchesOnlyTheCandidates) {
  const DenseProblem problem = testing::RandomProblem(250, 16, 6);
  ExpectSameAsExhaustive(problem, {1, 3, 4, 6, 8, 9, 10, 12, 13, 15}, {0, 7, 11}, 2);
}

TEST(FindBestSubsets, LeavesOutADependentColumnAndSaysSo) {
  DenseProblem problem = testing::RandomProblem(120, 8, 7);
  problem.x.col(5) = problem.x.col(1) - 2.0 * problem.x.col(3);
  const QrAccumulator acc = testing::AccumulateInBlocks(problem, 50);
  const SubsetSearchResult got = FindBestSubsets(acc, Range(0, 8), {}, SubsetSearchOptions());
  EXPECT_EQ(got.excluded_dependent, std::vector<int>{5});
  EXPECT_EQ(got.candidates.size(), 7u);
  EXPECT_EQ(got.sizes.size(), 8u);
}

TEST(FindBestSubsets, UnderATimeBudgetSaysWhichSizesAreProven) {
  const DenseProblem problem = testing::IllConditionedProblem(2000, 60, 1e5, 8);
  const QrAccumulator acc = testing::AccumulateInBlocks(problem, 500);
  SubsetSearchOptions options;
  options.time_budget_s = 0.05;
  const SubsetSearchResult got = FindBestSubsets(acc, Range(0, 60), {}, options);
  ASSERT_FALSE(got.completed);
  EXPECT_LT(got.seconds, 1.0);
  int proven = 0;
  for (const auto& s : got.sizes) {
    ASSERT_FALSE(s.best.empty()) << "size " << s.size;
    EXPECT_LE(s.rss_lower_bound, s.best[0].rss * (1 + 1e-12));
    if (s.proven_optimal) ++proven;
  }
  // The full model, the empty one and the sizes just below the full model are
  // settled early; mid-size subsets are not, and the report says how many are.
  EXPECT_TRUE(got.sizes[0].proven_optimal);
  EXPECT_TRUE(got.sizes[60].proven_optimal);
  EXPECT_LT(proven, 61);
  EXPECT_EQ(got.num_proven(), proven);
  EXPECT_NE(got.BriefReport().find("stopped by the time budget"), std::string::npos);
}

TEST(FindBestSubsets, RejectsBadColumnListsWithAnInputError) {
  const QrAccumulator acc = testing::AccumulateInBlocks(testing::RandomProblem(30, 4, 9), 10);
  EXPECT_THROW(FindBestSubsets(acc, {0, 1, 4}, {}, {}), InputError);
  EXPECT_THROW(FindBestSubsets(acc, {0, 1}, {1}, {}), InputError);
  SubsetSearchOptions bad;
  bad.num_best = 0;
  EXPECT_THROW(FindBestSubsets(acc, {0, 1}, {}, bad), InputError);
  SubsetSearchOptions no_threads;
  no_threads.search_threads = 0;
  EXPECT_THROW(FindBestSubsets(acc, {0, 1}, {}, no_threads), InputError);
}

}  // namespace
}  // namespace aeroid
