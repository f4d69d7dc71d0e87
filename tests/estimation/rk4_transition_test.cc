// The RK4 sensitivity transition (estimation/rk4_transition.h) against the
// four stages written out on the whole sensitivity matrix, with the
// parameter terms B_k = D_k E_k formed densely: the same step to rounding.
#include "estimation/rk4_transition.h"

#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace aeroid {
namespace {

using Dense = Eigen::MatrixXd;

struct Step {
  double dt = 0.05;
  int nc = 23, nd = 4;
  std::array<Rk4Transition::StateMatrix, 4> a;
  std::array<Rk4Transition::Directions, 4> d;
  std::array<std::vector<double>, 4> g;  // per column
  std::vector<int> slot;                 // per column, -1 = no direction
  Sensitivities s;

  explicit Step(unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    for (int k = 0; k < 4; ++k) {
      for (int r = 0; r < kStateSize; ++r)
        for (int c = 0; c < kStateSize; ++c) a[k](r, c) = (n(rng) > 0.8) ? 0.0 : n(rng);
      a[k].col(kStateNorth).setZero();  // nothing depends on north and east
      a[k].col(kStateEast).setZero();
      for (int r = 0; r < kStateSize; ++r)
        for (int c = 0; c < Rk4Transition::kMaxDirections; ++c) d[k](r, c) = n(rng);
      g[k].resize(nc);
      for (double& v : g[k]) v = n(rng);
    }
    // Runs of directions as an increment's coefficients lay them out, a
    // column without one (a bias) between them, and one at the end.
    slot = {0, 0, 0, 0, 0, -1, 1, 1, 1, 2, 2, 2, 2, 2, 2, 0, 0, 3, -1, -1, 1, 1, 2};
    s.setZero(kStateSize, nc);
    for (int r = 0; r < kStateSize; ++r) {
      if (r == kStateV || r == kStatePhi) continue;  // rows that are zero (lateral)
      for (int c = 0; c < nc; ++c) s(r, c) = n(rng);
    }
  }

  // B_k = D_k E_k, densely.
  Dense B(int k) const {
    Dense b = Dense::Zero(kStateSize, nc);
    for (int c = 0; c < nc; ++c)
      if (slot[c] >= 0) b.col(c) = g[k][c] * d[k].col(slot[c]);
    return b;
  }

  // The four stages on S itself.
  Dense Reference() const {
    const double h = 0.5 * dt;
    const Dense s0 = s;
    const Dense k1 = a[0] * s0 + B(0);
    const Dense k2 = a[1] * (s0 + h * k1) + B(1);
    const Dense k3 = a[2] * (s0 + h * k2) + B(2);
    const Dense k4 = a[3] * (s0 + dt * k3) + B(3);
    return s0 + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }

  Dense ByTransition(Rk4Transition* t) const {
    t->Begin(s, nd, dt);
    for (int k = 0; k < 4; ++k) t->Stage(k, a[k], d[k]);
    Sensitivities out;
    const std::vector<Rk4Transition::ColumnRun> runs = Rk4Transition::RunsOf(slot);
    t->Apply(s, runs, {g[0].data(), g[1].data(), g[2].data(), g[3].data()}, &out);
    return out;
  }
};

TEST(Rk4Transition, IsTheFourStagesOnTheWholeSensitivityMatrix) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Step step(seed);
    Rk4Transition t;
    const Dense got = step.ByTransition(&t);
    const Dense want = step.Reference();
    EXPECT_EQ(t.num_live(), Rk4Transition::kMaxLive - 2);  // v and phi are zero rows
    EXPECT_LT((got - want).cwiseAbs().maxCoeff(), 1e-13 * want.cwiseAbs().maxCoeff()) << seed;
    EXPECT_GT((got - step.s).cwiseAbs().maxCoeff(), 0.01);  // the step moves S
  }
}

TEST(Rk4Transition, CarriesNorthAndEastRowsAndColumnsWithoutDirections) {
  Step step(4);
  step.s.row(kStateNorth).setConstant(3.0);
  step.s.row(kStateEast).setConstant(-2.0);
  Rk4Transition t;
  const Dense got = step.ByTransition(&t);
  const Dense want = step.Reference();
  EXPECT_LT((got - want).cwiseAbs().maxCoeff(), 1e-13 * want.cwiseAbs().maxCoeff());
  EXPECT_GT((got.row(kStateNorth) - step.s.row(kStateNorth)).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(Rk4Transition, GroupsContiguousColumnsOfOneDirectionIntoRuns) {
  const std::vector<int> slot = {0, 0, -1, 1, 1, 1, 0, -1};
  const std::vector<Rk4Transition::ColumnRun> runs = Rk4Transition::RunsOf(slot);
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].first, 0);
  EXPECT_EQ(runs[0].end, 2);
  EXPECT_EQ(runs[0].slot, 0);
  EXPECT_EQ(runs[1].first, 3);
  EXPECT_EQ(runs[1].end, 6);
  EXPECT_EQ(runs[1].slot, 1);
  EXPECT_EQ(runs[2].first, 6);
  EXPECT_EQ(runs[2].end, 7);
  EXPECT_EQ(runs[2].slot, 0);
}

TEST(Rk4TransitionDeathTest, AbortsWhenSomethingDependsOnNorth) {
  Step step(5);
  step.a[2](0, kStateNorth) = 1.0;
  Rk4Transition t;
  EXPECT_DEATH(step.ByTransition(&t), "");
}

}  // namespace
}  // namespace aeroid
