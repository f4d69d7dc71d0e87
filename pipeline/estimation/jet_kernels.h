// Fused multiply-accumulate on doubles and ceres::Jet<double, N>, bitwise
// equal to the plain expressions they replace, for the filter's covariance
// loops (extended_kalman_filter.h):
//   AddProduct(&s, f, g)           s = s + f * g
//   SubProduct(&s, f, g)           s = s - f * g
//   AddScaledProduct(&s, f, g, c)  s = s + f * g * c   (c a double)
// ceres evaluates `s += f * g` as a temporary Jet f * g = (f.a g.a, f.a g.v +
// f.v g.a) and then a second one for the sum; these do the same operations
// on each lane in the same order (one product of the value parts; per lane
// f.a g.v_i + f.v_i g.a, then the sum), in one loop without temporaries.
// Nothing is reassociated and no fused multiply-add is formed (the build
// targets baseline x86-64, which has none), so every lane comes out as the
// Jet operators give it; the tests compare both on random Jets. s must be
// neither f nor g.
#pragma once

#include <ceres/jet.h>

namespace aeroid::internal {

[[gnu::always_inline]] inline void AddProduct(double* s, double f, double g) { *s = *s + f * g; }
[[gnu::always_inline]] inline void SubProduct(double* s, double f, double g) { *s = *s - f * g; }
[[gnu::always_inline]] inline void AddScaledProduct(double* s, double f, double g, double c) { *s = *s + f * g * c; }

template <int N>
[[gnu::always_inline]] inline void AddProduct(ceres::Jet<double, N>* s, const ceres::Jet<double, N>& f,
                       const ceres::Jet<double, N>& g) {
  s->a = s->a + f.a * g.a;
  double* __restrict sv = s->v.data();
  const double* __restrict fv = f.v.data();
  const double* __restrict gv = g.v.data();
  for (int i = 0; i < N; ++i) sv[i] = sv[i] + (f.a * gv[i] + fv[i] * g.a);
}

template <int N>
[[gnu::always_inline]] inline void SubProduct(ceres::Jet<double, N>* s, const ceres::Jet<double, N>& f,
                       const ceres::Jet<double, N>& g) {
  s->a = s->a - f.a * g.a;
  double* __restrict sv = s->v.data();
  const double* __restrict fv = f.v.data();
  const double* __restrict gv = g.v.data();
  for (int i = 0; i < N; ++i) sv[i] = sv[i] - (f.a * gv[i] + fv[i] * g.a);
}

template <int N>
[[gnu::always_inline]] inline void AddScaledProduct(ceres::Jet<double, N>* s, const ceres::Jet<double, N>& f,
                             const ceres::Jet<double, N>& g, double c) {
  s->a = s->a + f.a * g.a * c;
  double* __restrict sv = s->v.data();
  const double* __restrict fv = f.v.data();
  const double* __restrict gv = g.v.data();
  for (int i = 0; i < N; ++i) sv[i] = sv[i] + (f.a * gv[i] + fv[i] * g.a) * c;
}

}  // namespace aeroid::internal
