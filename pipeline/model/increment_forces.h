// The increment in body axes, dimensionless and dimensional, with exact
// derivatives. The model's stability-axis coefficients (CL, CD, CY, Cl_stab,
// Cm, Cn_stab; lift and drag act along -z and -x of the stability axes) are
// rotated by alpha about body y, and its body-axis ones (CX, CZ, Cl, Cn)
// added as they are:
//   CX = CL sin(a) - CD cos(a) + CX_body,   CZ = -CL cos(a) - CD sin(a) + CZ_body,
//   Cl = Cl_stab cos(a) - Cn_stab sin(a) + Cl_body,
//   Cn = Cl_stab sin(a) + Cn_stab cos(a) + Cn_body,
// and the dimensional force (N) and moment (N m, about the moment reference
// point) in body axes are qbar S [CX CY CZ] and qbar S [b Cl, cbar Cm, b Cn].
//   BodyIncrement body = ToBodyAxes(eval, vars);
//   DimensionalIncrement fm = ToDimensional(body, vars, model.reference());
//   BodyParameterJacobian(model, eval, alpha, &jacobian);   // 6 x parameters
#pragma once

#include <Eigen/Core>

#include "model/increment_model.h"

namespace aeroid {

// Order of body-axis rows: CX, CY, CZ, Cl, Cm, Cn (or Fx, Fy, Fz, L, M, N).
enum class BodyAxis : int { kX, kY, kZ, kRoll, kPitch, kYaw };

// C_body = T(alpha) * C_stab with C_stab the six stability-axis coefficients
// (CL, CD, CY, Cl_stab, Cm, Cn_stab).
Eigen::Matrix<double, 6, 6> BodyFromStabilityCoefficients(double alpha);
// d T / d alpha.
Eigen::Matrix<double, 6, 6> BodyFromStabilityCoefficientsDAlpha(double alpha);
// C_body = B(alpha) * C for all coefficients in Coefficient order: T(alpha)
// for the stability-axis ones, then the body-axis CX, CZ, Cl, Cn unrotated.
using CoefficientRotation = Eigen::Matrix<double, 6, kCoefficientCount>;
CoefficientRotation BodyFromCoefficients(double alpha);
// The same from cos(alpha) and sin(alpha) already at hand.
CoefficientRotation BodyFromCoefficients(double cos_alpha, double sin_alpha);
CoefficientRotation BodyFromCoefficientsDAlpha(double alpha);

struct BodyIncrement {
  Eigen::Matrix<double, 6, 1> coefficient;  // CX, CY, CZ, Cl, Cm, Cn (body)
  VariableJacobian<6> d_coefficient_d_variable;
};

// Body-axis coefficients; the alpha column includes the axis rotation.
BodyIncrement ToBodyAxes(const IncrementEvaluation& eval, const IncrementVariables& v);

struct DimensionalIncrement {
  Eigen::Matrix<double, 6, 1> force_moment;  // Fx, Fy, Fz (N), L, M, N (N m), body axes
  VariableJacobian<6> d_force_moment_d_variable;
};

// Needs wing_area, span and chord in the geometry; the true qbar of `v`
// scales (it is never frozen).
DimensionalIncrement ToDimensional(const BodyIncrement& body, const IncrementVariables& v,
                                   const ReferenceGeometry& geometry);

// Scale of the body-axis rows to dimensional ones: qbar S [1 1 1 b cbar b].
Eigen::Matrix<double, 6, 1> DimensionalScale(double qbar, const ReferenceGeometry& geometry);

// d C_body / d theta (6 x parameter_count; resized if needed): column j is
// B(alpha)[:, coefficient(j)] * eval.d_coefficient_d_parameter[j].
void BodyParameterJacobian(const IncrementModel& model, const IncrementEvaluation& eval,
                           double alpha, Eigen::MatrixXd* jacobian);

}  // namespace aeroid
