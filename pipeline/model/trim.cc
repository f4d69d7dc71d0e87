// The trim solver: a small dense Levenberg-Marquardt on the trim residuals,
// with the exact Jacobian from the equations of motion chained through the
// trim parametrisation (itself differentiated by Jets).
#include "model/trim.h"

#include <cmath>
#include <sstream>

#include <ceres/jet.h>
#include <fmt/format.h>
#include <Eigen/Dense>

#include "core/error.h"
#include "core/units.h"

namespace aeroid {

bool TrimOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(altitude_m >= -500.0 && altitude_m <= 30000.0))
    return fail("altitude_m must be in [-500, 30000] m");
  if (!(airspeed_mps > 0.0 && airspeed_mps < 1000.0))
    return fail("airspeed_mps must be in (0, 1000) m/s");
  if (!(std::abs(turn_rate_rad_s) <= 0.5)) return fail("turn_rate_rad_s must be in [-0.5, 0.5]");
  if (!(std::abs(sideslip_rad) <= 0.5)) return fail("sideslip_rad must be in [-0.5, 0.5]");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(tolerance > 0.0)) return fail("tolerance must be > 0");
  return true;
}

namespace {

// Unknowns, in this order (beta only when solved for).
enum Unknown { kAlpha, kPhi, kTheta, kElevator, kAileron, kRudder, kPower, kBeta, kMaxUnknowns };

struct Problem {
  const Aircraft* aircraft;
  const TrimOptions* options;
  bool solve_beta;
  int n;               // unknowns = residuals
  int channel[4];      // input indices of elevator, aileron, rudder, power
  InputVector u_base;  // inputs not trimmed
};

// State from the unknowns (templated so that Jets give dx/dz).
template <typename T>
void StateFromUnknowns(const Problem& pr, const T* z, T* x) {
  using std::cos;
  using std::sin;
  const TrimOptions& o = *pr.options;
  const T beta = pr.solve_beta ? z[kBeta] : T(o.sideslip_rad);
  const T phi = z[kPhi], theta = z[kTheta];
  Eigen::Matrix<T, 3, 1> vel = VelocityFromAirAngles(T(o.airspeed_mps), z[kAlpha], beta);
  vel += BodyFromNed(phi, theta, T(0.0)) * pr.aircraft->wind_ned.cast<T>();
  const double psidot = o.turn_rate_rad_s;
  const T omega[3] = {-psidot * sin(theta), psidot * sin(phi) * cos(theta),
                      psidot * cos(phi) * cos(theta)};
  for (int i = 0; i < 3; ++i) {
    x[kStateU + i] = vel[i];
    x[kStateP + i] = omega[i];
  }
  x[kStatePhi] = phi;
  x[kStateTheta] = theta;
  x[kStatePsi] = T(0.0);
  x[kStateNorth] = T(0.0);
  x[kStateEast] = T(0.0);
  x[kStateDown] = T(-o.altitude_m);
}

InputVector InputsFromUnknowns(const Problem& pr, const Eigen::VectorXd& z) {
  InputVector u = pr.u_base;
  for (int k = 0; k < 4; ++k) u[pr.channel[k]] = z[kElevator + k];
  return u;
}

// Residuals r(z) and, if jac is given, dr/dz.
Eigen::VectorXd Residuals(const Problem& pr, const Eigen::VectorXd& z, Eigen::MatrixXd* jac,
                          DynamicsOutputs* outputs = nullptr) {
  using J = ceres::Jet<double, kMaxUnknowns>;
  std::array<J, kMaxUnknowns> zj;
  for (int i = 0; i < pr.n; ++i) zj[i] = J(z[i], i);
  std::array<J, kStateSize> xj;
  StateFromUnknowns(pr, zj.data(), xj.data());
  StateVector x;
  Eigen::Matrix<double, kStateSize, Eigen::Dynamic> dx_dz(kStateSize, pr.n);
  for (int i = 0; i < kStateSize; ++i) {
    x[i] = xj[i].a;
    dx_dz.row(i) = xj[i].v.head(pr.n).transpose();
  }
  const InputVector u = InputsFromUnknowns(pr, z);
  // Rows of xdot (and the specific force) that the residuals take.
  Eigen::VectorXd r(pr.n);
  const int rows[7] = {kStateU, kStateV, kStateW, kStateP, kStateQ, kStateR, kStateDown};
  if (!jac) {
    DynamicsOutputs o;
    const StateVector xdot = StateDerivative(*pr.aircraft, x, u, &o);
    for (int i = 0; i < 7; ++i) r[i] = xdot[rows[i]];
    r[6] = -r[6];
    if (pr.solve_beta) r[7] = o.specific_force_body.y();
    if (outputs) *outputs = o;
    return r;
  }
  DynamicsJacobian dj;
  DynamicsOutputs o;
  const StateVector xdot = StateDerivativeWithJacobian(*pr.aircraft, x, u, &dj, &o);
  if (outputs) *outputs = o;
  const int nu = pr.aircraft->num_inputs();
  jac->setZero(pr.n, pr.n);
  auto fill = [&](int ri, int row, double sign) {
    const auto d_x = dj.matrix.block(row, 0, 1, kStateSize);
    jac->row(ri) = sign * d_x * dx_dz;
    for (int k = 0; k < 4; ++k)
      (*jac)(ri, kElevator + k) += sign * dj.matrix(row, kStateSize + pr.channel[k]);
  };
  for (int i = 0; i < 7; ++i) {
    r[i] = (i == 6 ? -1.0 : 1.0) * xdot[rows[i]];
    fill(i, rows[i], i == 6 ? -1.0 : 1.0);
  }
  if (pr.solve_beta) {
    r[7] = o.specific_force_body.y();
    fill(7, kStateSize + 1, 1.0);
  }
  (void)nu;
  return r;
}

int RequireInput(const Aircraft& ac, const std::string& channel, const char* role) {
  const int i = ac.InputIndex(channel);
  if (i < 0) {
    throw InputError(ac.source.empty() ? ac.name : ac.source,
                     std::string("the trim ") + role + " channel '" + channel +
                         "' is not an input of the aircraft",
                     "Name one of its input channels in the trim options");
  }
  return i;
}

}  // namespace

TrimResult Trim(const Aircraft& aircraft, const TrimOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("trim options", error);
  Problem pr;
  pr.aircraft = &aircraft;
  pr.options = &options;
  pr.solve_beta = options.coordinated && options.turn_rate_rad_s != 0.0;
  pr.n = pr.solve_beta ? 8 : 7;
  pr.channel[0] = RequireInput(aircraft, options.elevator, "elevator");
  pr.channel[1] = RequireInput(aircraft, options.aileron, "aileron");
  pr.channel[2] = RequireInput(aircraft, options.rudder, "rudder");
  pr.channel[3] = RequireInput(aircraft, options.power, "power");
  pr.u_base = aircraft.DefaultInputs();

  Eigen::VectorXd z = Eigen::VectorXd::Zero(pr.n);
  z[kAlpha] = options.initial_alpha_rad;
  z[kTheta] = options.initial_alpha_rad;
  z[kPhi] = std::atan(options.airspeed_mps * options.turn_rate_rad_s / aircraft.gravity_mps2);
  for (int k = 0; k < 3; ++k) z[kElevator + k] = pr.u_base[pr.channel[k]];
  z[kPower] = options.initial_power;

  TrimResult result;
  Eigen::MatrixXd jac;
  Eigen::VectorXd r = Residuals(pr, z, &jac);
  double cost = 0.5 * r.squaredNorm();
  double lambda = 1e-3;
  int it = 0;
  for (; it < options.max_iterations && r.cwiseAbs().maxCoeff() > options.tolerance; ++it) {
    const Eigen::MatrixXd jtj = jac.transpose() * jac;
    const Eigen::VectorXd g = jac.transpose() * r;
    bool stepped = false;
    for (int tries = 0; tries < 30 && !stepped; ++tries) {
      Eigen::MatrixXd a = jtj;
      a.diagonal() += lambda * jtj.diagonal().cwiseMax(1e-12);
      const Eigen::VectorXd step = a.ldlt().solve(-g);
      const Eigen::VectorXd z_new = z + step;
      const Eigen::VectorXd r_new = Residuals(pr, z_new, nullptr);
      const double cost_new = 0.5 * r_new.squaredNorm();
      if (std::isfinite(cost_new) && cost_new < cost) {
        z = z_new;
        lambda = std::max(lambda / 10.0, 1e-12);
        stepped = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!stepped) break;
    r = Residuals(pr, z, &jac);
    cost = 0.5 * r.squaredNorm();
  }
  DynamicsOutputs outputs;
  r = Residuals(pr, z, nullptr, &outputs);
  result.iterations = it;
  result.max_residual = r.cwiseAbs().maxCoeff();
  result.converged = result.max_residual <= options.tolerance;
  result.message =
      result.converged ? "converged" : "did not converge: no trim found near the start";
  std::array<double, kStateSize> x;
  StateFromUnknowns(pr, z.data(), x.data());
  result.state = RigidBodyState::FromVector(Eigen::Map<const StateVector>(x.data()));
  result.inputs = InputsFromUnknowns(pr, z);
  result.state_derivative = StateDerivative(aircraft, result.state.ToVector(), result.inputs);
  result.outputs = outputs;
  result.alpha = z[kAlpha];
  result.beta = pr.solve_beta ? z[kBeta] : options.sideslip_rad;
  result.phi = z[kPhi];
  result.theta = z[kTheta];
  for (int k = 0; k < 4; ++k) {
    const int i = pr.channel[k];
    if (result.inputs[i] < aircraft.input_min[i] || result.inputs[i] > aircraft.input_max[i]) {
      result.within_limits = false;
      result.message += fmt::format("; {} = {:.6g} is outside [{:.6g}, {:.6g}]", aircraft.inputs[i],
                                    result.inputs[i], aircraft.input_min[i], aircraft.input_max[i]);
    }
  }
  return result;
}

std::string TrimResult::BriefReport(const Aircraft& aircraft) const {
  std::ostringstream s;
  const FlightCondition<double>& fc = outputs.flight_condition;
  s << fmt::format("Trim of {}: {} after {} iterations, max residual {:.3g}\n", aircraft.name,
                   message, iterations, max_residual);
  s << fmt::format("  altitude {:.1f} m, airspeed {:.3f} m/s, Mach {:.4f}, qbar {:.1f} Pa\n",
                   state.altitude(), fc[FlightVariable::kAirspeed], fc[FlightVariable::kMach],
                   fc[FlightVariable::kQbar]);
  s << fmt::format("  alpha {:.4f} deg, beta {:.4f} deg, phi {:.4f} deg, theta {:.4f} deg\n",
                   alpha / kDegToRad, beta / kDegToRad, phi / kDegToRad, theta / kDegToRad);
  s << fmt::format("  p {:.5f} q {:.5f} r {:.5f} rad/s\n", state.omega_body.x(),
                   state.omega_body.y(), state.omega_body.z());
  for (int i = 0; i < aircraft.num_inputs(); ++i) {
    const bool angle = aircraft.inputs[i].rfind("delta_", 0) == 0;
    s << fmt::format("  {} = {:.6g}{}\n", aircraft.inputs[i],
                     angle ? inputs[i] / kDegToRad : inputs[i], angle ? " deg" : "");
  }
  s << fmt::format("  specific force at CG {:.4f} {:.4f} {:.4f} m/s^2 (load factor {:.4f})\n",
                   outputs.specific_force_body.x(), outputs.specific_force_body.y(),
                   outputs.specific_force_body.z(),
                   -outputs.specific_force_body.z() / aircraft.gravity_mps2);
  return s.str();
}

}  // namespace aeroid
