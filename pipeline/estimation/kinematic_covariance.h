// The kinematic filter's covariance kernels (extended_kalman_filter.h), on
// double and ceres::Jet<double, N> alike: the sparse propagation of the
// kinematic and gust blocks and the sequential scalar update, with the
// helpers that tell a constant-zero Jet. Split from the filter to keep each
// file short; the filter is their only user besides the tests.
#pragma once

#include <array>
#include <type_traits>

#include <ceres/jet.h>
#include <Eigen/Core>

#include "estimation/jet_kernels.h"
#include "estimation/kinematic_force_model.h"
#include "estimation/kinematic_model.h"

namespace aeroid {

inline double ValueOf(double x) { return x; }
template <int N>
double ValueOf(const ceres::Jet<double, N>& x) {
  return x.a;
}
inline bool IsConstantZero(double x) { return x == 0.0; }
template <int N>
bool IsConstantZero(const ceres::Jet<double, N>& x) {
  return x.a == 0.0 && x.v.isZero();
}

// Kinematic states plus the three gust states, then the force model's
// coefficients (kinematic_force_model.h).
inline constexpr int kKinGusts = 3;
inline constexpr int kKinFilterStates = kKinStates + kKinGusts;
inline constexpr int kKinAllStates = kKinFilterStates + kKinForceStates;

namespace internal {

// Indices (below ns) of the entries of row j of c that are not constant zero;
// returns their number.
template <typename T, int N>
int NonZeroIndices(const Eigen::Matrix<T, 7, N>& c, int j, int ns,
                   std::array<int, kKinAllStates>* nz) {
  int n = 0;
  for (int q = 0; q < ns; ++q)
    if (!IsConstantZero(c(j, q))) (*nz)[n++] = q;
  return n;
}

// Sequential scalar update (exact for a diagonal measurement noise) with a
// measurement row whose non-zero entries are row(a) at states nz[a], a <
// nnz, on the first ns states: pc = P c', s = c P c' + r2, x += pc e / s,
// P -= pc pc' / s. Returns s. Used by the outputs and the force
// pseudo-measurements alike. Reads and writes only the lower half of P (the
// upper half is stale afterwards: MirrorLower before anything reads it), so
// a sample's updates mirror P once instead of once each; the lower half holds
// the very numbers the mirrored update gave.
template <typename T, int N, typename Row>
T ScalarUpdate(const std::array<int, kKinAllStates>& nz, int nnz, const Row& row, const T& e,
               const T& r2, int ns, Eigen::Matrix<T, N, 1>* x_inout,
               Eigen::Matrix<T, N, N>* p_inout) {
  Eigen::Matrix<T, N, 1>& x = *x_inout;
  Eigen::Matrix<T, N, N>& p = *p_inout;
  Eigen::Matrix<T, N, 1> pc = Eigen::Matrix<T, N, 1>::Zero();
  for (int a = 0; a < nnz; ++a) {
    const T& ca = row(a);
    const int q = nz[a];
    // P(r, q) from the lower half: across row q above the diagonal, down
    // column q (contiguous) from it.
    for (int r = 0; r < q && r < ns; ++r) AddProduct(&pc[r], p(q, r), ca);
    const T* __restrict col = p.col(q).data();
    for (int r = q; r < ns; ++r) AddProduct(&pc[r], col[r], ca);
  }
  T s = r2;
  for (int a = 0; a < nnz; ++a) AddProduct(&s, row(a), pc[nz[a]]);
  const T s_inv = T(1.0) / s;
  Eigen::Matrix<T, N, 1> k;
  for (int r = 0; r < ns; ++r) {
    k[r] = pc[r] * s_inv;
    AddProduct(&x[r], k[r], e);
  }
  // P(r, q) -= k_r pc_q on the lower half, down each column (each element
  // gets the one product it got row by row). On doubles whole columns: the
  // upper half's extra entries (stale, overwritten by MirrorLower and read
  // by nothing before it) cost less than the triangle's ragged loops.
  for (int q = 0; q < ns; ++q) {
    T* __restrict col = p.col(q).data();
    const T& pq = pc[q];
    const int r0 = std::is_same_v<T, double> ? 0 : q;
    for (int r = r0; r < ns; ++r) SubProduct(&col[r], k[r], pq);
  }
  return s;
}

// Copies the lower half of P's first ns rows and columns to the upper.
template <typename T, int N>
void MirrorLower(int ns, Eigen::Matrix<T, N, N>* p_inout) {
  Eigen::Matrix<T, N, N>& p = *p_inout;
  for (int q = 1; q < ns; ++q)
    for (int r = 0; r < q; ++r) p(r, q) = p(q, r);
}

// Kinematic block: P <- Phi P Phi' + dt^2 G diag(sigma^2) G' with Phi = I + B,
// B = Ad + Ad^2/2, on the columns of Ad that are not constant zero (the
// kinematics do not depend on heading or altitude, so two of seven are), and
// on the lower half of the symmetric result, mirrored. Exactly the dense
// formula otherwise. With N > 7 (gust states 7..ns-1, which the kinematics do
// not depend on) the cross block becomes Phi P_kg; the gust block is left to
// the caller. P must be exactly symmetric on its first ns rows and columns
// (the filter mirrors it after each sample's updates, and the propagation
// keeps it so): B P is read down P's columns.
//
// Every sum skips the terms with a constant-zero factor (the zeros of Ad, B
// and G: B has 26 non-zero entries of 35 in the active columns, G 16 of 42):
// such a term is an exact zero in the value and every derivative, and a sum
// that starts at +0 or at a non-zero value does not change by adding one, so
// the result is bitwise that of the dense sums, with about half the products.
template <typename T, int N>
void PropagateCovariance(const Eigen::Matrix<T, 7, 7>& ad, const Eigen::Matrix<T, 7, 6>& gm,
                         const std::array<double, kKinInputs>& sigma, const T& dt,
                         Eigen::Matrix<T, N, N>* p_inout, int ns = N) {
  using Mat7 = Eigen::Matrix<T, 7, 7>;
  // Bit k of row_nz[r] / col_nz[q]: ad(r, k) / ad(k, q) not constant zero.
  std::array<unsigned, 7> row_nz{}, col_nz{};
  std::array<int, 7> act;
  int na = 0;
  for (int q = 0; q < 7; ++q) {
    for (int r = 0; r < 7; ++r)
      if (!IsConstantZero(ad(r, q))) {
        row_nz[r] |= 1u << q;
        col_nz[q] |= 1u << r;
      }
    if (col_nz[q] != 0) act[na++] = q;
  }
  Mat7 b = ad;  // columns outside `act` are zero
  // On doubles the dense sums (the zero terms add nothing, as above), which
  // vectorise where the index lists did not; on Jets, where a term costs
  // nine products, the sparse ones.
  constexpr bool kDense = std::is_same_v<T, double>;
  for (int jj = 0; jj < na; ++jj) {
    const int j = act[jj];
    if constexpr (kDense) {  // a column of Ad at a time
      T sum[7] = {};
      for (int k = 0; k < 7; ++k) {
        const T akj = ad(k, j);
        for (int r = 0; r < 7; ++r) AddProduct(&sum[r], ad(r, k), akj);
      }
      for (int r = 0; r < 7; ++r) b(r, j) += T(0.5) * sum[r];
    } else {
      for (int r = 0; r < 7; ++r) {
        // The k with both factors non-zero, ascending (an inactive k has a
        // zero column, so it never appears).
        T sum(0.0);
        for (unsigned m = row_nz[r] & col_nz[j]; m != 0; m &= m - 1) {
          const int k = __builtin_ctz(m);
          AddProduct(&sum, ad(r, k), ad(k, j));
        }
        b(r, j) += T(0.5) * sum;
      }
    }
  }
  // Per row of B, bit k: a non-zero entry (in an active column).
  std::array<unsigned, 7> b_nz{};
  for (int r = 0; r < 7; ++r)
    for (int kk = 0; kk < na; ++kk)
      if (!IsConstantZero(b(r, act[kk]))) b_nz[r] |= 1u << act[kk];
  Eigen::Matrix<T, N, N>& p = *p_inout;
  // (B P)' on the first ns rows: column r is sum_k b(r, k) P(:, k), P being
  // exactly symmetric here (mirrored after the updates, kept so by the
  // propagation), so each term runs down a contiguous column of P where
  // B P's rows ran across P's rows, an element a stride apart; the same
  // products summed in the same order.
  Eigen::Matrix<T, N, 7> bpt;
  for (int r = 0; r < 7; ++r) {
    T* __restrict o = bpt.col(r).data();
    for (int q = 0; q < ns; ++q) o[q] = T(0.0);
    for (unsigned m = b_nz[r]; m != 0; m &= m - 1) {
      const int k = __builtin_ctz(m);
      const T& bk = b(r, k);
      const T* __restrict pk = p.col(k).data();
      for (int q = 0; q < ns; ++q) AddProduct(&o[q], bk, pk[q]);
    }
  }
  auto bp = [&](int r, int q) -> const T& { return bpt(q, r); };
  const T dt2 = dt * dt;
  Mat7 out;
  if constexpr (kDense) {
    // Whole columns of the result (the upper half unused), the dense sums in
    // the same order as the sparse ones below.
    Mat7 bp7;  // (B P) on the kinematic columns
    for (int k = 0; k < 7; ++k)
      for (int r = 0; r < 7; ++r) bp7(r, k) = bpt(k, r);
    std::array<double, kKinInputs> s2;
    for (int a = 0; a < kKinInputs; ++a) s2[a] = sigma[a] * sigma[a];
    for (int q = 0; q < 7; ++q) {
      T sum[7], noise[7] = {};
      for (int r = 0; r < 7; ++r) sum[r] = p(r, q) + bp7(r, q) + bp7(q, r);
      for (int k = 0; k < 7; ++k) {
        const T bqk = b(q, k);
        for (int r = 0; r < 7; ++r) AddProduct(&sum[r], bp7(r, k), bqk);
      }
      for (int a = 0; a < kKinInputs; ++a) {
        const T gqa = gm(q, a);
        for (int r = 0; r < 7; ++r) AddScaledProduct(&noise[r], gm(r, a), gqa, s2[a]);
      }
      for (int r = 0; r < 7; ++r) out(r, q) = sum[r] + dt2 * noise[r];
    }
  } else {
    // Per row of G, bit a: a non-zero entry for an input with noise.
    std::array<unsigned, 7> g_nz{};
    for (int r = 0; r < 7; ++r)
      for (int a = 0; a < kKinInputs; ++a)
        if (sigma[a] > 0.0 && !IsConstantZero(gm(r, a))) g_nz[r] |= 1u << a;
    for (int r = 0; r < 7; ++r)
      for (int q = 0; q <= r; ++q) {
        T sum = p(r, q) + bp(r, q) + bp(q, r);
        for (unsigned m = b_nz[q]; m != 0; m &= m - 1) {
          const int k = __builtin_ctz(m);
          AddProduct(&sum, bp(r, k), b(q, k));
        }
        T noise(0.0);
        // The inputs both rows depend on, ascending as in the dense sum.
        for (unsigned m = g_nz[r] & g_nz[q]; m != 0; m &= m - 1) {
          const int a = __builtin_ctz(m);
          const double s2 = sigma[a] * sigma[a];
          AddScaledProduct(&noise, gm(r, a), gm(q, a), s2);
        }
        out(r, q) = sum + dt2 * noise;
      }
  }
  for (int r = 0; r < 7; ++r)
    for (int q = 0; q <= r; ++q) p(r, q) = p(q, r) = out(r, q);
  if constexpr (N > 7) {
    for (int r = 0; r < 7; ++r)
      for (int q = 7; q < ns; ++q) {
        p(r, q) += bp(r, q);
        p(q, r) = p(r, q);
      }
  }
}

// Gust block of the propagation: rows and columns 7.. of P scaled by each
// gust's transition phi_a (P <- Phi P Phi' with Phi diagonal there), then the
// gust noise q_a added on the diagonal. Rows and columns from ns on (states
// not in use) stay zero.
template <typename T, int N>
void PropagateGustCovariance(const std::array<double, kKinGusts>& phi,
                             const std::array<double, kKinGusts>& q,
                             Eigen::Matrix<T, N, N>* p_inout, int ns = N) {
  Eigen::Matrix<T, N, N>& p = *p_inout;
  for (int a = 0; a < kKinGusts; ++a) {
    const int r = kKinStates + a;
    for (int c = 0; c < ns; ++c) p(r, c) *= phi[a];
    for (int c = 0; c < ns; ++c) p(c, r) *= phi[a];
    p(r, r) += T(q[a]);
  }
}

}  // namespace internal

}  // namespace aeroid
