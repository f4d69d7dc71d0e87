// Binds an IncrementModel with one parameter vector into an Aircraft as its
// `increment` (body-axis coefficients CX CY CZ Cl Cm Cn), so the equations of
// motion (model/equations_of_motion.h) add it to the baseline and carry its
// exact derivatives with respect to the flight variables and controls.
//
//   Aircraft truth = WithIncrement(aircraft, model, theta);   // copies theta
//   StateVector xdot = StateDerivative(truth, x, u);
//
// The model's spline inputs and multipliers become model inputs bound by
// name: alpha, beta, mach, qbar, airspeed, p, q, r to the flight condition,
// controls (delta_e, ...) to the aircraft's input channels (added, default 0,
// when the aircraft has none). Derived variables (p_hat, ..., v_ratio) are
// computed inside from p, q, r and airspeed.
#pragma once

#include <span>

#include "model/aircraft.h"
#include "model/increment_model.h"

namespace aeroid {

// `model` must outlive the returned aircraft (it is referenced, not copied).
Aircraft WithIncrement(const Aircraft& aircraft, const IncrementModel& model,
                       std::span<const double> theta);

// The increment variables (SI) at a flight condition and inputs, derived ones
// filled: what the bound model sees.
IncrementVariables IncrementVariablesAt(const Aircraft& aircraft, const IncrementModel& model,
                                        const FlightCondition<double>& fc, const InputVector& u);

}  // namespace aeroid
