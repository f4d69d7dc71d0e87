// Axis rotation and dimensionalisation of the increment (see
// increment_forces.h).
#include "model/increment_forces.h"

#include <cmath>

#include "core/error.h"

namespace aeroid {
namespace {
constexpr int kAlphaCol = static_cast<int>(IncrementVariable::kAlpha);
constexpr int kQbarCol = static_cast<int>(IncrementVariable::kQbar);

Eigen::Matrix<double, 6, 6> Rotation(double c, double s) {
  // Columns in Coefficient order: CL, CD, CY, Cl_stab, Cm, Cn_stab.
  Eigen::Matrix<double, 6, 6> t = Eigen::Matrix<double, 6, 6>::Zero();
  t(0, 0) = s;   // CX from CL
  t(0, 1) = -c;  // CX from CD
  t(1, 2) = 1;   // CY
  t(2, 0) = -c;  // CZ from CL
  t(2, 1) = -s;  // CZ from CD
  t(3, 3) = c;   // Cl from Cl_stab
  t(3, 5) = -s;  // Cl from Cn_stab
  t(4, 4) = 1;   // Cm
  t(5, 3) = s;   // Cn from Cl_stab
  t(5, 5) = c;   // Cn from Cn_stab
  return t;
}
}  // namespace

Eigen::Matrix<double, 6, 6> BodyFromStabilityCoefficients(double alpha) {
  return Rotation(std::cos(alpha), std::sin(alpha));
}

Eigen::Matrix<double, 6, 6> BodyFromStabilityCoefficientsDAlpha(double alpha) {
  // d/da of (cos, sin) is (-sin, cos); the constant 1 entries drop out.
  Eigen::Matrix<double, 6, 6> d = Rotation(-std::sin(alpha), std::cos(alpha));
  d(1, 2) = 0;
  d(4, 4) = 0;
  return d;
}

CoefficientRotation BodyFromCoefficients(double alpha) {
  return BodyFromCoefficients(std::cos(alpha), std::sin(alpha));
}

CoefficientRotation BodyFromCoefficients(double cos_alpha, double sin_alpha) {
  CoefficientRotation b = CoefficientRotation::Zero();
  b.leftCols<6>() = Rotation(cos_alpha, sin_alpha);
  b(static_cast<int>(BodyAxis::kX), static_cast<int>(Coefficient::kCX)) = 1.0;
  b(static_cast<int>(BodyAxis::kZ), static_cast<int>(Coefficient::kCZ)) = 1.0;
  b(static_cast<int>(BodyAxis::kRoll), static_cast<int>(Coefficient::kCl)) = 1.0;
  b(static_cast<int>(BodyAxis::kYaw), static_cast<int>(Coefficient::kCn)) = 1.0;
  return b;
}

CoefficientRotation BodyFromCoefficientsDAlpha(double alpha) {
  CoefficientRotation d = CoefficientRotation::Zero();
  d.leftCols<6>() = BodyFromStabilityCoefficientsDAlpha(alpha);
  return d;
}

BodyIncrement ToBodyAxes(const IncrementEvaluation& eval, const IncrementVariables& v) {
  const double alpha = v[IncrementVariable::kAlpha];
  const CoefficientRotation t = BodyFromCoefficients(alpha);
  const Eigen::Map<const Eigen::Matrix<double, kCoefficientCount, 1>> c(eval.coefficient.data());
  BodyIncrement out;
  out.coefficient = t * c;
  // t has two or three non-zeros a row: combine those rows of the variable
  // Jacobian (Eigen's general product of a 6 x 10 by a 10 x 29 matrix went
  // through its blocked kernel, once per derivative evaluation of the filter).
  out.d_coefficient_d_variable.setZero();
  for (int r = 0; r < 6; ++r)
    for (int k = 0; k < kCoefficientCount; ++k)
      if (t(r, k) != 0.0) out.d_coefficient_d_variable.row(r) += t(r, k) * eval.d_coefficient_d_variable.row(k);
  out.d_coefficient_d_variable.col(kAlphaCol) += BodyFromCoefficientsDAlpha(alpha) * c;
  return out;
}

Eigen::Matrix<double, 6, 1> DimensionalScale(double qbar, const ReferenceGeometry& g) {
  Eigen::Matrix<double, 6, 1> k;
  k << 1.0, 1.0, 1.0, g.span, g.chord, g.span;
  return k * (qbar * g.wing_area);
}

DimensionalIncrement ToDimensional(const BodyIncrement& body, const IncrementVariables& v,
                                   const ReferenceGeometry& g) {
  AEROID_CHECK_MSG(g.wing_area > 0 && g.span > 0 && g.chord > 0,
                   "dimensional increments need wing_area, span and chord");
  const double qbar = v[IncrementVariable::kQbar];
  const Eigen::Matrix<double, 6, 1> k = DimensionalScale(qbar, g);
  DimensionalIncrement out;
  out.force_moment = k.cwiseProduct(body.coefficient);
  out.d_force_moment_d_variable = k.asDiagonal() * body.d_coefficient_d_variable;
  out.d_force_moment_d_variable.col(kQbarCol) +=
      DimensionalScale(1.0, g).cwiseProduct(body.coefficient);
  return out;
}

void BodyParameterJacobian(const IncrementModel& model, const IncrementEvaluation& eval,
                           double alpha, Eigen::MatrixXd* jacobian) {
  const int n = model.parameter_count();
  AEROID_CHECK(static_cast<int>(eval.d_coefficient_d_parameter.size()) == n);
  jacobian->resize(6, n);
  const CoefficientRotation t = BodyFromCoefficients(alpha);
  for (int j = 0; j < n; ++j)
    jacobian->col(j) =
        t.col(static_cast<int>(model.parameter_coefficient(j))) * eval.d_coefficient_d_parameter[j];
}

}  // namespace aeroid
