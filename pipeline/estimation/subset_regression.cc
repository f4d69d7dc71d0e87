// Set-up and results of the leaps-and-bounds search (see subset_regression.h):
// reduces the accumulator to the forced and candidate columns, leaves out
// dependent columns, projects the forced ones out and runs the tree.
#include "estimation/subset_regression.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>

#include <fmt/format.h>
#include <Eigen/QR>

#include "core/error.h"
#include "estimation/leaps_tree.h"

namespace aeroid {
namespace {

void CheckColumns(const std::vector<int>& cols, int p, const char* what, std::set<int>* seen) {
  for (int c : cols) {
    if (c < 0 || c >= p) {
      throw InputError(fmt::format("subset regression {} column {}", what, c),
                       fmt::format("the column index is outside 0..{}", p - 1),
                       "list only columns of the linearised problem");
    }
    if (!seen->insert(c).second) {
      throw InputError(fmt::format("subset regression {} column {}", what, c),
                       "the column is listed twice (or as both forced and candidate)",
                       "list each column once, either forced-in or candidate");
    }
  }
}

}  // namespace

bool SubsetSearchOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (max_size < -1) return fail("max_size must be -1 (all) or >= 0");
  if (num_best < 1 || num_best > 1000) return fail("num_best must be in 1..1000");
  if (!(time_budget_s >= 0.0)) return fail("time_budget_s must be >= 0");
  if (!(dependence_tolerance > 0.0 && dependence_tolerance <= 1e-2))
    return fail("dependence_tolerance must be in (0, 1e-2]");
  if (search_threads < 1 || search_threads > 64) return fail("search_threads must be in 1..64");
  return true;
}

int SubsetSearchResult::num_proven() const {
  int n = 0;
  for (const auto& s : sizes) n += s.proven_optimal ? 1 : 0;
  return n;
}

std::string SubsetSearchResult::BriefReport() const {
  return fmt::format(
      "leaps and bounds: {} candidates ({} forced in, {} dependent left out), sizes 0..{}, "
      "{} nodes ({} pruned), {:.3f} s, {}",
      candidates.size(), forced.size(), excluded_dependent.size(),
      static_cast<int>(sizes.size()) - 1, nodes_expanded, nodes_pruned, seconds,
      completed ? "complete: every size proven optimal"
                : fmt::format("stopped by the time budget: {} of {} sizes proven optimal",
                              num_proven(), sizes.size()));
}

SubsetSearchResult FindBestSubsets(const QrAccumulator& problem, const std::vector<int>& candidates,
                                   const std::vector<int>& forced,
                                   const SubsetSearchOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("subset search options", error);
  const auto start = std::chrono::steady_clock::now();
  const int p = problem.num_columns();
  std::set<int> seen;
  CheckColumns(forced, p, "forced", &seen);
  CheckColumns(candidates, p, "candidate", &seen);

  SubsetSearchResult result;
  result.num_rows = problem.num_rows();
  // Leave out columns dependent on the ones before them (forced first).
  std::vector<int> order = forced;
  order.insert(order.end(), candidates.begin(), candidates.end());
  const QrAccumulator all = problem.ReducedTo(order);
  std::vector<int> kept;
  for (size_t j = 0; j < order.size(); ++j) {
    const double norm = all.r_factor().col(j).head(j + 1).norm();
    const bool dependent = !(std::abs(all.r_factor()(j, j)) > options.dependence_tolerance * norm);
    if (dependent) {
      result.excluded_dependent.push_back(order[j]);
    } else {
      kept.push_back(order[j]);
      (j < forced.size() ? result.forced : result.candidates).push_back(order[j]);
    }
  }
  const QrAccumulator red = problem.ReducedTo(kept);
  const int m = static_cast<int>(result.candidates.size());

  internal::LeapsTreeInput in;
  in.r = red.r_factor().bottomRightCorner(m, m);
  in.z = red.qt_residual().tail(m);
  in.base_rss = red.residual_sum_of_squares();
  in.ids = result.candidates;
  in.max_size = options.max_size < 0 ? m : std::min(options.max_size, m);
  in.num_best = options.num_best;
  in.time_budget_s = options.time_budget_s;
  in.num_threads = options.search_threads;
  result.rss_full = red.residual_sum_of_squares();
  result.rss_forced_only = result.rss_full + in.z.squaredNorm();

  internal::LeapsTreeOutput tree = internal::RunLeapsTree(in);
  result.completed = tree.completed;
  result.nodes_expanded = tree.nodes_expanded;
  result.nodes_pruned = tree.nodes_pruned;
  result.windows = tree.windows;
  result.sizes.resize(in.max_size + 1);
  for (int k = 0; k <= in.max_size; ++k) {
    SubsetSizeResult& s = result.sizes[k];
    s.size = k;
    s.best = std::move(tree.best[k]);
    s.subsets_evaluated = tree.evaluated[k];
    const double lb = tree.unexplored_lower_bound[k];
    const bool full = static_cast<int>(s.best.size()) == in.num_best;
    const double worst =
        s.best.empty() ? std::numeric_limits<double>::infinity() : s.best.back().rss;
    s.proven_optimal = std::isinf(lb) || (full && lb >= worst);
    s.rss_lower_bound = s.best.empty() ? lb : std::min(lb, s.best.front().rss);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

SubsetFit FitColumns(const QrAccumulator& problem, const std::vector<int>& columns) {
  std::set<int> seen;
  CheckColumns(columns, problem.num_columns(), "fitted", &seen);
  const int p = problem.num_columns(), q = static_cast<int>(columns.size());
  Eigen::MatrixXd a(p, q);
  for (int j = 0; j < q; ++j) a.col(j) = problem.r_factor().col(columns[j]);
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  SubsetFit fit;
  fit.coefficients = q > 0 ? Eigen::VectorXd(qr.solve(problem.qt_residual())) : Eigen::VectorXd();
  fit.rss = problem.SumOfSquaresAt(columns, fit.coefficients);
  return fit;
}

}  // namespace aeroid
