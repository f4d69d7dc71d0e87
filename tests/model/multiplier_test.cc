// Term multipliers: parsing (names, powers, numbers, reference constants,
// errors naming where), values and derivatives against central differences;
// the variable table against the canonical channels; the derived
// dimensionless rates and their chain rule.
#include "model/multiplier.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/channels.h"
#include "core/error.h"
#include "core/numeric_diff.h"

namespace aeroid {
namespace {
using V = IncrementVariable;

IncrementVariables SomeVariables() {
  IncrementVariables v;
  for (int i = 0; i < kIncrementVariableCount; ++i) v.value[i] = 0.3 + 0.07 * i;
  return v;
}

TEST(Multiplier, ParsesProductsPowersNumbersAndReferenceConstants) {
  ReferenceGeometry g;
  g.chord = 1.215;
  g.reference_speed = 104.67;
  const IncrementVariables v = SomeVariables();
  EXPECT_NEAR(Multiplier::Parse("beta^2", g, "t").Evaluate(v), v[V::kBeta] * v[V::kBeta], 1e-15);
  EXPECT_NEAR(Multiplier::Parse(" qbar * delta_a ", g, "t").Evaluate(v),
              v[V::kQbar] * v[V::kDeltaA], 1e-15);
  EXPECT_NEAR(Multiplier::Parse("q*cbar/V0", g, "t").Evaluate(v), v[V::kQ] * 1.215 / 104.67, 1e-15);
  EXPECT_NEAR(Multiplier::Parse("qbar/1e4", g, "t").Evaluate(v), v[V::kQbar] * 1e-4, 1e-18);
  EXPECT_NEAR(Multiplier::Parse("alpha/airspeed^2", g, "t").Evaluate(v),
              v[V::kAlpha] / (v[V::kAirspeed] * v[V::kAirspeed]), 1e-14);
  EXPECT_TRUE(Multiplier::Parse("", g, "t").is_one());
  EXPECT_EQ(Multiplier::Parse("delta_s", g, "t").factor(0).variable, V::kDeltaE);
}

TEST(Multiplier, MergesRepeatedVariablesAndDropsCancellingOnes) {
  const Multiplier m = Multiplier::Parse("beta*beta*alpha/alpha", {}, "t");
  ASSERT_EQ(m.factor_count(), 1);
  EXPECT_EQ(m.factor(0).variable, V::kBeta);
  EXPECT_EQ(m.factor(0).power, 2);
}

TEST(Multiplier, RejectsUnknownNamesBadPowersAndMissingConstantsNamingWhere) {
  const ReferenceGeometry none;
  for (const char* text : {"bta", "beta^0", "beta^x", "qbar**2", "q*cbar", "beta/0", "*beta"}) {
    try {
      Multiplier::Parse(text, none, "model.toml:12");
      ADD_FAILURE() << "accepted " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), "model.toml:12") << text;
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  }
}

TEST(Multiplier, DerivativesMatchCentralDifferences) {
  ReferenceGeometry g;
  g.span = 19.5;
  for (const char* text :
       {"beta^2", "qbar*delta_a/1e4", "alpha^3*b*mach^-2", "gear*beta", "alpha", "q*b/2"}) {
    const Multiplier m = Multiplier::Parse(text, g, "t");
    const IncrementVariables v0 = SomeVariables();
    std::array<double, Multiplier::kMaxFactors> d;
    m.Evaluate(v0, &d);
    auto f = [&](const Eigen::VectorXd& x) {
      IncrementVariables v;
      for (int i = 0; i < kIncrementVariableCount; ++i) v.value[i] = x[i];
      return Eigen::VectorXd::Constant(1, m.Evaluate(v));
    };
    const Eigen::MatrixXd numeric = CentralDifferenceJacobian(
        f, Eigen::Map<const Eigen::VectorXd>(v0.value.data(), kIncrementVariableCount));
    Eigen::MatrixXd exact = Eigen::MatrixXd::Zero(1, kIncrementVariableCount);
    for (int i = 0; i < m.factor_count(); ++i)
      exact(0, static_cast<int>(m.factor(i).variable)) = d[i];
    EXPECT_LT(MaxRelativeError(exact, numeric), 1e-8) << text;
  }
}

// Evaluate answers a constant and a single first-power variable inline:
// the bits of the general product (here "alpha*q" at q = cbar / V0, whose
// value is (1 alpha) q and derivative 1 * 1 * 1 q).
TEST(Multiplier, SingleFirstPowerFormHasTheBitsOfTheGeneralProduct) {
  ReferenceGeometry g;
  g.chord = 1.215;
  g.reference_speed = 104.67;
  const Multiplier one = Multiplier::Parse("alpha*cbar/V0", g, "t");
  const Multiplier product = Multiplier::Parse("alpha*q", g, "t");
  ASSERT_EQ(one.factor_count(), 1);
  ASSERT_EQ(product.factor_count(), 2);
  ASSERT_EQ(product.factor(0).variable, V::kAlpha);
  IncrementVariables v = SomeVariables();
  v[V::kQ] = one.scale();
  std::array<double, Multiplier::kMaxFactors> d_one, d_product;
  for (double alpha : {0.111685, -0.3, 0.0, 1e-300}) {
    v[V::kAlpha] = alpha;
    EXPECT_EQ(one.Evaluate(v, &d_one), product.Evaluate(v, &d_product)) << alpha;
    EXPECT_EQ(one.Evaluate(v), product.Evaluate(v)) << alpha;
    EXPECT_EQ(d_one[0], d_product[0]) << alpha;  // d / d alpha
  }
  const Multiplier constant = Multiplier::Parse("cbar/V0", g, "t");
  EXPECT_EQ(constant.factor_count(), 0);
  EXPECT_EQ(constant.Evaluate(v, &d_one), constant.scale());
}

TEST(Multiplier, DerivativeIsRightAtAZeroVariable) {
  const Multiplier m = Multiplier::Parse("beta*qbar", {}, "t");
  IncrementVariables v;
  v[V::kQbar] = 2.0e4;
  std::array<double, Multiplier::kMaxFactors> d;
  EXPECT_EQ(m.Evaluate(v, &d), 0.0);
  EXPECT_EQ(d[0], 2.0e4);  // d/dbeta (beta before qbar in index order)
}

TEST(IncrementVariables, UseTheCanonicalChannelNamesAndUnits) {
  int primary = 0;
  for (const auto& info : IncrementVariableTable()) {
    EXPECT_EQ(&VariableInfo(info.id), &info);
    EXPECT_EQ(FindIncrementVariable(info.name), info.id);
    if (info.derived) continue;
    ++primary;
    auto channel = FindChannel(info.name);
    ASSERT_TRUE(channel.has_value()) << info.name;
    EXPECT_EQ(channel->unit, info.unit) << info.name;
  }
  EXPECT_EQ(primary, kIncrementVariableCount - 6);
  EXPECT_FALSE(FindIncrementVariable("alpha_deg").has_value());
}

TEST(IncrementVariables, StabilityAxisRatesAreThePapersPrimedRatesAndChainToPRAlphaAndV) {
  ReferenceGeometry g{52.5, 19.5, 2.99, 150.0};
  IncrementVariables v0;
  v0[V::kAirspeed] = 120.0;
  v0[V::kAlpha] = 0.5;  // 28.6 deg: body and stability rates differ a lot here
  v0[V::kP] = 0.4, v0[V::kR] = -0.15;
  FillDerivedVariables(g, &v0);
  // Stability axes: x along the projection of the airspeed on the symmetry
  // plane, so p_s = p cos(a) + r sin(a) and r_s = r cos(a) - p sin(a).
  const double k = 19.5 / 240.0;
  EXPECT_NEAR(v0[V::kPStabHat], (0.4 * std::cos(0.5) - 0.15 * std::sin(0.5)) * k, 1e-15);
  EXPECT_NEAR(v0[V::kRStabHat], (-0.15 * std::cos(0.5) - 0.4 * std::sin(0.5)) * k, 1e-15);
  auto h = [&](const IncrementVariables& v) {
    return Eigen::Vector2d(2 * v[V::kPStabHat] + v[V::kRStabHat] * v[V::kRStabHat],
                           v[V::kRStabHat] - 0.5 * v[V::kPStabHat]);
  };
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(2, kIncrementVariableCount);
  jac(0, int(V::kPStabHat)) = 2, jac(0, int(V::kRStabHat)) = 2 * v0[V::kRStabHat];
  jac(1, int(V::kRStabHat)) = 1, jac(1, int(V::kPStabHat)) = -0.5;
  ChainDerivedVariables(g, v0, jac);
  auto f = [&](const Eigen::VectorXd& x) {
    IncrementVariables v;
    for (int i = 0; i < kIncrementVariableCount; ++i) v.value[i] = x[i];
    FillDerivedVariables(g, &v);
    return Eigen::VectorXd(h(v));
  };
  const Eigen::MatrixXd numeric = CentralDifferenceJacobian(
      f, Eigen::Map<const Eigen::VectorXd>(v0.value.data(), kIncrementVariableCount));
  EXPECT_LT(MaxRelativeError(jac, numeric), 1e-8);
  EXPECT_NE(jac(0, int(V::kAlpha)), 0.0);
  EXPECT_NE(jac(1, int(V::kAirspeed)), 0.0);
}

TEST(IncrementVariables, DerivedRatesAreDimensionlessAndChainToThePrimaryOnes) {
  ReferenceGeometry g{52.5, 19.5, 2.99, 150.0};
  IncrementVariables v0;
  v0[V::kAirspeed] = 180.0;
  v0[V::kP] = 0.4, v0[V::kQ] = -0.1, v0[V::kR] = 0.05;
  FillDerivedVariables(g, &v0);
  EXPECT_NEAR(v0[V::kPHat], 0.4 * 19.5 / 360.0, 1e-15);
  EXPECT_NEAR(v0[V::kQHat], -0.1 * 2.99 / 360.0, 1e-15);
  EXPECT_NEAR(v0[V::kVRatio], 1.2, 1e-15);
  // A function of the derived variables: its Jacobian chained to p, q, r, V
  // must equal the numerical one of the composed function.
  auto h = [&](const IncrementVariables& v) {
    return Eigen::Vector2d(3 * v[V::kPHat] + v[V::kRHat] * v[V::kQHat],
                           v[V::kVRatio] * v[V::kQHat]);
  };
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(2, kIncrementVariableCount);
  jac(0, int(V::kPHat)) = 3, jac(0, int(V::kRHat)) = v0[V::kQHat],
         jac(0, int(V::kQHat)) = v0[V::kRHat];
  jac(1, int(V::kVRatio)) = v0[V::kQHat], jac(1, int(V::kQHat)) = v0[V::kVRatio];
  ChainDerivedVariables(g, v0, jac);
  auto f = [&](const Eigen::VectorXd& x) {
    IncrementVariables v;
    for (int i = 0; i < kIncrementVariableCount; ++i) v.value[i] = x[i];
    FillDerivedVariables(g, &v);
    return Eigen::VectorXd(h(v));
  };
  const Eigen::MatrixXd numeric = CentralDifferenceJacobian(
      f, Eigen::Map<const Eigen::VectorXd>(v0.value.data(), kIncrementVariableCount));
  EXPECT_LT(MaxRelativeError(jac, numeric), 1e-8);
  EXPECT_NE(jac(0, int(V::kAirspeed)), 0.0);
}

}  // namespace
}  // namespace aeroid
