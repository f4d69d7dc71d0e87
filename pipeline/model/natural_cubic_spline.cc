// Natural cubic spline weights (see natural_cubic_spline.h). On the interval
// [x_k, x_k+1] of width h, with t = (x - x_k)/h and u = 1 - t:
//   S(x) = u c_k + t c_k+1 + h^2/6 [(u^3 - u) m_k + (t^3 - t) m_k+1],
// and the second derivatives m = S c come from the tridiagonal continuity
// equations of the interior knots with m_0 = m_n-1 = 0.
#include "model/natural_cubic_spline.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "core/error.h"

namespace aeroid {

std::string_view ExtrapolationName(Extrapolation e) {
  return e == Extrapolation::kClamp ? "clamp" : "linear";
}

std::optional<Extrapolation> FindExtrapolation(std::string_view name) {
  if (name == "clamp") return Extrapolation::kClamp;
  if (name == "linear") return Extrapolation::kLinear;
  return std::nullopt;
}

NaturalCubicSpline::NaturalCubicSpline(std::vector<double> knots) : knots_(std::move(knots)) {
  const int n = size();
  AEROID_CHECK_MSG(n >= 2, "a spline needs at least two knots");
  for (int i = 0; i + 1 < n; ++i)
    AEROID_CHECK_MSG(std::isfinite(knots_[i]) && knots_[i] < knots_[i + 1],
                     "spline knots must be finite and strictly increasing");
  map_.assign(static_cast<size_t>(n) * n, 0.0);
  if (n == 2) return;
  // Interior equations i = 1..n-2:
  //   h_{i-1}/6 m_{i-1} + (h_{i-1}+h_i)/3 m_i + h_i/6 m_{i+1}
  //     = (c_{i+1}-c_i)/h_i - (c_i-c_{i-1})/h_{i-1}.
  const int k = n - 2;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(k, k);
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(k, n);
  for (int i = 1; i <= n - 2; ++i) {
    const double h0 = knots_[i] - knots_[i - 1], h1 = knots_[i + 1] - knots_[i];
    a(i - 1, i - 1) = (h0 + h1) / 3.0;
    if (i > 1) a(i - 1, i - 2) = h0 / 6.0;
    if (i < n - 2) a(i - 1, i) = h1 / 6.0;
    d(i - 1, i - 1) = 1.0 / h0;
    d(i - 1, i) = -1.0 / h0 - 1.0 / h1;
    d(i - 1, i + 1) = 1.0 / h1;
  }
  // The system is symmetric and strictly diagonally dominant.
  const Eigen::MatrixXd interior = a.ldlt().solve(d);
  for (int r = 0; r < k; ++r)
    for (int c = 0; c < n; ++c) map_[(r + 1) * n + c] = interior(r, c);
}

void NaturalCubicSpline::InteriorWeights(double x, double* w, double* dw_dx) const {
  const int n = size();
  int k = static_cast<int>(std::upper_bound(knots_.begin(), knots_.end(), x) - knots_.begin()) - 1;
  k = std::clamp(k, 0, n - 2);
  const double h = knots_[k + 1] - knots_[k];
  const double t = (x - knots_[k]) / h, u = 1.0 - t;
  const double a = (u * u * u - u) * h * h / 6.0, b = (t * t * t - t) * h * h / 6.0;
  const double da = (1.0 - 3.0 * u * u) * h / 6.0, db = (3.0 * t * t - 1.0) * h / 6.0;
  const double* mk = &map_[k * n];
  const double* mk1 = &map_[(k + 1) * n];
  for (int i = 0; i < n; ++i) {
    w[i] = a * mk[i] + b * mk1[i];
    dw_dx[i] = da * mk[i] + db * mk1[i];
  }
  w[k] += u;
  w[k + 1] += t;
  dw_dx[k] -= 1.0 / h;
  dw_dx[k + 1] += 1.0 / h;
}

void NaturalCubicSpline::Weights(double x, Extrapolation extrapolation, double* w,
                                 double* dw_dx) const {
  const int n = size();
  const double lo = knots_.front(), hi = knots_.back();
  if (!(x < lo || x > hi)) {  // inside, or NaN (which propagates)
    InteriorWeights(x, w, dw_dx);
    return;
  }
  const double end = x < lo ? lo : hi;
  InteriorWeights(end, w, dw_dx);
  if (extrapolation == Extrapolation::kClamp) {
    std::fill(dw_dx, dw_dx + n, 0.0);
  } else {
    for (int i = 0; i < n; ++i) w[i] += dw_dx[i] * (x - end);
  }
}

double NaturalCubicSpline::Evaluate(std::span<const double> values, double x,
                                    Extrapolation extrapolation, double* d_dx) const {
  AEROID_CHECK(static_cast<int>(values.size()) == size());
  // Small knot counts are the rule; a stack buffer keeps this allocation-free.
  constexpr int kStack = 32;
  double ws[kStack], dws[kStack];
  std::vector<double> heap;
  double* w = ws;
  double* dw = dws;
  if (size() > kStack) {
    heap.resize(2 * size());
    w = heap.data();
    dw = heap.data() + size();
  }
  Weights(x, extrapolation, w, dw);
  double v = 0.0, dv = 0.0;
  for (int i = 0; i < size(); ++i) {
    v += w[i] * values[i];
    dv += dw[i] * values[i];
  }
  if (d_dx) *d_dx = dv;
  return v;
}

}  // namespace aeroid
