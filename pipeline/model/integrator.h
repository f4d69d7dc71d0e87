// Fixed-step propagation of the 12-element rigid-body state: the explicit
// Euler step of the paper's filter prediction (one derivative evaluation per
// sample) and classical fourth-order Runge-Kutta for simulation.
//
//   StateVector x1 = EulerStep(f16, x0, u0, 0.05);
//   StateVector x1 = Rk4Step(f16, x0, u0, u1, 0.05);   // inputs linear over the step
//
// The generic forms take any derivative f(t, x) -> xdot of a fixed-size
// vector, which is how the closed-form tests drive them.
#pragma once

#include <Eigen/Core>

#include "model/aircraft.h"
#include "model/rigid_body_state.h"

namespace aeroid {

// x(t + dt) = x + dt f(t, x).
template <typename Vector, typename Derivative>
Vector EulerStep(const Derivative& f, double t, const Vector& x, double dt) {
  return x + dt * f(t, x);
}

// Classical RK4: four evaluations, local error O(dt^5).
template <typename Vector, typename Derivative>
Vector Rk4Step(const Derivative& f, double t, const Vector& x, double dt) {
  const Vector k1 = f(t, x);
  const Vector k2 = f(t + 0.5 * dt, Vector(x + 0.5 * dt * k1));
  const Vector k3 = f(t + 0.5 * dt, Vector(x + 0.5 * dt * k2));
  const Vector k4 = f(t + dt, Vector(x + dt * k3));
  return x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// One Euler step of the aircraft with the inputs u held over the step.
StateVector EulerStep(const Aircraft& aircraft, const StateVector& x, const InputVector& u,
                      double dt);

// One RK4 step with the inputs varying linearly from u0 (start) to u1 (end of
// the step), as sampled inputs are between two samples.
StateVector Rk4Step(const Aircraft& aircraft, const StateVector& x, const InputVector& u0,
                    const InputVector& u1, double dt);

}  // namespace aeroid
