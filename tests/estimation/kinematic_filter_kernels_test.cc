// The kinematic filter's covariance kernels on Jets (extended_kalman_filter.h)
// against the forms they replaced, kept here as the reference: the
// propagation with dense sums over the active columns of Ad and every input,
// and the scalar update that mirrors P after each update. The new forms skip
// only constant-zero terms and defer the mirror, so they must agree bitwise
// (value and every derivative lane), on the sparsity the kinematics give.
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "estimation/extended_kalman_filter.h"

namespace aeroid {
namespace {

using Jet = ceres::Jet<double, 8>;
constexpr int N = kKinAllStates;
using MatJ = Eigen::Matrix<Jet, N, N>;

Jet RandomJet(std::mt19937_64* rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Jet j(scale * u(*rng));
  for (int i = 0; i < 8; ++i) j.v[i] = scale * u(*rng);
  return j;
}

bool Same(const Jet& x, const Jet& y) {
  return std::memcmp(&x.a, &y.a, sizeof(double)) == 0 &&
         std::memcmp(x.v.data(), y.v.data(), 8 * sizeof(double)) == 0;
}

// A symmetric positive definite P on the first ns states, Jet lanes random.
MatJ RandomCovariance(std::mt19937_64* rng, int ns) {
  MatJ p = MatJ::Zero();
  for (int r = 0; r < ns; ++r)
    for (int q = 0; q <= r; ++q) {
      p(r, q) = RandomJet(rng, r == q ? 0.3 : 0.05);
      if (r == q) p(r, q).a += 2.0;
      p(q, r) = p(r, q);
    }
  return p;
}

// The propagation as it was before the zero-skipping sums (dense sums over
// the active columns and every input with noise).
void ReferencePropagation(const Eigen::Matrix<Jet, 7, 7>& ad, const Eigen::Matrix<Jet, 7, 6>& gm,
                          const std::array<double, kKinInputs>& sigma, const Jet& dt, MatJ* p_inout,
                          int ns) {
  std::array<int, 7> act;
  int na = 0;
  for (int q = 0; q < 7; ++q) {
    bool zero = true;
    for (int r = 0; r < 7 && zero; ++r) zero = IsConstantZero(ad(r, q));
    if (!zero) act[na++] = q;
  }
  Eigen::Matrix<Jet, 7, 7> b = ad;
  for (int jj = 0; jj < na; ++jj) {
    const int j = act[jj];
    for (int r = 0; r < 7; ++r) {
      Jet sum(0.0);
      for (int kk = 0; kk < na; ++kk) sum += ad(r, act[kk]) * ad(act[kk], j);
      b(r, j) += Jet(0.5) * sum;
    }
  }
  MatJ& p = *p_inout;
  Eigen::Matrix<Jet, 7, N> bp;
  for (int r = 0; r < 7; ++r)
    for (int q = 0; q < ns; ++q) {
      Jet sum(0.0);
      for (int kk = 0; kk < na; ++kk) sum += b(r, act[kk]) * p(act[kk], q);
      bp(r, q) = sum;
    }
  Eigen::Matrix<Jet, 7, 7> out;
  for (int r = 0; r < 7; ++r)
    for (int q = 0; q <= r; ++q) {
      Jet sum = p(r, q) + bp(r, q) + bp(q, r);
      for (int kk = 0; kk < na; ++kk) sum += bp(r, act[kk]) * b(q, act[kk]);
      Jet noise(0.0);
      for (int a = 0; a < kKinInputs; ++a)
        if (sigma[a] > 0.0) noise += gm(r, a) * gm(q, a) * (sigma[a] * sigma[a]);
      out(r, q) = sum + dt * dt * noise;
    }
  for (int r = 0; r < 7; ++r)
    for (int q = 0; q <= r; ++q) p(r, q) = p(q, r) = out(r, q);
  for (int r = 0; r < 7; ++r)
    for (int q = 7; q < ns; ++q) {
      p(r, q) += bp(r, q);
      p(q, r) = p(r, q);
    }
}

// Ad = A dt and G with the kinematics' zeros: KinematicDerivative at a random
// state and input, its entries given random derivative lanes; with
// zero_rates, p and r exactly zero (more of Ad's entries zero in value).
void RandomKinematics(std::mt19937_64* rng, const Jet& dt, bool zero_rates,
                      Eigen::Matrix<Jet, 7, 7>* ad, Eigen::Matrix<Jet, 7, 6>* gm) {
  KinState<Jet> x;
  for (int s = 0; s < kKinStates; ++s) x[s] = RandomJet(rng, s < 3 ? 50.0 : 0.5);
  x[0].a += 120.0;
  KinInputs<Jet> u;
  for (int a = 0; a < 3; ++a) u.force_cg[a] = RandomJet(rng, 3.0), u.omega[a] = RandomJet(rng, 0.2);
  if (zero_rates) u.omega[0] = Jet(0.0), u.omega[2] = Jet(0.0);
  Eigen::Matrix<Jet, 7, 7> a;
  KinematicDerivative(x, u, &a, gm);
  *ad = (a * dt).eval();
}

TEST(KinematicFilterKernels, SparsePropagationIsBitwiseTheDenseSumsOnJets) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const Jet dt(0.05);
    Eigen::Matrix<Jet, 7, 7> ad;
    Eigen::Matrix<Jet, 7, 6> gm;
    RandomKinematics(&rng, dt, false, &ad, &gm);
    std::array<double, kKinInputs> sigma = {0.02, 0.03, 0.0, 0.001, 0.002, 0.0015};
    const int ns = trial % 2 ? kKinFilterStates : kKinStates;
    const MatJ p0 = RandomCovariance(&rng, ns);
    MatJ p = p0, p_ref = p0;
    internal::PropagateCovariance<Jet, N>(ad, gm, sigma, dt, &p, ns);
    ReferencePropagation(ad, gm, sigma, dt, &p_ref, ns);
    for (int r = 0; r < N; ++r)
      for (int q = 0; q < N; ++q) ASSERT_TRUE(Same(p(r, q), p_ref(r, q))) << trial << " " << r << q;
  }
}

TEST(KinematicFilterKernels, PropagationOnDoublesIsBitwiseTheJetsValues) {
  // The double instantiation sums densely (zeros included), the Jet one
  // skips constant zeros: the value parts must agree to the bit, with the
  // kinematics' zeros, a state where some rates are exactly zero, and an
  // input without noise.
  std::mt19937_64 rng(11);
  using MatD = Eigen::Matrix<double, N, N>;
  for (int trial = 0; trial < 40; ++trial) {
    const Jet dt(0.05);
    Eigen::Matrix<Jet, 7, 7> ad;
    Eigen::Matrix<Jet, 7, 6> gm;
    RandomKinematics(&rng, dt, trial % 4 == 1, &ad, &gm);
    std::array<double, kKinInputs> sigma = {0.02, 0.03, 0.0, 0.001, 0.002, 0.0015};
    const int ns = trial % 3 == 0 ? kKinStates : (trial % 3 == 1 ? kKinFilterStates : N);
    MatJ p = RandomCovariance(&rng, ns);
    Eigen::Matrix<double, 7, 7> ad_d;
    Eigen::Matrix<double, 7, 6> gm_d;
    MatD p_d;
    for (int r = 0; r < 7; ++r) {
      for (int q = 0; q < 7; ++q) ad_d(r, q) = ad(r, q).a;
      for (int q = 0; q < 6; ++q) gm_d(r, q) = gm(r, q).a;
    }
    for (int r = 0; r < N; ++r)
      for (int q = 0; q < N; ++q) p_d(r, q) = p(r, q).a;
    internal::PropagateCovariance<Jet, N>(ad, gm, sigma, dt, &p, ns);
    internal::PropagateCovariance<double, N>(ad_d, gm_d, sigma, dt.a, &p_d, ns);
    for (int r = 0; r < N; ++r)
      for (int q = 0; q < N; ++q)
        ASSERT_EQ(std::memcmp(&p_d(r, q), &p(r, q).a, sizeof(double)), 0)
            << "trial " << trial << " P(" << r << ", " << q << ") " << p_d(r, q) << " vs "
            << p(r, q).a;
  }
}

TEST(KinematicFilterKernels, UpdatesOnTheLowerHalfAreBitwiseTheMirroredUpdates) {
  // Three sequential scalar updates (an air-data row of six states, a gust
  // row, an attitude row) on P's lower half and one mirror, against the old
  // update that mirrored P after each.
  std::mt19937_64 rng(9);
  const int ns = kKinFilterStates;
  const MatJ p0 = RandomCovariance(&rng, ns);
  Eigen::Matrix<Jet, N, 1> x0 = Eigen::Matrix<Jet, N, 1>::Zero();
  for (int s = 0; s < ns; ++s) x0[s] = RandomJet(&rng);
  const std::vector<std::vector<int>> rows = {{0, 1, 2, 7, 8, 9}, {1, 8}, {4}};
  MatJ p = p0, p_ref = p0;
  Eigen::Matrix<Jet, N, 1> x = x0, x_ref = x0;
  for (const std::vector<int>& states : rows) {
    std::array<int, kKinAllStates> nz{};
    std::vector<Jet> row;
    for (size_t a = 0; a < states.size(); ++a) nz[a] = states[a], row.push_back(RandomJet(&rng));
    const int nnz = static_cast<int>(states.size());
    const Jet e = RandomJet(&rng), r2(0.01);
    const Jet s = internal::ScalarUpdate(
        nz, nnz, [&](int a) -> const Jet& { return row[a]; }, e, r2, ns, &x, &p);
    // Reference: the previous ScalarUpdate, on the full symmetric P.
    Eigen::Matrix<Jet, N, 1> pc = Eigen::Matrix<Jet, N, 1>::Zero();
    for (int a = 0; a < nnz; ++a)
      for (int r = 0; r < ns; ++r) pc[r] += p_ref(r, nz[a]) * row[a];
    Jet s_ref = r2;
    for (int a = 0; a < nnz; ++a) s_ref += row[a] * pc[nz[a]];
    const Jet s_inv = Jet(1.0) / s_ref;
    for (int r = 0; r < ns; ++r) {
      const Jet k = pc[r] * s_inv;
      x_ref[r] += k * e;
      for (int q = 0; q <= r; ++q) {
        p_ref(r, q) -= k * pc[q];
        p_ref(q, r) = p_ref(r, q);
      }
    }
    EXPECT_TRUE(Same(s, s_ref));
  }
  internal::MirrorLower(ns, &p);
  for (int r = 0; r < N; ++r) {
    EXPECT_TRUE(Same(x[r], x_ref[r])) << r;
    for (int q = 0; q < N; ++q) ASSERT_TRUE(Same(p(r, q), p_ref(r, q))) << r << " " << q;
  }
}

}  // namespace
}  // namespace aeroid
