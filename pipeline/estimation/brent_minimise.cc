// Brent's one-dimensional minimiser (see brent_minimise.h).
#include "estimation/brent_minimise.h"

#include <cmath>

#include "core/error.h"

namespace aeroid {

BrentResult BrentMinimise(const std::function<double(double)>& f, double lo, double hi,
                          double x0, double f0, const BrentOptions& options) {
  AEROID_CHECK(lo < x0 && x0 < hi && options.tolerance > 0.0 && options.max_evaluations >= 1);
  const double kGoldenStep = 0.5 * (3.0 - std::sqrt(5.0));  // 0.381966...
  // a, b: the bracket; x: the best point so far, w the second best, v the
  // previous w; d the last step, e the step before it.
  double a = lo, b = hi;
  double x = x0, w = x0, v = x0;
  double fx = f0, fw = f0, fv = f0;
  double d = 0.0, e = 0.0;
  BrentResult r;
  const double tol = options.tolerance;
  while (true) {
    const double m = 0.5 * (a + b);
    if (std::abs(x - m) <= 2.0 * tol - 0.5 * (b - a)) {
      r.converged = true;
      break;
    }
    if (r.evaluations >= options.max_evaluations) break;
    bool golden = true;
    if (std::abs(e) > tol) {
      // The parabola through (x, fx), (w, fw), (v, fv): its vertex at x + p/q.
      double rr = (x - w) * (fx - fv);
      double q = (x - v) * (fx - fw);
      double p = (x - v) * q - (x - w) * rr;
      q = 2.0 * (q - rr);
      if (q > 0.0) p = -p;
      q = std::abs(q);
      const double e_prev = e;
      e = d;
      // Taken only if it falls inside the bracket and is less than half the
      // step before last (else the parabola is not converging).
      if (std::abs(p) < std::abs(0.5 * q * e_prev) && p > q * (a - x) && p < q * (b - x)) {
        d = p / q;
        const double u = x + d;
        if (u - a < 2.0 * tol || b - u < 2.0 * tol) d = x < m ? tol : -tol;
        golden = false;
      }
    }
    if (golden) {
      e = x < m ? b - x : a - x;
      d = kGoldenStep * e;
    }
    const double u = std::abs(d) >= tol ? x + d : x + (d > 0.0 ? tol : -tol);
    const double fu = f(u);
    ++r.evaluations;
    if (fu <= fx) {
      if (u < x)
        b = x;
      else
        a = x;
      v = w, fv = fw;
      w = x, fw = fx;
      x = u, fx = fu;
    } else {
      if (u < x)
        a = u;
      else
        b = u;
      if (fu <= fw || w == x) {
        v = w, fv = fw;
        w = u, fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u, fv = fu;
      }
    }
  }
  r.x = x;
  r.f = fx;
  return r;
}

}  // namespace aeroid
