// Body-axis and dimensional increments: the rotation agrees with the frames
// of model/frames.h, and every derivative (variables including alpha through
// the rotation, qbar through the scaling, parameters) matches central
// differences.
#include "model/increment_forces.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

#include "core/numeric_diff.h"
#include "model/frames.h"
#include "model/model_structure.h"
#include "support/test_support.h"

namespace aeroid {
namespace {
using V = IncrementVariable;

IncrementModel F14() {
  return LoadModelStructure(testing::SourcePath("workflows/structures/f14_table5.toml"));
}

std::vector<double> RandomTheta(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  std::vector<double> theta(n);
  for (double& t : theta) t = u(rng);
  return theta;
}

IncrementVariables Flight(const IncrementModel& model, double alpha, double mach) {
  IncrementVariables v;
  v[V::kAlpha] = alpha, v[V::kMach] = mach, v[V::kBeta] = -0.04, v[V::kQbar] = 3.1e4;
  v[V::kAirspeed] = 230.0, v[V::kP] = 0.3, v[V::kQ] = 0.05, v[V::kR] = -0.08;
  v[V::kDeltaE] = -0.05, v[V::kDeltaA] = 0.02, v[V::kDeltaR] = 0.03, v[V::kDeltaF] = 0.1;
  v[V::kDeltaSb] = 0.2, v[V::kDeltaSweep] = 0.05, v[V::kGear] = 0.0;
  model.FillDerivedVariables(&v);
  return v;
}

// The filter's point evaluation passes the cosine and sine of alpha it has
// computed for the rotation: the derived variables keep every bit.
TEST(DerivedVariables, AreTheSameBitsWithTheTrigOfAlphaAtHand) {
  const IncrementModel model = F14();
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    IncrementVariables a = Flight(model, 0.4 * u(rng), 0.5 + 0.3 * u(rng));
    a[V::kP] = u(rng), a[V::kQ] = u(rng), a[V::kR] = u(rng);
    a[V::kAirspeed] = 150.0 + 100.0 * u(rng);
    IncrementVariables b = a;
    FillDerivedVariables(model.reference(), &a);
    const double alpha = b[V::kAlpha];
    FillDerivedVariables(model.reference(), std::cos(alpha), std::sin(alpha), &b);
    for (int i = 0; i < kIncrementVariableCount; ++i)
      EXPECT_EQ(std::bit_cast<uint64_t>(a.value[i]), std::bit_cast<uint64_t>(b.value[i]))
          << VariableInfo(static_cast<V>(i)).name;
  }
}

TEST(BodyFromStabilityCoefficients, RotatesLikeTheStabilityFrame) {
  const double alpha = 0.3;
  const Eigen::Matrix<double, 6, 1> c_stab =
      (Eigen::Matrix<double, 6, 1>() << 0.8, 0.05, 0.02, -0.01, 0.03, 0.004).finished();
  const Eigen::Matrix<double, 6, 1> c_body = BodyFromStabilityCoefficients(alpha) * c_stab;
  // Force: stability (-CD, CY, -CL) rotated into body axes.
  const Eigen::Matrix3d body_from_stab = StabilityFromBody(alpha).transpose();
  const Eigen::Vector3d f = body_from_stab * Eigen::Vector3d(-0.05, 0.02, -0.8);
  const Eigen::Vector3d m = body_from_stab * Eigen::Vector3d(-0.01, 0.03, 0.004);
  EXPECT_LT((c_body.head<3>() - f).norm(), 1e-15);
  EXPECT_LT((c_body.tail<3>() - m).norm(), 1e-15);
  const Eigen::Matrix<double, 6, 6> zero = BodyFromStabilityCoefficients(0.0);
  EXPECT_EQ(zero(0, 1), -1.0);  // CX = -CD at zero alpha
  EXPECT_EQ(zero(2, 0), -1.0);  // CZ = -CL
}

TEST(BodyFromStabilityCoefficients, AlphaDerivativeMatchesCentralDifferences) {
  const double a = 0.4, h = 1e-6;
  const Eigen::Matrix<double, 6, 6> numeric =
      (BodyFromStabilityCoefficients(a + h) - BodyFromStabilityCoefficients(a - h)) / (2 * h);
  EXPECT_LT((BodyFromStabilityCoefficientsDAlpha(a) - numeric).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(IncrementForces, BodyAndDimensionalVariableJacobiansMatchCentralDifferences) {
  const IncrementModel model = F14();
  const std::vector<double> theta = RandomTheta(model.parameter_count(), 11);
  IncrementEvaluation eval = model.MakeEvaluation(), scratch = model.MakeEvaluation();
  for (double mach : {0.62, 0.21}) {
    const IncrementVariables v = Flight(model, 0.21, mach);
    model.Evaluate(v, theta, &eval);
    const BodyIncrement body = ToBodyAxes(eval, v);
    const DimensionalIncrement dim = ToDimensional(body, v, model.reference());
    auto body_of = [&](const Eigen::VectorXd& x) {
      IncrementVariables w;
      for (int i = 0; i < kIncrementVariableCount; ++i) w.value[i] = x[i];
      model.Evaluate(w, theta, &scratch);
      return Eigen::VectorXd(ToBodyAxes(scratch, w).coefficient);
    };
    auto dim_of = [&](const Eigen::VectorXd& x) {
      IncrementVariables w;
      for (int i = 0; i < kIncrementVariableCount; ++i) w.value[i] = x[i];
      model.Evaluate(w, theta, &scratch);
      return Eigen::VectorXd(
          ToDimensional(ToBodyAxes(scratch, w), w, model.reference()).force_moment);
    };
    const Eigen::Map<const Eigen::VectorXd> x0(v.value.data(), kIncrementVariableCount);
    EXPECT_LT(
        MaxRelativeError(body.d_coefficient_d_variable, CentralDifferenceJacobian(body_of, x0)),
        1e-7);
    const Eigen::MatrixXd numeric = CentralDifferenceJacobian(dim_of, x0);
    EXPECT_LT((dim.d_force_moment_d_variable - numeric).cwiseAbs().maxCoeff(),
              1e-6 * std::max(1.0, numeric.cwiseAbs().maxCoeff()));
    // The alpha column includes the rotation, the qbar column the scaling.
    EXPECT_NE(body.d_coefficient_d_variable(0, static_cast<int>(V::kAlpha)),
              (BodyFromCoefficients(v[V::kAlpha]) * eval.d_coefficient_d_variable)(
                  0, static_cast<int>(V::kAlpha)));
  }
}

TEST(IncrementForces, ParameterJacobianMatchesCentralDifferences) {
  const IncrementModel model = F14();
  const std::vector<double> theta = RandomTheta(model.parameter_count(), 12);
  IncrementEvaluation eval = model.MakeEvaluation(), scratch = model.MakeEvaluation();
  const IncrementVariables v = Flight(model, 0.35, 0.8);
  model.Evaluate(v, theta, &eval);
  Eigen::MatrixXd jacobian;
  BodyParameterJacobian(model, eval, v[V::kAlpha], &jacobian);
  auto f = [&](const Eigen::VectorXd& x) {
    model.Evaluate(v, std::span<const double>(x.data(), x.size()), &scratch);
    return Eigen::VectorXd(ToBodyAxes(scratch, v).coefficient);
  };
  const Eigen::MatrixXd numeric =
      CentralDifferenceJacobian(f, Eigen::Map<const Eigen::VectorXd>(theta.data(), theta.size()));
  EXPECT_LT(MaxRelativeError(jacobian, numeric), 1e-9);
  // Dimensional parameter Jacobian is the body one scaled row-wise.
  const Eigen::MatrixXd dimensional =
      DimensionalScale(v[V::kQbar], model.reference()).asDiagonal() * jacobian;
  EXPECT_NEAR(dimensional(4, 0),
              jacobian(4, 0) * 3.1e4 * model.reference().wing_area * model.reference().chord,
              1e-9 * std::abs(dimensional(4, 0)) + 1e-12);
}

// A model mixing both axes: stability-axis CL, CD, Cm and body-axis CX, CZ,
// Cl, Cn terms (the textbook models', SIDPAC's Twin Otter CZ and Cm).
IncrementModel MixedAxes() {
  return LoadModelStructureString(R"(
[reference]
wing_area = 39.25
span = 19.8
chord = 1.98
reference_speed = 60.0
[[term]]
coefficient = "CL"
name = "CLalpha"
multiplier = "alpha"
[[term]]
coefficient = "CD"
name = "CD0"
[[term]]
coefficient = "CX"
name = "CXalpha"
inputs = ["alpha"]
knots = [[0.0, 0.1, 0.2]]
[[term]]
coefficient = "CZ"
name = "CZq"
multiplier = "q_hat"
[[term]]
coefficient = "CZ"
name = "CZde"
multiplier = "delta_e"
[[term]]
coefficient = "Cl"
name = "Clp"
multiplier = "p_hat"
[[term]]
coefficient = "Cn"
name = "Cnbeta"
multiplier = "beta*v_ratio"
[[term]]
coefficient = "Cm"
name = "Cmalpha"
multiplier = "alpha"
)",
                                  "mixed axes");
}

TEST(BodyAxisCoefficients, AddToTheBodyAxesUnrotated) {
  const IncrementModel model = MixedAxes();
  std::vector<double> theta(model.parameter_count(), 0.0);
  const int cz_de = *model.FindParameter("CZ.CZde");
  theta[cz_de] = -0.6;
  const int cl_p = *model.FindParameter("Cl.Clp");
  theta[cl_p] = -0.5;
  IncrementEvaluation eval = model.MakeEvaluation();
  const IncrementVariables v = Flight(model, 0.25, 0.3);
  model.Evaluate(v, theta, &eval);
  const BodyIncrement body = ToBodyAxes(eval, v);
  EXPECT_EQ(model.parameter_coefficient(cz_de), Coefficient::kCZ);
  EXPECT_NEAR(body.coefficient[static_cast<int>(BodyAxis::kZ)], -0.6 * v[V::kDeltaE], 1e-15);
  EXPECT_NEAR(body.coefficient[static_cast<int>(BodyAxis::kRoll)], -0.5 * v[V::kPHat], 1e-15);
  EXPECT_EQ(body.coefficient[static_cast<int>(BodyAxis::kX)], 0.0);
  // The rotation of the body-axis columns is the identity, whatever alpha.
  const CoefficientRotation b = BodyFromCoefficients(0.7);
  EXPECT_EQ(b(0, static_cast<int>(Coefficient::kCX)), 1.0);
  EXPECT_EQ(b(2, static_cast<int>(Coefficient::kCZ)), 1.0);
  EXPECT_EQ(b(3, static_cast<int>(Coefficient::kCl)), 1.0);
  EXPECT_EQ(b(5, static_cast<int>(Coefficient::kCn)), 1.0);
  EXPECT_EQ(b.rightCols<4>().cwiseAbs().sum(), 4.0);
  EXPECT_EQ(BodyFromCoefficientsDAlpha(0.7).rightCols<4>().cwiseAbs().sum(), 0.0);
}

TEST(BodyAxisCoefficients, VariableAndParameterJacobiansMatchCentralDifferences) {
  const IncrementModel model = MixedAxes();
  const std::vector<double> theta = RandomTheta(model.parameter_count(), 13);
  IncrementEvaluation eval = model.MakeEvaluation(), scratch = model.MakeEvaluation();
  const IncrementVariables v = Flight(model, 0.13, 0.3);
  model.Evaluate(v, theta, &eval);
  const BodyIncrement body = ToBodyAxes(eval, v);
  auto body_of = [&](const Eigen::VectorXd& x) {
    IncrementVariables w;
    for (int i = 0; i < kIncrementVariableCount; ++i) w.value[i] = x[i];
    model.Evaluate(w, theta, &scratch);
    return Eigen::VectorXd(ToBodyAxes(scratch, w).coefficient);
  };
  const Eigen::Map<const Eigen::VectorXd> x0(v.value.data(), kIncrementVariableCount);
  const Eigen::MatrixXd numeric = CentralDifferenceJacobian(body_of, x0);
  EXPECT_LT(MaxRelativeError(body.d_coefficient_d_variable, numeric), 1e-7);
  EXPECT_GT(numeric.cwiseAbs().maxCoeff(), 0.1);
  Eigen::MatrixXd jacobian;
  BodyParameterJacobian(model, eval, v[V::kAlpha], &jacobian);
  auto f = [&](const Eigen::VectorXd& x) {
    model.Evaluate(v, std::span<const double>(x.data(), x.size()), &scratch);
    return Eigen::VectorXd(ToBodyAxes(scratch, v).coefficient);
  };
  EXPECT_LT(
      MaxRelativeError(jacobian, CentralDifferenceJacobian(f, Eigen::Map<const Eigen::VectorXd>(
                                                                  theta.data(), theta.size()))),
      1e-9);
}

}  // namespace
}  // namespace aeroid
