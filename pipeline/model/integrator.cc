// Aircraft forms of the fixed-step integrators (model/integrator.h).
#include "model/integrator.h"

#include "model/equations_of_motion.h"

namespace aeroid {

StateVector EulerStep(const Aircraft& aircraft, const StateVector& x, const InputVector& u,
                      double dt) {
  return x + dt * StateDerivative(aircraft, x, u);
}

StateVector Rk4Step(const Aircraft& aircraft, const StateVector& x, const InputVector& u0,
                    const InputVector& u1, double dt) {
  const InputVector u_mid = 0.5 * (u0 + u1);
  const StateVector k1 = StateDerivative(aircraft, x, u0);
  const StateVector k2 = StateDerivative(aircraft, x + 0.5 * dt * k1, u_mid);
  const StateVector k3 = StateDerivative(aircraft, x + 0.5 * dt * k2, u_mid);
  const StateVector k4 = StateDerivative(aircraft, x + dt * k3, u1);
  return x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace aeroid
