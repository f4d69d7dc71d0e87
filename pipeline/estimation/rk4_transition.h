// One RK4 step of the simple filter's sensitivities as a transition (internal
// to simple_filter.cc). The step of S = dx/dtheta (12 x nc),
//   K1 = A1 S + B1,   K2 = A2 (S + h K1) + B2,   K3 = A3 (S + h K2) + B3,
//   K4 = A4 (S + dt K3) + B4,   S' = S + dt/6 (K1 + 2 K2 + 2 K3 + K4),  h = dt/2,
// is linear in S and in the B_k, and B_k = D_k E_k: the nd directions of
// stage k (d xdot / d C of each coefficient the free parameters belong to,
// and of K_e) times each column's weight there (the parameter gradient g_k
// of its coefficient, 1 for K_e, none for biases and initial states). So
//   S' = S + X S_L + sum_k P_k E_k,
// X (12 x |L|) the columns of Phi - I on the rows L of S that are not zero,
// P_k (12 x nd). The four stages are run on the |L| + 4 nd columns
// [I_L, D_1, .., D_4] instead of the nc columns of S, four times; for 90
// parameters, at most 34 columns instead of 90. Mathematically the same
// step; the sums are grouped differently, so the bits can differ.
//
//   Rk4Transition t;
//   t.Begin(s, nd, dt);                  // the live rows of s
//   for (int k = 0; k < 4; ++k) t.Stage(k, a[k], d[k]);
//   t.Apply(s, Rk4Transition::RunsOf(slot), {g0, g1, g2, g3}, &s_next);
#pragma once

#include <array>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "model/rigid_body_state.h"

namespace aeroid {

// Sensitivities d x / d theta, row-major (the filter's layout).
using Sensitivities = Eigen::Matrix<double, kStateSize, Eigen::Dynamic, Eigen::RowMajor>;

class Rk4Transition {
 public:
  // Every state but north and east: nothing depends on those two (flat
  // earth; the atmosphere reads the altitude only), so their columns of
  // each A_k are zero and their columns of Phi those of I.
  static constexpr int kMaxLive = kStateSize - 2;
  static constexpr int kMaxDirections = 7;  // six coefficients and K_e
  using StateMatrix = Eigen::Matrix<double, kStateSize, kStateSize>;
  using Directions = Eigen::Matrix<double, kStateSize, kMaxDirections>;

  // Starts a step from the sensitivities `s` (their non-zero rows) with nd
  // directions per stage, step dt (s).
  void Begin(const Sensitivities& s, int num_directions, double dt);
  // Stage k = 0..3 in order: A_k = d xdot / d x at its point, and its
  // directions, the first nd columns of d (rows of xdot). Aborts if a column
  // of north or east is not zero.
  void Stage(int k, const StateMatrix& a, const Directions& d);
  // Columns [first, end) whose direction is `slot` (the increment's
  // parameters of one coefficient are contiguous, so a few runs cover them).
  struct ColumnRun {
    int first, end, slot;
  };
  // The runs of the columns with a direction, slot[c] (-1: none) per column.
  static std::vector<ColumnRun> RunsOf(std::span<const int> slot);
  // After the four stages: out = S' for s (the sensitivities Begin saw),
  // the columns of each run weighted by g[k][c] at stage k. `out` must not
  // be `s`.
  void Apply(const Sensitivities& s, std::span<const ColumnRun> runs,
             const std::array<const double*, 4>& g, Sensitivities* out) const;

  int num_live() const { return num_live_; }

 private:
  static constexpr int kMaxWidth = kMaxLive + 4 * kMaxDirections;
  using Work =
      Eigen::Matrix<double, kStateSize, Eigen::Dynamic, Eigen::RowMajor, kStateSize, kMaxWidth>;
  // k_ = a z_ over the first `width` columns, skipping a's zeros.
  void Times(const StateMatrix& a, int width);

  std::array<int, kMaxLive> live_{};
  int num_live_ = 0, nd_ = 0, width_ = 0;
  double dt_ = 0.0;
  Work z_, k_, sum_;  // the stage's argument, its derivative, the weighted sum
};

}  // namespace aeroid
