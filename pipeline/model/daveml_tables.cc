// Breakpoint search and table interpolation (see daveml_tables.h).
#include "model/daveml_tables.h"

#include <algorithm>
#include <cmath>

namespace aeroid {

SearchResult SearchBreakpoints(const PlanSearch& s, double x) {
  SearchResult r{0, 0.0, 0.0};
  const std::vector<double>& bp = s.breakpoints;
  const int n = static_cast<int>(bp.size());
  if (std::isnan(x)) {
    r.t = x;
    return r;
  }
  bool held = false;
  if (x < s.lo) x = s.lo, held = true;
  if (x > s.hi) x = s.hi, held = true;
  if (n == 1) return r;
  if (x < bp[0]) {
    const double inv_h = 1.0 / (bp[1] - bp[0]);
    if (s.extrapolate_below) {
      r.t = (x - bp[0]) * inv_h;
      r.dt_dx = held ? 0.0 : inv_h;
    }
    return r;
  }
  if (x >= bp[n - 1]) {
    r.index = n - 2;
    const double inv_h = 1.0 / (bp[n - 1] - bp[n - 2]);
    const bool inside = x == bp[n - 1];
    r.t = (inside || !s.extrapolate_above) ? 1.0 : 1.0 + (x - bp[n - 1]) * inv_h;
    r.dt_dx = (!held && (inside || s.extrapolate_above)) ? inv_h : 0.0;
    return r;
  }
  int i;
  if (n <= 32) {  // branch-free count of breakpoints <= x: no mispredicted jumps
    int count = 0;
    for (int k = 1; k < n - 1; ++k) count += bp[k] <= x;
    i = count;
  } else {
    i = static_cast<int>(std::upper_bound(bp.begin(), bp.end(), x) - bp.begin()) - 1;
  }
  const double inv_h = 1.0 / (bp[i + 1] - bp[i]);
  r.index = i;
  r.t = (x - bp[i]) * inv_h;
  r.dt_dx = held ? 0.0 : inv_h;
  return r;
}

namespace {

// Weights of the lower and upper corner and their derivatives in t.
void CornerWeights(Interpolation interp, double t, double w[2], double dw[2]) {
  dw[0] = dw[1] = 0.0;
  bool upper = false;
  switch (interp) {
    case Interpolation::kLinear:
    case Interpolation::kCubicSpline:
      w[0] = 1.0 - t, w[1] = t, dw[0] = -1.0, dw[1] = 1.0;
      return;
    case Interpolation::kDiscrete:
      upper = t >= 0.5;
      break;
    case Interpolation::kFloor:
      upper = t >= 1.0;
      break;
    case Interpolation::kCeiling:
      upper = t > 0.0;
      break;
  }
  w[0] = upper ? 0.0 : 1.0;
  w[1] = upper ? 1.0 : 0.0;
  if (std::isnan(t)) w[0] = w[1] = t;
}

double Spline1d(const PlanSearch& s, const PlanTable& table, const SearchResult& r, double* grad) {
  const std::vector<double>& y = table.data;
  const std::vector<double>& m = table.second_derivatives;
  const int i = r.index;
  if (s.breakpoints.size() == 1) {
    if (grad) grad[0] = 0.0;
    return y[0];
  }
  const double h = s.breakpoints[i + 1] - s.breakpoints[i];
  const double c = h * h / 6.0;
  auto value = [&](double t) {
    const double u = 1.0 - t;
    return u * y[i] + t * y[i + 1] + c * ((u * u * u - u) * m[i] + (t * t * t - t) * m[i + 1]);
  };
  auto slope = [&](double t) {  // d value / d t
    const double u = 1.0 - t;
    return y[i + 1] - y[i] + c * ((1.0 - 3.0 * u * u) * m[i] + (3.0 * t * t - 1.0) * m[i + 1]);
  };
  double t = r.t, v, dv;
  if (t < 0.0) {
    v = value(0.0) + slope(0.0) * t, dv = slope(0.0);
  } else if (t > 1.0) {
    v = value(1.0) + slope(1.0) * (t - 1.0), dv = slope(1.0);
  } else {
    v = value(t), dv = slope(t);
  }
  if (grad) grad[0] = dv * r.dt_dx;
  return v;
}

}  // namespace

double InterpolateTable(const DaveMlPlan& plan, const PlanTable& table,
                        const SearchResult* searches, double* grad) {
  // Strides of single-breakpoint dimensions are 0 (set by the compiler), so
  // both corners of such a dimension read the same value.
  const int dims = static_cast<int>(table.searches.size());
  const double* data = table.data.data();
  if (dims == 1) {
    const SearchResult& r = searches[table.searches[0]];
    if (table.interpolation[0] == Interpolation::kCubicSpline)
      return Spline1d(plan.searches[table.searches[0]], table, r, grad);
    double w[2], dw[2];
    CornerWeights(table.interpolation[0], r.t, w, dw);
    const double* y = data + r.index * table.strides[0];
    const double y1 = y[table.strides[0]];
    if (grad) grad[0] = (dw[0] * y[0] + dw[1] * y1) * r.dt_dx;
    return w[0] * y[0] + w[1] * y1;
  }
  if (dims == 2) {
    const SearchResult& r0 = searches[table.searches[0]];
    const SearchResult& r1 = searches[table.searches[1]];
    double u[2], du[2], v[2], dv[2];
    CornerWeights(table.interpolation[0], r0.t, u, du);
    CornerWeights(table.interpolation[1], r1.t, v, dv);
    const int s0 = table.strides[0], s1 = table.strides[1];
    const double* y = data + r0.index * s0 + r1.index * s1;
    const double y00 = y[0], y01 = y[s1], y10 = y[s0], y11 = y[s0 + s1];
    const double lo = v[0] * y00 + v[1] * y01, hi = v[0] * y10 + v[1] * y11;
    if (grad) {
      grad[0] = (du[0] * lo + du[1] * hi) * r0.dt_dx;
      grad[1] =
          (u[0] * (dv[0] * y00 + dv[1] * y01) + u[1] * (dv[0] * y10 + dv[1] * y11)) * r1.dt_dx;
    }
    return u[0] * lo + u[1] * hi;
  }
  double w[kMaxTableDimensions][2], dw[kMaxTableDimensions][2];
  int base = 0;
  for (int d = 0; d < dims; ++d) {
    const SearchResult& r = searches[table.searches[d]];
    CornerWeights(table.interpolation[d], r.t, w[d], dw[d]);
    base += r.index * table.strides[d];
  }
  double value = 0.0;
  double g[kMaxTableDimensions] = {};
  for (int corner = 0; corner < (1 << dims); ++corner) {
    int offset = base;
    double weight = 1.0;
    for (int d = 0; d < dims; ++d) {
      const int bit = (corner >> (dims - 1 - d)) & 1;
      offset += bit * table.strides[d];
      weight *= w[d][bit];
    }
    const double y = data[offset];
    value += weight * y;
    if (grad) {
      for (int d = 0; d < dims; ++d) {
        double partial = y;
        for (int e = 0; e < dims; ++e) {
          const int bit = (corner >> (dims - 1 - e)) & 1;
          partial *= e == d ? dw[e][bit] : w[e][bit];
        }
        g[d] += partial;
      }
    }
  }
  if (grad)
    for (int d = 0; d < dims; ++d) grad[d] = g[d] * searches[table.searches[d]].dt_dx;
  return value;
}

std::vector<double> NaturalSplineSecondDerivatives(const std::vector<double>& x,
                                                   const std::vector<double>& y) {
  const int n = static_cast<int>(x.size());
  std::vector<double> m(n, 0.0);
  if (n < 3) return m;
  // Tridiagonal system for m[1..n-2] with m[0] = m[n-1] = 0 (Thomas algorithm).
  std::vector<double> diag(n, 0.0), upper(n, 0.0), rhs(n, 0.0);
  for (int i = 1; i < n - 1; ++i) {
    const double h0 = x[i] - x[i - 1], h1 = x[i + 1] - x[i];
    diag[i] = 2.0 * (h0 + h1);
    upper[i] = h1;
    rhs[i] = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
    if (i > 1) {
      const double factor = h0 / diag[i - 1];
      diag[i] -= factor * upper[i - 1];
      rhs[i] -= factor * rhs[i - 1];
    }
  }
  for (int i = n - 2; i >= 1; --i) m[i] = (rhs[i] - upper[i] * m[i + 1]) / diag[i];
  return m;
}

}  // namespace aeroid
