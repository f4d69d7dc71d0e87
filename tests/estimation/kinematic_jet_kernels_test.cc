// The fused Jet multiply-accumulates of the kinematic filter
// (estimation/jet_kernels.h) against the ceres::Jet operators they replace:
// bitwise equal on random Jets, value and every lane, including signed zeros.
#include "estimation/jet_kernels.h"

#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

namespace aeroid {
namespace {

using Jet = ceres::Jet<double, 8>;

Jet RandomJet(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::uniform_int_distribution<int> pick(0, 9);
  Jet j(u(*rng));
  for (int i = 0; i < 8; ++i) {
    const int kind = pick(*rng);  // some exact and negative zeros among the lanes
    j.v[i] = kind == 0 ? 0.0 : kind == 1 ? -0.0 : u(*rng) * std::pow(10.0, pick(*rng) - 5);
  }
  return j;
}

bool BitwiseEqual(const Jet& x, const Jet& y) {
  if (std::memcmp(&x.a, &y.a, sizeof(double)) != 0) return false;
  for (int i = 0; i < 8; ++i)
    if (std::memcmp(&x.v[i], &y.v[i], sizeof(double)) != 0) return false;
  return true;
}

TEST(KinematicJetKernels, GiveBitwiseTheJetOperatorsResults) {
  std::mt19937_64 rng(17);
  for (int trial = 0; trial < 2000; ++trial) {
    const Jet s0 = RandomJet(&rng), f = RandomJet(&rng), g = RandomJet(&rng);
    const double c = std::uniform_real_distribution<double>(-2.0, 2.0)(rng);
    Jet add = s0, add_ref = s0;
    internal::AddProduct(&add, f, g);
    add_ref += f * g;
    EXPECT_TRUE(BitwiseEqual(add, add_ref)) << trial;
    Jet sub = s0, sub_ref = s0;
    internal::SubProduct(&sub, f, g);
    sub_ref -= f * g;
    EXPECT_TRUE(BitwiseEqual(sub, sub_ref)) << trial;
    Jet scaled = s0, scaled_ref = s0;
    internal::AddScaledProduct(&scaled, f, g, c);
    scaled_ref += f * g * c;
    EXPECT_TRUE(BitwiseEqual(scaled, scaled_ref)) << trial;
  }
}

TEST(KinematicJetKernels, AgreeWithPlainArithmeticOnDoubles) {
  double s = 1.5;
  internal::AddProduct(&s, 2.0, -0.25);
  EXPECT_EQ(s, 1.0);
  internal::SubProduct(&s, 3.0, 0.5);
  EXPECT_EQ(s, -0.5);
  internal::AddScaledProduct(&s, 2.0, 0.5, 4.0);
  EXPECT_EQ(s, 3.5);
}

}  // namespace
}  // namespace aeroid
