// The shipped model structures of workflows/structures/: the F-14 Table 5
// form has the paper's parameter counts, the low-Mach form its extras and a
// continuous switch, the HFB-320 linear form reproduces the classic
// linear-derivative equations, and the general subsonic form loads.
#include <gtest/gtest.h>

#include <random>

#include "model/model_structure.h"
#include "support/test_support.h"

namespace aeroid {
namespace {
using C = Coefficient;
using V = IncrementVariable;

IncrementModel Preset(const std::string& name) {
  return LoadModelStructure(testing::SourcePath("workflows/structures/" + name));
}

TEST(F14Table5Preset, HasThePapersCandidateCountsInTheHighMachForm) {
  const IncrementModel m = Preset("f14_table5.toml");
  EXPECT_EQ(m.ParameterCount(C::kCL, Regime::kHigh), 85);  // "CL alone has 85 candidates"
  EXPECT_EQ(m.ParameterCount(C::kCD, Regime::kHigh), 86);
  EXPECT_EQ(m.ParameterCount(C::kClStab, Regime::kHigh), 32);
  EXPECT_EQ(m.ParameterCount(C::kCm, Regime::kHigh), 110);
  EXPECT_EQ(m.ParameterCount(C::kCnStab, Regime::kHigh), 31);
  EXPECT_EQ(m.ParameterCount(C::kCY, Regime::kHigh), 16);
  int high = 0, all = 0;
  for (int c = 0; c < kCoefficientCount; ++c) {
    high += m.ParameterCount(static_cast<C>(c), Regime::kHigh);
    all += m.ParameterCount(static_cast<C>(c), Regime::kAll);
  }
  EXPECT_EQ(high, 360);
  EXPECT_EQ(all, m.parameter_count());
  EXPECT_EQ(all - high, 33);  // low-Mach flap and gear extras
  EXPECT_EQ(m.FreeParameters().size(), static_cast<size_t>(m.parameter_count()));
}

TEST(F14Table5Preset, UsesSiKnotsOverTheFlightEnvelope) {
  const IncrementModel m = Preset("f14_table5.toml");
  const double deg = 3.14159265358979323846 / 180.0;
  const auto& cl = m.term(0);
  ASSERT_EQ(cl.inputs.size(), 2u);
  EXPECT_NEAR(cl.inputs[0].knots.front(), -4 * deg, 1e-15);
  EXPECT_NEAR(cl.inputs[0].knots.back(), 40 * deg, 1e-15);
  EXPECT_EQ(cl.inputs[1].knots.front(), 0.3);
  EXPECT_EQ(cl.inputs[1].knots.back(), 0.95);
  EXPECT_NEAR(m.reference().wing_area, 565 * 0.3048 * 0.3048, 1e-9);
  EXPECT_EQ(*m.spec().mach_switch, 0.3);
  EXPECT_TRUE(m.FindParameter("CL.alpha_mach[2,3]").has_value());
  EXPECT_TRUE(m.FindParameter("CD.beta_beta").has_value());
  EXPECT_TRUE(m.FindParameter("Cn_stab.dr_qbar").has_value());
}

TEST(F14Table5Preset, IsContinuousAcrossTheMachSwitchWithGearUpAndFlapsIn) {
  const IncrementModel m = Preset("f14_table5.toml");
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  std::vector<double> theta(m.parameter_count());
  for (double& t : theta) t = u(rng);
  IncrementEvaluation low = m.MakeEvaluation(), high = m.MakeEvaluation();
  for (double alpha : {-0.05, 0.1, 0.3, 0.6}) {
    IncrementVariables v;
    v[V::kAlpha] = alpha, v[V::kBeta] = 0.03, v[V::kQbar] = 6.5e3, v[V::kAirspeed] = 102;
    v[V::kQ] = 0.1, v[V::kP] = -0.2, v[V::kDeltaE] = -0.1, v[V::kDeltaA] = 0.05;
    v[V::kDeltaSweep] = 0.1, v[V::kDeltaSb] = 0.3;
    m.FillDerivedVariables(&v);
    v[V::kMach] = 0.3;
    m.Evaluate(v, theta, &low);
    v[V::kMach] = 0.3 + 1e-10;
    m.Evaluate(v, theta, &high);
    ASSERT_TRUE(low.low_regime && !high.low_regime);
    for (int c = 0; c < kCoefficientCount; ++c)
      EXPECT_NEAR(low.coefficient[c], high.coefficient[c], 1e-8) << alpha << " " << c;
  }
}

TEST(Hfb320LinearPreset, ExpressesTheClassicLinearDerivativeModel) {
  IncrementModel m = Preset("hfb320_linear.toml");
  EXPECT_EQ(m.parameter_count(), 11);
  EXPECT_FALSE(m.spec().mach_switch.has_value());
  // Values of the size the HFB-320 record gives; any values must reproduce
  // the closed-form equations of the data set's README.
  struct {
    const char* name;
    double value;
  } p[] = {{"CD.CD0", 0.12},     {"CD.CDV", -0.02},   {"CD.CDalpha", 0.35}, {"CL.CL0", -0.1},
           {"CL.CLV", 0.12},     {"CL.CLalpha", 4.6}, {"Cm.Cm0", 0.08},     {"Cm.CmV", -0.02},
           {"Cm.Cmalpha", -0.7}, {"Cm.Cmq", -16.0},   {"Cm.Cmde", -1.6}};
  std::vector<double> theta(m.parameter_count(), 0.0);
  for (const auto& e : p) {
    auto j = m.FindParameter(e.name);
    ASSERT_TRUE(j.has_value()) << e.name;
    theta[*j] = e.value;
  }
  IncrementVariables v;
  v[V::kAirspeed] = 110.0, v[V::kAlpha] = 0.08, v[V::kQ] = 0.03, v[V::kDeltaE] = -0.05;
  m.FillDerivedVariables(&v);
  IncrementEvaluation eval = m.MakeEvaluation();
  m.Evaluate(v, theta, &eval);
  const double v_ratio = 110.0 / 104.67, q_norm = 0.03 * 1.215 / 104.67;
  EXPECT_NEAR(eval.value(C::kCD), 0.12 - 0.02 * v_ratio + 0.35 * 0.08, 1e-15);
  EXPECT_NEAR(eval.value(C::kCL), -0.1 + 0.12 * v_ratio + 4.6 * 0.08, 1e-15);
  EXPECT_NEAR(eval.value(C::kCm), 0.08 - 0.02 * v_ratio - 0.7 * 0.08 - 16.0 * q_norm - 1.6 * -0.05,
              1e-15);
  EXPECT_EQ(eval.value(C::kCY), 0.0);
  // The increment is linear: its parameter gradient is the regressor row.
  EXPECT_NEAR(eval.d_coefficient_d_parameter[*m.FindParameter("Cm.Cmq")], q_norm, 1e-17);
}

TEST(SubsonicGeneralPreset, LoadsAsASingleRegimeModelWithoutSweep) {
  const IncrementModel m = Preset("subsonic_general.toml");
  EXPECT_FALSE(m.spec().mach_switch.has_value());
  for (int t = 0; t < m.term_count(); ++t) {
    for (const auto& in : m.term(t).inputs) EXPECT_NE(in.variable, V::kDeltaSweep);
    for (int f = 0; f < m.term(t).multiplier.factor_count(); ++f)
      EXPECT_NE(m.term(t).multiplier.factor(f).variable, V::kDeltaSweep);
  }
  EXPECT_EQ(m.ParameterCount(C::kCL), 30 + 3 + 1 + 3 + 1);
}

// The speed brake's lift, drag and pitch are candidates: left out, a
// 1,000-maneuver F-16 archive put the brake's drag into K_e (0.970 for 0.92).
TEST(SubsonicGeneralPreset, HasSpeedBrakeLiftDragAndPitchTerms) {
  const IncrementModel m = Preset("subsonic_general.toml");
  for (const char* name : {"CL.dsb", "CD.dsb", "Cm.dsb"}) {
    const auto j = m.FindParameter(name);
    ASSERT_TRUE(j.has_value()) << name;
    const IncrementTermSpec& term = m.term(m.parameter_term(*j));
    ASSERT_EQ(term.multiplier.factor_count(), 1) << name;
    EXPECT_EQ(term.multiplier.factor(0).variable, V::kDeltaSb) << name;
    EXPECT_TRUE(term.inputs.empty()) << name;
  }
}

TEST(SubsonicGeneralPreset, GivesTheLateralStaticAndControlTermsMachDependence) {
  const IncrementModel m = Preset("subsonic_general.toml");
  int with_mach = 0;
  for (int t = 0; t < m.term_count(); ++t) {
    const IncrementTermSpec& term = m.term(t);
    const bool lateral = term.coefficient == C::kCY || term.coefficient == C::kClStab ||
                         term.coefficient == C::kCnStab;
    if (!lateral || term.inputs.size() != 2) continue;
    EXPECT_EQ(term.inputs[1].variable, V::kMach) << term.name;
    EXPECT_EQ(term.inputs[1].knots.size(), 3u) << term.name;
    ++with_mach;
  }
  EXPECT_EQ(with_mach, 6);  // CY, Cl, Cn in beta; CY, Cn in rudder; Cl in aileron
  EXPECT_TRUE(m.FindParameter("Cn_stab.beta_mach[2,2]").has_value());
}

}  // namespace
}  // namespace aeroid
