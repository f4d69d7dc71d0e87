// Exact best-subset regression of every size by branch and bound, after
// Furnival and Wilson's "leaps and bounds" (Technometrics 16, 1974), with the
// orthogonal updates of Miller ("Subset Selection in Regression", AS 274):
// the search works on the R factor of the least-squares problem and moves and
// drops variables by Givens rotations; normal equations are never inverted.
//
//   QrAccumulator acc(p);  acc.AddRows(J, r);        // or from a dense X, y
//   SubsetSearchOptions options;  options.time_budget_s = 30;
//   SubsetSearchResult result = FindBestSubsets(acc, candidates, forced, options);
//   result.sizes[k].best[0].columns  // best k candidates (forced-in not counted)
//
// The search tree: a node holds the model M = F + C (F fixed in, C free) and
// its R factor with F projected out. Its children drop one free variable each:
// child i drops c_i and fixes c_1..c_{i-1}, which partitions the proper
// subsets of M. Every node carries a lower bound per subset size below it:
// RSS(M), raised by a separable bound (subset_bounds.h: a proven lower bound
// on the cost of dropping any q columns, from a diagonal below X'X computed
// once for the full model); a size whose bound reaches its num_best-th best
// RSS is dropped from the node's subtree, and a child is made only if some
// size in its range is still open. At every node the free variables are
// sorted by the RSS increase of dropping them (most important first; drops
// are read from R^-1 by triangular solves, the reordering is done by
// adjacent Givens swaps) and children are visited most promising first.
// A child's smallest subsets, its fixed columns alone and with one or two
// free columns more, are read off the parent's sorted triangle (a tail sum
// of z^2, one projection per added column) instead of chains of nodes
// dropping one column at a time, so a child is made only when it has four
// or more free columns.
// Before any tree, every size gets good subsets from forward selection,
// backward elimination and a replacement search from each
// (subset_incumbents.h), so thresholds are tight from the first node on.
// Sizes are searched in windows, one tree each, a fixed partition of
// 1..max size (from below widths 8, 4, 2, then single sizes; from above
// single sizes), claimed from both ends by up to two threads: a window's
// tree depends only on the problem and the window, so a completed search
// gives the same subsets, RSS and node counts on one thread or two.
// Under a time budget the search stops and every size says whether its result
// is proven optimal (its window completed) or the best found, with a lower
// bound on the RSS of any unexplored subset of that size.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "estimation/qr_accumulator.h"

namespace aeroid {

struct SubsetSearchOptions {
  // Largest number of candidates in a subset; -1 = all candidates. [-1, inf)
  int max_size = -1;
  // Subsets kept per size, best first. [1, 1000]
  int num_best = 1;
  // Wall-clock limit of the search in seconds; 0 = none. [0, inf)
  double time_budget_s = 0.0;
  // A column whose R-factor pivot is below this fraction of its norm is
  // linearly dependent on the columns before it and is left out. (0, 1e-2]
  double dependence_tolerance = 1e-9;
  // Threads searching disjoint subset sizes (one tree per size: the result
  // of a completed search does not depend on it). [1, 64]; more than 2 are
  // not used.
  int search_threads = 1;

  template <typename V>
  void VisitFields(V& v) {
    v("max_size", max_size, "largest subset size searched, -1 = all candidates", "");
    v("num_best", num_best, "best subsets kept per size, 1..1000", "");
    v("time_budget_s", time_budget_s, "wall-clock limit of the search, 0 = none", "s");
    v("dependence_tolerance", dependence_tolerance,
      "relative R-factor pivot below which a column counts as dependent, (0, 1e-2]", "");
    v("search_threads", search_threads, "threads of the subset search, 1..64 (2 used at most)", "");
  }
  bool IsValid(std::string* error) const;
};

// One subset: candidate columns (accumulator column indices, ascending), with
// the residual sum of squares of the fit on them plus the forced-in columns.
struct RankedSubset {
  double rss = 0.0;
  std::vector<int> columns;
};

struct SubsetSizeResult {
  int size = 0;                    // candidates chosen (forced-in not counted)
  std::vector<RankedSubset> best;  // ascending RSS, up to num_best
  bool proven_optimal = false;     // no unexplored subset can enter `best`
  double rss_lower_bound = 0.0;    // no subset of this size has a smaller RSS
  int64_t subsets_evaluated = 0;   // subsets of this size whose RSS was computed
};

// One tree of the search: the sizes it searched (sizes are searched in
// windows, a fixed partition of 1..max size, so results do not depend on the
// thread count), its work, and whether it completed (proving those sizes).
struct SubsetSearchWindow {
  int min_size = 0, max_size = 0;
  int thread = 0;
  int64_t nodes_expanded = 0;
  double seconds = 0.0;  // wall clock
  bool completed = false;
};

struct SubsetSearchResult {
  std::vector<int> candidates;  // searched (after dropping dependent ones)
  std::vector<int> forced;      // always in the model
  // Columns left out as dependent on the columns before them (forced ones
  // first, then candidates in the order given); they cannot change any RSS.
  std::vector<int> excluded_dependent;
  std::vector<SubsetSizeResult> sizes;  // sizes[k] for k = 0..max size
  int64_t num_rows = 0;                 // observations N
  double rss_full = 0.0;                // RSS with every candidate
  double rss_forced_only = 0.0;         // RSS with the forced-in columns alone
  int64_t nodes_expanded = 0;
  int64_t nodes_pruned = 0;
  double seconds = 0.0;
  bool completed = false;                   // false: stopped by the time budget
  std::vector<SubsetSearchWindow> windows;  // ascending sizes; not stored in artifacts

  int num_proven() const;
  std::string BriefReport() const;
};

// Best subsets of every size of `candidates` (accumulator column indices),
// with the `forced` columns in every model. Candidates and forced must be
// disjoint, valid column indices; checks are InputErrors naming the index.
SubsetSearchResult FindBestSubsets(const QrAccumulator& problem, const std::vector<int>& candidates,
                                   const std::vector<int>& forced,
                                   const SubsetSearchOptions& options);

// Least-squares fit on exactly `columns`: RSS and coefficients (in that
// order), from the reduced form. Used by tests and by cross-validation.
struct SubsetFit {
  double rss = 0.0;
  Eigen::VectorXd coefficients;
};
SubsetFit FitColumns(const QrAccumulator& problem, const std::vector<int>& columns);

}  // namespace aeroid
