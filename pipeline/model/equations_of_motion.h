// Flat-earth rigid-body 6-DOF equations of motion in body axes, driven by an
// Aircraft's baseline aero + K_e * engine + increment (paper Eq. 1-2), and
// their exact derivatives with respect to state, inputs, K_e and the
// increment coefficients.
//
//   m (vdot + omega x v) = F + m g,       I omegadot + omega x (I omega) = M,
//   Euler-angle rates from omega (model/frames.h),  NED position rate R^T v.
//
//   StateVector xdot = StateDerivative(f16, x, u);
//   DynamicsJacobian jac;  StateDerivativeWithJacobian(f16, x, u, &jac);
//   Eigen::MatrixXd a = jac.d_state();   // 12 x 12
//
// The derivatives are exact: forward-mode automatic differentiation of the
// equations (ceres::Jet) chained through each model's own exact Jacobian;
// the state Jacobian the filters propagate is the same in closed form.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "model/aircraft.h"
#include "model/rigid_body_state.h"

namespace aeroid {

// Everything the measurement equations and reports need besides xdot.
struct DynamicsOutputs {
  FlightCondition<double> flight_condition;
  Eigen::Vector3d specific_force_body;  // (F_aero + K_e F_engine + F_incr) / m at the CG, m/s^2
  Eigen::Vector3d omega_dot_body;       // rad/s^2
  Eigen::Vector3d aero_force_body;      // baseline + increment, N
  Eigen::Vector3d aero_moment_body;     // about the CG, N m
  Eigen::Vector3d engine_force_body;    // unscaled (K_e = 1), N
  Eigen::Vector3d engine_moment_body;   // unscaled, about the CG, N m
  Eigen::Matrix<double, 6, 1> aero_coefficients_body;  // CX CY CZ Cl Cm Cn, total, body axes
};

// Time derivative of state x (RigidBodyState layout) under inputs u
// (Aircraft::inputs layout, SI).
StateVector StateDerivative(const Aircraft& aircraft, const StateVector& x, const InputVector& u,
                            DynamicsOutputs* outputs = nullptr);

// Partial derivatives of [xdot (12); specific force at the CG (3)] with
// respect to [x (12); u (num_inputs); K_e (1); increment coefficients (6: CX
// CY CZ Cl Cm Cn, body axes, added to the total)].
struct DynamicsJacobian {
  static constexpr int kRows = kStateSize + 3;
  Eigen::MatrixXd matrix;  // kRows x (kStateSize + num_inputs + 7)
  int num_inputs = 0;

  auto d_state() const { return matrix.block(0, 0, kStateSize, kStateSize); }
  auto d_inputs() const { return matrix.block(0, kStateSize, kStateSize, num_inputs); }
  auto d_engine_scale() const { return matrix.block(0, kStateSize + num_inputs, kStateSize, 1); }
  auto d_increment() const { return matrix.block(0, kStateSize + num_inputs + 1, kStateSize, 6); }
  // Rows of the specific force at the CG, all columns.
  auto specific_force_rows() const { return matrix.bottomRows(3); }
};

StateVector StateDerivativeWithJacobian(const Aircraft& aircraft, const StateVector& x,
                                        const InputVector& u, DynamicsJacobian* jacobian,
                                        DynamicsOutputs* outputs = nullptr);

// An increment the caller evaluates itself at each point, in place of the
// aircraft's bound one: the filter's spline increment, whose parameter
// gradients come from the same evaluation (one evaluation per point instead
// of two).
// Flight variables as a bit mask, bit j for FlightVariable j.
using FlightColumns = uint32_t;
inline constexpr FlightColumns kAllFlightColumns = (FlightColumns{1} << kFlightVariableCount) - 1;
inline constexpr FlightColumns FlightColumn(FlightVariable v) {
  return FlightColumns{1} << static_cast<int>(v);
}

class PointIncrement {
 public:
  virtual ~PointIncrement() = default;
  // Body-axis increment coefficients (CX CY CZ Cl Cm Cn) at the flight
  // condition and inputs, and their derivatives with respect to the flight
  // variables (columns by FlightVariable).
  virtual void Evaluate(const FlightCondition<double>& fc, const InputVector& u,
                        Eigen::Matrix<double, 6, 1>* coefficients,
                        Eigen::Matrix<double, 6, kFlightVariableCount>* d_flight) = 0;
  // The columns of d_flight Evaluate may make other than +0 (it sets the
  // others to +0): the state Jacobian's chain to the state visits these
  // alone.
  virtual FlightColumns flight_columns() const { return kAllFlightColumns; }
};

// The same Jacobian without its input columns (left zero), for filters that
// propagate state sensitivities, in closed form (equations_of_motion_jacobian.cc):
// the flight condition's d fc / d x by hand, each bound model's own input
// Jacobian chained onto it, the rigid-body terms differentiated one by one;
// the K_e and increment-coefficient columns too, since force and moment are
// linear in both. Every other entry equals StateDerivativeWithJacobian's (its
// Jet form is the reference the tests hold this to). With `increment`, that
// replaces aircraft.increment.
StateVector StateDerivativeWithStateJacobian(const Aircraft& aircraft, const StateVector& x,
                                             const InputVector& u, DynamicsJacobian* jacobian,
                                             DynamicsOutputs* outputs = nullptr,
                                             PointIncrement* increment = nullptr);

// The same entries in fixed-size blocks, no heap and no input columns: what
// the simple filter propagates at every stage point. Rows [xdot (12);
// specific force (3)] as in DynamicsJacobian.
struct StateJacobian {
  Eigen::Matrix<double, kStateSize, kStateSize> d_state;             // d xdot / d x
  Eigen::Matrix<double, 3, kStateSize> d_specific_force;             // d specific force / d x
  Eigen::Matrix<double, DynamicsJacobian::kRows, 1> d_engine_scale;  // per unit K_e
  // Per unit CX .. Cn (body). The coefficients move force and moment only,
  // so only the rows of u v w, p q r and the specific force are non-zero
  // (those of the Euler angles and the position are +0).
  Eigen::Matrix<double, DynamicsJacobian::kRows, 6> d_increment;
};
StateVector StateDerivativeWithStateJacobian(const Aircraft& aircraft, const StateVector& x,
                                             const InputVector& u, StateJacobian* jacobian,
                                             DynamicsOutputs* outputs = nullptr,
                                             PointIncrement* increment = nullptr);

}  // namespace aeroid
