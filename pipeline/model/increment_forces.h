// The increment in body axes, dimensionless and dimensional, with exact
// derivatives. The model's coefficients are stability-axis ones (CL, CD,
// CY, Cl_stab, Cm, Cn_stab; lift and drag act along -z and -x of the
// stability axes); rotating by alpha about body y gives
//   CX = CL sin(a) - CD cos(a),   CZ = -CL cos(a) - CD sin(a),
//   Cl = Cl_stab cos(a) - Cn_stab sin(a),   Cn = Cl_stab sin(a) + Cn_stab cos(a),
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

// C_body = T(alpha) * C_stab with C_stab in Coefficient order.
Eigen::Matrix<double, 6, 6> BodyFromStabilityCoefficients(double alpha);
// d T / d alpha.
Eigen::Matrix<double, 6, 6> BodyFromStabilityCoefficientsDAlpha(double alpha);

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
// T(alpha)[:, coefficient(j)] * eval.d_coefficient_d_parameter[j].
void BodyParameterJacobian(const IncrementModel& model, const IncrementEvaluation& eval,
                           double alpha, Eigen::MatrixXd* jacobian);

}  // namespace aeroid
