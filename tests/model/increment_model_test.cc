// The incremental model: term sums against direct spline evaluation, 2-D
// tensor splines against successive 1-D dense interpolation, exact parameter
// and variable derivatives against central differences, the low-Mach freeze
// (continuity), the coefficients alone bit for bit, parameter names and free
// sets, build errors, and that a sample is evaluated without heap allocation.
#include "model/increment_model.h"

#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <random>

#include "core/error.h"
#include "core/numeric_diff.h"

// Counts heap allocations of this test binary (for the allocation test).
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace aeroid {
namespace {
using V = IncrementVariable;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

SplineInput Input(V v, std::vector<double> knots, Extrapolation e = Extrapolation::kClamp) {
  return SplineInput{v, std::move(knots), e};
}

IncrementTermSpec Term(Coefficient c, std::string name, std::vector<SplineInput> inputs,
                       const std::string& multiplier = "", Regime regime = Regime::kAll) {
  IncrementTermSpec t;
  t.coefficient = c;
  t.name = std::move(name);
  t.inputs = std::move(inputs);
  t.multiplier = Multiplier::Parse(multiplier, {}, "test");
  t.regime = regime;
  t.where = "test";
  return t;
}

const std::vector<double> kAlpha{-4 * kDeg, 5 * kDeg, 14 * kDeg, 25 * kDeg, 40 * kDeg};
const std::vector<double> kMach{0.3, 0.5, 0.7, 0.85, 0.95};

// A small model with every kind of term, linear extrapolation on some inputs
// so that derivatives outside the knots are exercised too.
IncrementModel SmallModel() {
  IncrementModelSpec s;
  s.mach_switch = 0.3;
  s.terms.push_back(
      Term(Coefficient::kCL, "alpha_mach",
           {Input(V::kAlpha, kAlpha, Extrapolation::kLinear), Input(V::kMach, kMach)}));
  s.terms.push_back(Term(Coefficient::kCL, "df", {Input(V::kMach, kMach)}, "delta_f"));
  s.terms.push_back(Term(Coefficient::kCD, "beta_beta", {}, "beta^2"));
  s.terms.push_back(
      Term(Coefficient::kCm, "q", {Input(V::kAlpha, kAlpha), Input(V::kMach, kMach)}, "q_hat"));
  s.terms.push_back(Term(Coefficient::kClStab, "da_qbar", {}, "delta_a*qbar/1e4"));
  s.terms.push_back(Term(Coefficient::kCnStab, "beta", {Input(V::kAlpha, kAlpha)}, "beta"));
  s.terms.push_back(Term(Coefficient::kCY, "dr", {Input(V::kMach, kMach, Extrapolation::kLinear)},
                         "delta_r", Regime::kHigh));
  s.terms.push_back(
      Term(Coefficient::kCL, "gear_low", {Input(V::kAlpha, kAlpha)}, "gear", Regime::kLow));
  return IncrementModel::Build(std::move(s));
}

std::vector<double> RandomTheta(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<double> theta(n);
  for (double& t : theta) t = u(rng);
  return theta;
}

IncrementVariables Flight(double alpha_deg, double mach) {
  IncrementVariables v;
  v[V::kAlpha] = alpha_deg * kDeg;
  v[V::kMach] = mach;
  v[V::kBeta] = 0.05;
  v[V::kQbar] = 2.5e4;
  v[V::kPHat] = 0.02, v[V::kQHat] = -0.01, v[V::kRHat] = 0.005;
  v[V::kDeltaF] = 0.1, v[V::kDeltaA] = -0.04, v[V::kDeltaR] = 0.03, v[V::kGear] = 1.0;
  return v;
}

TEST(IncrementModel, SumsItsTermsAsTheSplinesAndMultipliersSay) {
  const IncrementModel model = SmallModel();
  EXPECT_EQ(model.parameter_count(), 25 + 5 + 1 + 25 + 1 + 5 + 5 + 5);
  const std::vector<double> theta = RandomTheta(model.parameter_count(), 3);
  IncrementEvaluation eval = model.MakeEvaluation();
  const IncrementVariables v = Flight(7.0, 0.62);
  model.Evaluate(v, theta, &eval);
  const NaturalCubicSpline sa(kAlpha), sm(kMach);
  auto slice = [&](int t) {
    return std::span<const double>(theta).subspan(model.term_first_parameter(t),
                                                  model.term_parameter_count(t));
  };
  // CL.alpha_mach by successive 1-D splines: along mach for each alpha row.
  std::vector<double> rows;
  for (int i = 0; i < 5; ++i)
    rows.push_back(sm.Evaluate(slice(0).subspan(5 * i, 5), v[V::kMach], Extrapolation::kClamp));
  const double cl = sa.Evaluate(rows, v[V::kAlpha], Extrapolation::kLinear) +
                    sm.Evaluate(slice(1), v[V::kMach], Extrapolation::kClamp) * v[V::kDeltaF];
  EXPECT_NEAR(eval.value(Coefficient::kCL), cl, 1e-14);
  EXPECT_NEAR(eval.value(Coefficient::kCD), slice(2)[0] * 0.05 * 0.05, 1e-15);
  EXPECT_NEAR(eval.value(Coefficient::kClStab), slice(4)[0] * -0.04 * 2.5, 1e-15);
  EXPECT_NEAR(eval.value(Coefficient::kCnStab),
              sa.Evaluate(slice(5), v[V::kAlpha], Extrapolation::kClamp) * 0.05, 1e-15);
  EXPECT_NEAR(eval.value(Coefficient::kCY),
              sm.Evaluate(slice(6), v[V::kMach], Extrapolation::kLinear) * 0.03, 1e-15);
  EXPECT_FALSE(eval.low_regime);
}

TEST(IncrementModel, TensorSplineInterpolatesItsKnotGridExactly) {
  const IncrementModel model = SmallModel();
  const std::vector<double> theta = RandomTheta(model.parameter_count(), 4);
  IncrementEvaluation eval = model.MakeEvaluation();
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      IncrementVariables v;  // all multipliers zero except the 2-D CL term's
      v[V::kAlpha] = kAlpha[i];
      v[V::kMach] = kMach[j] + (j == 0 ? 1e-12 : 0.0);  // just above the switch
      model.Evaluate(v, theta, &eval);
      const int index = *model.FindParameter("CL.alpha_mach[" + std::to_string(i) + "," +
                                             std::to_string(j) + "]");
      EXPECT_EQ(index, 5 * i + j);
      EXPECT_NEAR(eval.value(Coefficient::kCL), theta[index], 1e-11);
    }
}

TEST(IncrementModel, ParameterGradientMatchesCentralDifferences) {
  const IncrementModel model = SmallModel();
  const std::vector<double> theta = RandomTheta(model.parameter_count(), 5);
  IncrementEvaluation eval = model.MakeEvaluation();
  for (const auto& v : {Flight(7.0, 0.62), Flight(45.0, 0.97), Flight(-8.0, 0.2)}) {
    model.Evaluate(v, theta, &eval);
    Eigen::MatrixXd exact = Eigen::MatrixXd::Zero(kCoefficientCount, model.parameter_count());
    for (int j = 0; j < model.parameter_count(); ++j)
      exact(static_cast<int>(model.parameter_coefficient(j)), j) =
          eval.d_coefficient_d_parameter[j];
    IncrementEvaluation scratch = model.MakeEvaluation();
    auto f = [&](const Eigen::VectorXd& x) {
      model.Evaluate(v, std::span<const double>(x.data(), x.size()), &scratch);
      return Eigen::VectorXd(
          Eigen::Map<const Eigen::VectorXd>(scratch.coefficient.data(), kCoefficientCount));
    };
    const Eigen::MatrixXd numeric =
        CentralDifferenceJacobian(f, Eigen::Map<const Eigen::VectorXd>(theta.data(), theta.size()));
    EXPECT_LT(MaxRelativeError(exact, numeric), 1e-9);
  }
}

TEST(IncrementModel, VariableJacobianMatchesCentralDifferences) {
  const IncrementModel model = SmallModel();
  const std::vector<double> theta = RandomTheta(model.parameter_count(), 6);
  IncrementEvaluation eval = model.MakeEvaluation(), scratch = model.MakeEvaluation();
  // Inside the knots, beyond them (linear and clamped inputs) and in the
  // low-Mach regime.
  for (const auto& v :
       {Flight(7.3, 0.62), Flight(44.0, 0.99), Flight(-7.0, 0.45), Flight(20.0, 0.25)}) {
    model.Evaluate(v, theta, &eval);
    auto f = [&](const Eigen::VectorXd& x) {
      IncrementVariables w;
      for (int i = 0; i < kIncrementVariableCount; ++i) w.value[i] = x[i];
      model.Evaluate(w, theta, &scratch);
      return Eigen::VectorXd(
          Eigen::Map<const Eigen::VectorXd>(scratch.coefficient.data(), kCoefficientCount));
    };
    const Eigen::MatrixXd numeric = CentralDifferenceJacobian(
        f, Eigen::Map<const Eigen::VectorXd>(v.value.data(), kIncrementVariableCount));
    EXPECT_LT(MaxRelativeError(eval.d_coefficient_d_variable, numeric), 1e-7)
        << "alpha " << v[V::kAlpha] << " mach " << v[V::kMach];
  }
}

TEST(IncrementModel, GivesTheSameCoefficientsBitForBitWithoutDerivatives) {
  // The filter's runs without Jacobians take the coefficients alone: they
  // must be exactly those of the full evaluation, inside and beyond the
  // knots (linear and clamped inputs) and in both Mach regimes.
  const IncrementModel model = SmallModel();
  IncrementEvaluation full = model.MakeEvaluation(), alone = model.MakeEvaluation();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> alpha(-15.0, 50.0), mach(0.1, 1.05);
  for (int k = 0; k < 200; ++k) {
    const std::vector<double> theta = RandomTheta(model.parameter_count(), 100 + k);
    const IncrementVariables v = Flight(alpha(rng), mach(rng));
    model.Evaluate(v, theta, &full);
    model.EvaluateCoefficients(v, theta, &alone);
    EXPECT_EQ(alone.low_regime, full.low_regime);
    for (int c = 0; c < kCoefficientCount; ++c)
      ASSERT_EQ(alone.coefficient[c], full.coefficient[c])
          << "coefficient " << c << " alpha " << v[V::kAlpha] << " mach " << v[V::kMach];
  }
}

TEST(IncrementModel, GivesTheLinearDerivativesTheGeneralLoopsBitsInItsShortLoop) {
  // A model of scalar terms only (constants, one variable to the first
  // power, scaled or not) takes Evaluate's short loop; the same terms with a
  // Mach switch take the general one (above the switch, where the terms do
  // not see it): every output bit for bit the same.
  auto spec = [](bool with_switch) {
    IncrementModelSpec s;
    if (with_switch) s.mach_switch = 0.05;
    s.terms.push_back(Term(Coefficient::kCD, "zero", {}));
    s.terms.push_back(Term(Coefficient::kCD, "alpha", {}, "alpha"));
    s.terms.push_back(Term(Coefficient::kCL, "zero", {}));
    s.terms.push_back(Term(Coefficient::kCL, "alpha", {}, "alpha"));
    s.terms.push_back(Term(Coefficient::kCL, "q", {}, "q_hat"));
    s.terms.push_back(Term(Coefficient::kCm, "de", {}, "2.5*delta_f"));
    s.terms.push_back(Term(Coefficient::kCm, "alpha", {}, "alpha"));
    s.terms.push_back(Term(Coefficient::kCm, "half", {}, "0.5"));
    return s;
  };
  const IncrementModel shortcut = IncrementModel::Build(spec(false));
  const IncrementModel general = IncrementModel::Build(spec(true));
  IncrementEvaluation a = shortcut.MakeEvaluation(), b = general.MakeEvaluation();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> alpha(-15.0, 50.0);
  for (int k = 0; k < 100; ++k) {
    const std::vector<double> theta = RandomTheta(shortcut.parameter_count(), 300 + k);
    const IncrementVariables v = Flight(alpha(rng), 0.6);
    shortcut.Evaluate(v, theta, &a);
    general.Evaluate(v, theta, &b);
    ASSERT_FALSE(b.low_regime);
    EXPECT_EQ(a.low_regime, b.low_regime);
    for (int c = 0; c < kCoefficientCount; ++c) {
      ASSERT_EQ(std::bit_cast<uint64_t>(a.coefficient[c]),
                std::bit_cast<uint64_t>(b.coefficient[c]))
          << c;
      for (int j = 0; j < kIncrementVariableCount; ++j)
        ASSERT_EQ(std::bit_cast<uint64_t>(a.d_coefficient_d_variable(c, j)),
                  std::bit_cast<uint64_t>(b.d_coefficient_d_variable(c, j)))
            << c << " " << j;
    }
    for (int j = 0; j < shortcut.parameter_count(); ++j)
      ASSERT_EQ(std::bit_cast<uint64_t>(a.d_coefficient_d_parameter[j]),
                std::bit_cast<uint64_t>(b.d_coefficient_d_parameter[j]))
          << j;
  }
}

TEST(IncrementModel, FreezesMachBelowTheSwitchAndIsContinuousAcrossIt) {
  IncrementModel model = SmallModel();
  std::vector<double> theta = RandomTheta(model.parameter_count(), 7);
  IncrementEvaluation below = model.MakeEvaluation(), above = model.MakeEvaluation();
  IncrementVariables v = Flight(10.0, 0.3);
  // Regime-specific terms off (gear up, no rudder) so the switch is smooth.
  v[V::kGear] = 0.0;
  v[V::kDeltaR] = 0.0;
  model.Evaluate(v, theta, &below);
  EXPECT_TRUE(below.low_regime);
  v[V::kMach] = 0.3 + 1e-9;
  model.Evaluate(v, theta, &above);
  EXPECT_FALSE(above.low_regime);
  for (int c = 0; c < kCoefficientCount; ++c)
    EXPECT_NEAR(below.coefficient[c], above.coefficient[c], 1e-8) << c;
  // Below the switch nothing depends on Mach.
  v[V::kMach] = 0.12;
  IncrementEvaluation low = model.MakeEvaluation();
  model.Evaluate(v, theta, &low);
  for (int c = 0; c < kCoefficientCount; ++c) {
    EXPECT_DOUBLE_EQ(low.coefficient[c], below.coefficient[c]) << c;
    EXPECT_EQ(low.d_coefficient_d_variable(c, static_cast<int>(V::kMach)), 0.0);
  }
}

TEST(IncrementModel, SwitchesRegimeTermsOnAndOffAtTheMachSwitch) {
  const IncrementModel model = SmallModel();
  const std::vector<double> theta = RandomTheta(model.parameter_count(), 8);
  IncrementEvaluation eval = model.MakeEvaluation();
  const int gear = *model.FindParameter("CL.gear_low[2]");
  const int dr = *model.FindParameter("CY.dr[0]");
  model.Evaluate(Flight(14.0, 0.2), theta, &eval);
  EXPECT_NEAR(eval.d_coefficient_d_parameter[gear], 1.0, 1e-14);  // at knot 2, gear = 1
  EXPECT_EQ(eval.d_coefficient_d_parameter[dr], 0.0);
  EXPECT_EQ(eval.value(Coefficient::kCY), 0.0);
  model.Evaluate(Flight(14.0, 0.6), theta, &eval);
  EXPECT_EQ(eval.d_coefficient_d_parameter[gear], 0.0);
  EXPECT_NE(eval.d_coefficient_d_parameter[dr], 0.0);
  EXPECT_EQ(model.ParameterCount(Coefficient::kCL, Regime::kHigh), 30);
  EXPECT_EQ(model.ParameterCount(Coefficient::kCL, Regime::kLow), 35);
  EXPECT_EQ(model.ParameterCount(Coefficient::kCY, Regime::kLow), 0);
}

TEST(IncrementModel, NamesParametersAndSetsFreeSubsets) {
  IncrementModel model = SmallModel();
  EXPECT_EQ(model.parameter_names()[0], "CL.alpha_mach[0,0]");
  EXPECT_EQ(model.parameter_names()[7], "CL.alpha_mach[1,2]");
  EXPECT_EQ(model.parameter_names()[30], "CD.beta_beta");
  EXPECT_EQ(model.parameter_names()[31], "Cm.q[0,0]");
  EXPECT_EQ(model.FindParameter("Cl_stab.da_qbar"), 56);
  EXPECT_EQ(model.parameter_coefficient(56), Coefficient::kClStab);
  EXPECT_EQ(static_cast<int>(model.FreeParameters().size()), model.parameter_count());
  const std::vector<int> subset{3, 30, 56};
  model.SetFreeSet(subset);
  EXPECT_EQ(model.FreeParameters(), subset);
  model.SetFree("Cn_stab.beta[4]", true);
  EXPECT_TRUE(model.free_mask()[*model.FindParameter("Cn_stab.beta[4]")]);
  EXPECT_THROW(model.SetFree("Cn_stab.beta[9]", true), InputError);
}

TEST(IncrementModel, RejectsDuplicateTermsBadKnotsWrongCountsAndRegimesWithoutSwitch) {
  auto expect_error = [](IncrementModelSpec s, const std::string& needle) {
    try {
      IncrementModel::Build(std::move(s));
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_EQ(e.where(), "test");
    }
  };
  IncrementModelSpec dup;
  dup.terms = {Term(Coefficient::kCL, "a", {}), Term(Coefficient::kCL, "a", {})};
  expect_error(dup, "duplicate term 'CL.a'");
  IncrementModelSpec knots;
  knots.terms = {Term(Coefficient::kCm, "a", {Input(V::kAlpha, {0.0, 0.2, 0.2})})};
  expect_error(knots, "strictly increasing");
  IncrementModelSpec count;
  count.terms = {Term(Coefficient::kCm, "a", {Input(V::kAlpha, {0.0, 0.2, 0.3})})};
  count.terms[0].initial = {1.0, 2.0};
  expect_error(count, "2 initial values but 3 parameters");
  IncrementModelSpec regime;
  regime.terms = {Term(Coefficient::kCm, "a", {}, "", Regime::kLow)};
  expect_error(regime, "no mach_switch");
}

TEST(IncrementModel, EvaluatesASampleWithoutHeapAllocation) {
  const IncrementModel model = SmallModel();
  const std::vector<double> theta = RandomTheta(model.parameter_count(), 9);
  IncrementEvaluation eval = model.MakeEvaluation();
  const IncrementVariables v = Flight(12.0, 0.7);
  const long before = g_allocations.load();
  double sum = 0.0;
  for (int i = 0; i < 100; ++i) {
    model.Evaluate(v, theta, &eval);
    sum += eval.coefficient[0];
    model.EvaluateCoefficients(v, theta, &eval);
    sum += eval.coefficient[0];
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace aeroid
