// Rk4Transition (rk4_transition.h): the RK4 stages on [I_L, D_1, .., D_4],
// then S' = S + X S_L + sum_k P_k E_k.
#include "estimation/rk4_transition.h"

#include "core/error.h"

// The products run on 4 doubles at a time where the processor has AVX2
// (one clone per instruction set, picked at load time); the arithmetic per
// element is the same in both clones (no FMA, no reassociation), so the
// bits are too.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define AEROID_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define AEROID_VECTOR_CLONES
#endif

namespace aeroid {

void Rk4Transition::Begin(const Sensitivities& s, int num_directions, double dt) {
  AEROID_CHECK(num_directions >= 0 && num_directions <= kMaxDirections && dt > 0.0);
  num_live_ = 0;
  for (int k = 0; k < kStateSize; ++k) {
    if (k == kStateNorth || k == kStateEast) continue;
    const double* row = s.row(k).data();
    for (Eigen::Index c = 0; c < s.cols(); ++c)
      if (row[c] != 0.0) {
        live_[num_live_++] = k;
        break;
      }
  }
  nd_ = num_directions;
  dt_ = dt;
  width_ = num_live_ + 4 * nd_;
  // Every column a stage reads is written before (Stage), so no zeroing.
  z_.resize(kStateSize, width_);
  k_.resize(kStateSize, width_);
  sum_.resize(kStateSize, width_);
}

AEROID_VECTOR_CLONES void Rk4Transition::Times(const StateMatrix& a, int width) {
  for (int r = 0; r < kStateSize; ++r) {
    double* __restrict o = k_.row(r).data();
    for (int c = 0; c < width; ++c) o[c] = 0.0;
    for (int j = 0; j < kStateSize; ++j) {
      const double arj = a(r, j);
      if (arj == 0.0) continue;
      const double* __restrict zj = z_.row(j).data();
      for (int c = 0; c < width; ++c) o[c] += arj * zj[c];
    }
  }
}

void Rk4Transition::Stage(int k, const StateMatrix& a, const Directions& d) {
  AEROID_CHECK(k >= 0 && k < 4);
  AEROID_CHECK(a.col(kStateNorth).isZero(0.0) && a.col(kStateEast).isZero(0.0));
  const int nl = num_live_;
  // K_k on the columns stage k reaches: [I_L, D_1 .. D_k].
  if (k == 0) {
    for (int l = 0; l < nl; ++l) k_.col(l) = a.col(live_[l]);  // A_1 I_L
  } else {
    Times(a, nl + k * nd_);
  }
  k_.block(0, nl + k * nd_, kStateSize, nd_) = d.leftCols(nd_);
  // In one pass per row: the weighted sum (the columns earlier stages
  // reached, then the new ones; after the last stage times dt / 6: X and
  // the P_k) and the next stage's argument I_L + step K_k.
  const int reached = k == 0 ? 0 : nl + k * nd_, width = nl + (k + 1) * nd_;
  const double w = (k == 0 || k == 3) ? 1.0 : 2.0;
  const double step = k < 2 ? 0.5 * dt_ : dt_, sixth = dt_ / 6.0;
  for (int r = 0; r < kStateSize; ++r) {
    const double* kr = k_.row(r).data();
    double* sr = sum_.row(r).data();
    double* zr = z_.row(r).data();
    for (int c = 0; c < reached; ++c) sr[c] += w * kr[c];
    for (int c = reached; c < width; ++c) sr[c] = w * kr[c];
    if (k == 3) {
      for (int c = 0; c < width; ++c) sr[c] *= sixth;
    } else {
      for (int c = 0; c < width; ++c) zr[c] = step * kr[c];
    }
  }
  if (k < 3)
    for (int l = 0; l < nl; ++l) z_(live_[l], l) += 1.0;
}

std::vector<Rk4Transition::ColumnRun> Rk4Transition::RunsOf(std::span<const int> slot) {
  std::vector<ColumnRun> runs;
  for (int c = 0; c < static_cast<int>(slot.size()); ++c) {
    if (slot[c] < 0) continue;
    if (!runs.empty() && runs.back().end == c && runs.back().slot == slot[c])
      ++runs.back().end;
    else
      runs.push_back({c, c + 1, slot[c]});
  }
  return runs;
}

AEROID_VECTOR_CLONES void Rk4Transition::Apply(const Sensitivities& s,
                                               std::span<const ColumnRun> runs,
                                               const std::array<const double*, 4>& g,
                                               Sensitivities* out) const {
  const int nc = static_cast<int>(s.cols()), nl = num_live_, nd = nd_;
  AEROID_CHECK(out != &s);
  out->resize(kStateSize, nc);
  const double *g0 = g[0], *g1 = g[1], *g2 = g[2], *g3 = g[3];
  for (int r = 0; r < kStateSize; ++r) {
    double* __restrict o = out->row(r).data();
    const double* __restrict sr = s.row(r).data();
    for (int c = 0; c < nc; ++c) o[c] = sr[c];
    const double* t = sum_.row(r).data();
    for (int l = 0; l < nl; ++l) {
      const double x = t[l];
      if (x == 0.0) continue;
      const double* __restrict sl = s.row(live_[l]).data();
      for (int c = 0; c < nc; ++c) o[c] += x * sl[c];
    }
    for (const ColumnRun& run : runs) {
      AEROID_CHECK(run.slot < nd && run.end <= nc);
      const double p0 = t[nl + run.slot], p1 = t[nl + nd + run.slot],
                   p2 = t[nl + 2 * nd + run.slot], p3 = t[nl + 3 * nd + run.slot];
      for (int c = run.first; c < run.end; ++c)
        o[c] += p0 * g0[c] + p1 * g1[c] + p2 * g2[c] + p3 * g3[c];
    }
  }
}

}  // namespace aeroid
