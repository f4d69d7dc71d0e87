// Good subsets of every size before the leaps-and-bounds tree starts
// (internal to the subset search): forward selection, backward elimination,
// and a replacement (exchange) search from each, which swaps one column in
// for one column out while the RSS falls. They give every size a tight
// threshold from the first node on, and a best-found answer if the time
// budget stops the tree at once. A third start for size k is the best
// subset found for k-1 plus forward selection's next column. Heuristics
// only: nothing here is claimed optimal; the tree proves or improves them.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace aeroid::internal {

struct IncumbentSubset {
  double rss = 0.0;
  std::vector<int> positions;  // columns of r, ascending
};

// For each size 0..max_size, up to a few distinct subsets (best first) of
// the columns of the m x m upper-triangular, nonsingular `r` with z = Q'y,
// RSS = base_rss + ||z - r_S b||^2.
std::vector<std::vector<IncumbentSubset>> FindIncumbents(const Eigen::MatrixXd& r,
                                                         const Eigen::VectorXd& z, double base_rss,
                                                         int max_size);

// One replacement search from `start` (positions of r): repeatedly makes the
// single swap (one column out, one in) that lowers the RSS most, until none
// does or `max_swaps` were made. Each step is one QR of the subset and
// closed-form swap costs, O(m^2 k).
IncumbentSubset ExchangeSearch(const Eigen::MatrixXd& r, const Eigen::VectorXd& z, double base_rss,
                               std::vector<int> start, int max_swaps = 200);

}  // namespace aeroid::internal
