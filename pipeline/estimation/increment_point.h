// The identified increment evaluated once per point of the simple filter:
// the body-axis coefficients and their flight-variable Jacobian for the
// closed-form state Jacobian of the equations of motion, and, from the same
// evaluation, the parameter gradients the filter's sensitivities need (it
// used to evaluate the increment a second time for them).
//
//   IncrementAtPoint point(ac, model, theta);
//   StateDerivativeWithStateJacobian(ac, x, u, &jac, &dyn, &point);
//   point.evaluation().d_coefficient_d_parameter;   // at (x, u)
//   point.rotation();                                // BodyFromCoefficients(alpha) there
#pragma once

#include <span>
#include <utility>
#include <vector>

#include "model/equations_of_motion.h"
#include "model/increment_forces.h"
#include "model/increment_model.h"

namespace aeroid {

class IncrementAtPoint final : public PointIncrement {
 public:
  // `model` and `theta` must outlive this; control variables are read from
  // the inputs of `aircraft` of the same name (absent ones stay 0), as
  // IncrementVariablesAt reads them.
  IncrementAtPoint(const Aircraft& aircraft, const IncrementModel& model,
                   std::span<const double> theta);

  void Evaluate(const FlightCondition<double>& fc, const InputVector& u,
                Eigen::Matrix<double, 6, 1>* coefficients,
                Eigen::Matrix<double, 6, kFlightVariableCount>* d_flight) override;

  // Of the last Evaluate.
  const IncrementEvaluation& evaluation() const { return eval_; }
  const CoefficientRotation& rotation() const { return rotation_; }
  // The flight variables the used variables move (the chain rule's targets
  // in Evaluate) and alpha (the rotation's own turn).
  FlightColumns flight_columns() const override { return flight_columns_; }

 private:
  const IncrementModel& model_;
  std::span<const double> theta_;
  std::vector<std::pair<IncrementVariable, int>> controls_;  // variable, input index
  // The variables some term reads (spline inputs, multiplier factors) and the
  // coefficients some term adds to: the only non-zeros of the evaluation's
  // variable Jacobian.
  std::vector<IncrementVariable> used_variables_;
  std::vector<int> used_coefficients_;
  FlightColumns flight_columns_ = 0;
  IncrementEvaluation eval_;
  CoefficientRotation rotation_;
};

}  // namespace aeroid
