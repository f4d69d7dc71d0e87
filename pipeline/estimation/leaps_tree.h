// Internal to subset_regression.cc: the depth-first leaps-and-bounds tree on
// an m x m upper-triangular R factor (forced-in columns already projected
// out). See subset_regression.h for the method.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "estimation/subset_regression.h"

namespace aeroid::internal {

struct LeapsTreeInput {
  Eigen::MatrixXd r;      // m x m upper triangular, nonsingular
  Eigen::VectorXd z;      // Q'y for these columns
  double base_rss = 0.0;  // RSS of the model with all m columns
  std::vector<int> ids;   // column id reported for each of the m columns
  int max_size = 0;       // largest subset size of interest, <= m
  int num_best = 1;
  double time_budget_s = 0.0;  // 0 = none
  // Per-size separable bounds (subset_bounds.h, the refined weights of the
  // root model); off: every size below a node is bounded by its RSS alone.
  bool separable_bounds = true;
  int num_threads = 1;  // 1 or 2 (more are not used)
};

struct LeapsTreeOutput {
  std::vector<std::vector<RankedSubset>> best;  // per size 0..max_size, ascending RSS
  std::vector<double> unexplored_lower_bound;   // per size; +inf when nothing left unexplored
  std::vector<int64_t> evaluated;               // per size
  int64_t nodes_expanded = 0;
  int64_t nodes_pruned = 0;
  bool completed = true;
  std::vector<SubsetSearchWindow> windows;  // ascending sizes
};

LeapsTreeOutput RunLeapsTree(const LeapsTreeInput& input);

}  // namespace aeroid::internal
