// One-dimensional minimisation without derivatives: Brent's method (golden
// section safeguarding successive parabolic interpolation; R. P. Brent,
// "Algorithms for Minimization without Derivatives", 1973, ch. 5), started
// from a point whose value the caller already knows. The kinematic stage's
// noise search uses it on ln(rms) of each noise level, where the
// likelihood is smooth and nearly parabolic, so that a level takes about half
// the filter runs plain golden section took for the same precision.
#pragma once

#include <functional>

namespace aeroid {

struct BrentOptions {
  // Stops when the minimum is bracketed to within about 2 tolerance (the
  // returned point is then within that of a local minimum), > 0.
  double tolerance = 1e-2;
  int max_evaluations = 10;  // calls of f at most (the known start value not counted), >= 1
};

struct BrentResult {
  double x = 0.0, f = 0.0;  // the best point evaluated (or the start, if none was better)
  int evaluations = 0;      // calls of f
  bool converged = false;   // the bracket met the tolerance within max_evaluations
};

// Minimises f over [lo, hi] from x0 (lo < x0 < hi) with f(x0) = f0 given.
// Deterministic: the same f gives the same sequence of points.
BrentResult BrentMinimise(const std::function<double(double)>& f, double lo, double hi,
                          double x0, double f0, const BrentOptions& options);

}  // namespace aeroid
