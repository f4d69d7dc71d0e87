// The simple filter's products of a Jacobian with the sensitivities (internal
// to simple_filter.cc; here so that the tests can hold its two paths to each
// other): out = m * s, s = d x / d theta row-major (12 x nc), m a fixed-size
// Jacobian (12 x 12 d xdot / d x, 10 x 12 outputs, 3 x 12 specific force) or
// a block of one. Most of s's rows are zero in a longitudinal case (v, p, r,
// phi, psi, east) and most of m's entries are, so the product runs over the
// live rows of s only.
//
//   SparseTimes(jac.d_state, sens, &sdot);
//
// Each output row is the sum over the live rows k of s, in ascending k, of
// m(r, k) * s.row(k) for the non-zero m(r, k), starting from +0 (a row with
// none is +0). The sums run in vector registers, 4 and 2 columns at a time:
// lane by lane the very products and sums of the scalar loop.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <utility>

#include "estimation/rk4_transition.h"  // Sensitivities
#include "model/rigid_body_state.h"

namespace aeroid::internal {

// The products run on 4 doubles at a time where the processor has AVX2 (a
// clone per instruction set, picked at load time); the arithmetic per
// element is the same in every clone (no FMA, no reassociation).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define AEROID_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define AEROID_VECTOR_CLONES
#endif

// The rows of s (n columns) with a non-zero entry, ascending; returns their
// number. A live row mostly shows it in its first entry; the others are
// tested by ORs of the entries' bits without the sign (zero only for +-0),
// which vectorise (comparisons of doubles into bools did not), four at a
// time: the last four overlap the others when n is not a multiple of four
// (an entry ORed twice changes nothing), instead of a scalar tail.
template <int kCols>
[[gnu::always_inline]] inline int LiveRows(const Sensitivities& s, int nc,
                                           std::array<int, kStateSize>* live) {
  using U4 = uint64_t __attribute__((vector_size(32)));
  constexpr uint64_t kMagnitude = 0x7fffffffffffffffULL;
  const int n = kCols > 0 ? kCols : nc;
  const int fours = n / 4;
  int num_live = 0;
  for (int k = 0; k < kStateSize; ++k) {
    const double* sk = s.row(k).data();
    bool nonzero = n > 0 && !(sk[0] == 0.0);
    if (!nonzero) {
      U4 bits4 = {0, 0, 0, 0};
      for (int q = 0; q < fours; ++q) {
        U4 x;
        std::memcpy(&x, sk + 4 * q, sizeof x);
        bits4 |= x & kMagnitude;
      }
      const bool overlap = n >= 4 && n % 4 != 0;
      if (overlap) {
        U4 x;
        std::memcpy(&x, sk + n - 4, sizeof x);
        bits4 |= x & kMagnitude;
      }
      uint64_t bits = bits4[0] | bits4[1] | bits4[2] | bits4[3];
      if (!overlap)
        for (int c = 4 * fours; c < n; ++c) bits |= std::bit_cast<uint64_t>(sk[c]) & kMagnitude;
      nonzero = bits != 0;
    }
    if (nonzero) (*live)[num_live++] = k;
  }
  return num_live;
}

// o = sum over t < np of as[t] * row ks[t] of s, kWidth columns, summed in
// registers (adding into the stored row loaded and stored it per entry), 4
// and 2 columns at a time in vector registers: lane by lane the very
// products and sums of the scalar loop, which the compiler had left scalar
// for a run-time np.
template <int kWidth>
[[gnu::always_inline]] inline void SumRow(const std::array<int, kStateSize>& ks,
                                          const std::array<double, kStateSize>& as, int np,
                                          const Sensitivities& s, double* __restrict o) {
  using V4 = double __attribute__((vector_size(32)));
  using V2 = double __attribute__((vector_size(16)));
  constexpr int kFours = kWidth / 4, kTwos = (kWidth % 4) / 2, kOnes = kWidth % 2;
  constexpr int kTwoAt = 4 * kFours, kOneAt = kTwoAt + 2 * kTwos;
  V4 acc4[kFours > 0 ? kFours : 1];
  for (V4& v : acc4) v = V4{0.0, 0.0, 0.0, 0.0};
  V2 acc2 = {0.0, 0.0};
  double acc1 = 0.0;
  for (int t = 0; t < np; ++t) {
    const double a = as[t];
    const double* __restrict sk = s.row(ks[t]).data();
    const V4 a4 = {a, a, a, a};
    for (int q = 0; q < kFours; ++q) {
      V4 x;
      std::memcpy(&x, sk + 4 * q, sizeof x);
      acc4[q] += a4 * x;
    }
    if constexpr (kTwos > 0) {
      V2 x;
      std::memcpy(&x, sk + kTwoAt, sizeof x);
      acc2 += V2{a, a} * x;
    }
    if constexpr (kOnes > 0) acc1 += a * sk[kOneAt];
  }
  for (int q = 0; q < kFours; ++q) std::memcpy(o + 4 * q, &acc4[q], sizeof acc4[q]);
  if constexpr (kTwos > 0) std::memcpy(o + kTwoAt, &acc2, sizeof acc2);
  if constexpr (kOnes > 0) o[kOneAt] = acc1;
}

template <int kCols, typename M, typename Out>
AEROID_VECTOR_CLONES void SparseTimesOf(const M& m, const Sensitivities& s, int nc, Out* out) {
  const int n = kCols > 0 ? kCols : nc;
  std::array<int, kStateSize> live;
  const int num_live = LiveRows<kCols>(s, nc, &live);
  if constexpr (kCols == 0) {  // a long row: into the stored row, entry by entry
    for (int r = 0; r < m.rows(); ++r) {
      double* __restrict o = out->row(r).data();
      for (int c = 0; c < n; ++c) o[c] = 0.0;
      for (int t = 0; t < num_live; ++t) {
        const int k = live[t];
        const double a = m(r, k);
        if (a == 0.0) continue;
        const double* __restrict sk = s.row(k).data();
        for (int c = 0; c < n; ++c) o[c] += a * sk[c];
      }
    }
  } else {
    // Bit t of nonzero[r]: m(r, live[t]) != 0 (a NaN counts), from whole
    // columns of m at a time (they are contiguous); then each row's entries
    // in ascending t, as testing them one by one gave them.
    constexpr int kRows = M::RowsAtCompileTime;
    static_assert(kRows > 0 && kRows <= kStateSize && !M::IsRowMajor);
    std::array<uint64_t, kRows> nonzero{};
    for (int t = 0; t < num_live; ++t) {
      const double* col = m.data() + static_cast<Eigen::Index>(live[t]) * m.outerStride();
      const uint64_t bit = uint64_t{1} << t;
      for (int r = 0; r < kRows; ++r)
        nonzero[r] |= (0 - static_cast<uint64_t>(col[r] != 0.0)) & bit;
    }
    std::array<int, kStateSize> ks;
    std::array<double, kStateSize> as;
    for (int r = 0; r < kRows; ++r) {
      int np = 0;  // the row's non-zero entries on live rows of s
      for (uint64_t bits = nonzero[r]; bits != 0; bits &= bits - 1) {
        const int k = live[std::countr_zero(bits)];
        ks[np] = k;
        as[np++] = m(r, k);
      }
      SumRow<kCols>(ks, as, np, s, out->row(r).data());
    }
  }
}

// The kernels for 0 (any length) to 16 columns.
template <typename M, typename Out, int... kN>
constexpr auto SparseTimesKernels(std::integer_sequence<int, kN...>) {
  return std::array{&SparseTimesOf<kN, M, Out>...};
}

template <typename M, typename Out>
void SparseTimes(const M& m, const Sensitivities& s, Out* out) {
  static constexpr auto kKernels =
      SparseTimesKernels<M, Out>(std::make_integer_sequence<int, 17>());
  const int nc = static_cast<int>(s.cols());
  kKernels[nc < static_cast<int>(kKernels.size()) ? nc : 0](m, s, nc, out);
}

}  // namespace aeroid::internal
