// Linear resampling onto uniform grids (see resample.h).
#include "io/resample.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace aeroid {

Eigen::VectorXd UniformGrid(double t0, double dt, int n) {
  Eigen::VectorXd g(n);
  for (int k = 0; k < n; ++k) g[k] = t0 + k * dt;
  return g;
}

int UniformGridSize(double t_begin, double t_end, double dt) {
  AEROID_CHECK(dt > 0 && t_end >= t_begin);
  return static_cast<int>(std::floor((t_end - t_begin) / dt + 1e-9)) + 1;
}

Eigen::VectorXd InterpolateLinear(std::span<const double> t, std::span<const double> x,
                                  const Eigen::VectorXd& at) {
  AEROID_CHECK(t.size() == x.size() && !t.empty());
  const size_t n = t.size();
  Eigen::VectorXd out(at.size());
  size_t j = 0;  // hint: grid points usually increase
  for (Eigen::Index k = 0; k < at.size(); ++k) {
    const double s = at[k];
    if (s <= t[0]) {
      out[k] = x[0];
      continue;
    }
    if (s >= t[n - 1]) {
      out[k] = x[n - 1];
      continue;
    }
    if (j + 1 >= n || t[j] > s) j = 0;
    if (t[j + 1] < s) {
      // Advance linearly a few steps, then fall back to a binary search.
      size_t steps = 0;
      while (j + 1 < n && t[j + 1] < s && steps < 8) ++j, ++steps;
      if (t[j + 1] < s)
        j = static_cast<size_t>(std::upper_bound(t.begin(), t.end(), s) - t.begin()) - 1;
    }
    const double w = (s - t[j]) / (t[j + 1] - t[j]);
    out[k] = x[j] + w * (x[j + 1] - x[j]);
  }
  return out;
}

}  // namespace aeroid
