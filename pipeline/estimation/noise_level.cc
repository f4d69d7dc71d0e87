// Difference-based robust noise-level estimate (see noise_level.h).
#include "estimation/noise_level.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace aeroid {
namespace {
double Median(std::vector<double> v) {
  auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  double hi = *mid;
  double lo = *std::max_element(v.begin(), mid);
  return 0.5 * (lo + hi);
}
}  // namespace

double EstimateNoiseRms(const Eigen::VectorXd& y) {
  const Eigen::Index n = y.size();
  if (n < 5) return 0.0;
  std::vector<double> d2(n - 2);
  for (Eigen::Index i = 1; i + 1 < n; ++i) d2[i - 1] = y[i + 1] - 2.0 * y[i] + y[i - 1];
  const double med = Median(d2);
  for (double& d : d2) d = std::abs(d - med);
  return 1.4826 * Median(d2) / std::sqrt(6.0);
}

}  // namespace aeroid
