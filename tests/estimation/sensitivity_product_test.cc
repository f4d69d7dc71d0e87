// The simple filter's Jacobian-times-sensitivities kernel
// (estimation/sensitivity_product.h) against the plain scalar loop it stands
// for, bit for bit: every width from 1 to 20 columns (the fixed-width vector
// kernels up to 16, the general one beyond), zero rows of s (a longitudinal
// case's lateral states), zero, negative-zero and subnormal entries.
#include "estimation/sensitivity_product.h"

#include <cstring>
#include <random>

#include <gtest/gtest.h>

namespace aeroid {
namespace {

// out(r, :) = sum over k ascending, m(r, k) != 0 and row k of s not zero, of
// m(r, k) * s(k, :), from +0.
template <typename M>
Sensitivities Reference(const M& m, const Sensitivities& s) {
  Sensitivities out = Sensitivities::Zero(kStateSize, s.cols());
  for (int r = 0; r < m.rows(); ++r)
    for (int k = 0; k < kStateSize; ++k) {
      if (m(r, k) == 0.0 || (s.row(k).array() == 0.0).all()) continue;
      for (int c = 0; c < s.cols(); ++c) out(r, c) += m(r, k) * s(k, c);
    }
  return out;
}

bool SameBits(const Sensitivities& a, const Sensitivities& b, int rows) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * rows * a.cols()) == 0;
}

double Entry(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_int_distribution<int> kind(0, 9);
  switch (kind(rng)) {
    case 0:
    case 1:
    case 2:
      return 0.0;
    case 3:
      return -0.0;
    case 4:
      return n(rng) * 1e-310;  // subnormal
    default:
      return n(rng);
  }
}

TEST(SensitivityProduct, IsThePlainSumOverTheNonZerosBitForBitAtEveryWidth) {
  std::mt19937 rng(12);
  for (int nc = 1; nc <= 20; ++nc) {
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::Matrix<double, kStateSize, kStateSize> a;
      Eigen::Matrix<double, 10, kStateSize> h;
      for (int r = 0; r < kStateSize; ++r)
        for (int c = 0; c < kStateSize; ++c) a(r, c) = Entry(rng);
      for (int r = 0; r < 10; ++r)
        for (int c = 0; c < kStateSize; ++c) h(r, c) = Entry(rng);
      Sensitivities s(kStateSize, nc);
      for (int k = 0; k < kStateSize; ++k) {
        const bool dead = rng() % 3 == 0;
        for (int c = 0; c < nc; ++c) s(k, c) = dead ? (rng() % 2 ? 0.0 : -0.0) : Entry(rng);
      }
      Sensitivities out(kStateSize, nc);
      out.setConstant(7.0);
      internal::SparseTimes(a, s, &out);
      EXPECT_TRUE(SameBits(out, Reference(a, s), kStateSize)) << nc << " columns";
      Eigen::Matrix<double, 10, Eigen::Dynamic, Eigen::RowMajor> out_h(10, nc);
      internal::SparseTimes(h, s, &out_h);
      Sensitivities ref_h = Reference(h, s);
      EXPECT_EQ(std::memcmp(out_h.data(), ref_h.data(), sizeof(double) * 10 * nc), 0)
          << nc << " columns";
      // A block of rows (the rates of p, q, r).
      auto rows = out.middleRows<3>(kStateP);
      internal::SparseTimes(a.middleRows<3>(kStateP), s, &rows);
      Sensitivities ref_rows = Reference(a.middleRows<3>(kStateP).eval(), s);
      EXPECT_EQ(std::memcmp(out.row(kStateP).data(), ref_rows.data(), sizeof(double) * 3 * nc), 0)
          << nc << " columns";
    }
  }
}

TEST(SensitivityProduct, LeavesAnInfiniteEntryOfTheJacobianOnAZeroRowOut) {
  Eigen::Matrix<double, kStateSize, kStateSize> a =
      Eigen::Matrix<double, kStateSize, kStateSize>::Zero();
  a(0, 0) = 2.0;
  a(0, 1) = std::numeric_limits<double>::infinity();  // on s's zero row 1
  Sensitivities s = Sensitivities::Zero(kStateSize, 11);
  s.row(0).setConstant(3.0);
  Sensitivities out(kStateSize, 11);
  internal::SparseTimes(a, s, &out);
  EXPECT_TRUE((out.row(0).array() == 6.0).all());
  EXPECT_TRUE((out.bottomRows(kStateSize - 1).array() == 0.0).all());
}

}  // namespace
}  // namespace aeroid
