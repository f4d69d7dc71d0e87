// Flying a test-block maneuver through the truth aircraft (see synthetic_flight.h).
#include "stages/synthetic_flight.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"
#include "core/units.h"
#include "model/equations_of_motion.h"
#include "model/frames.h"
#include "model/integrator.h"
#include "model/sensor_model.h"
#include "model/trim.h"

namespace aeroid {
namespace {

// Loop bandwidths (rad/s) of the pilot/stabiliser model: light, so the
// excited axis answers to the pilot's input, not to the loop.
constexpr double kAttitudeBandwidth = 1.0;  // theta, phi, beta -> rate command
constexpr double kRateBandwidth = 4.0;      // rate command -> angular acceleration
constexpr double kYawDamping = 1.5;
constexpr double kSurfaceLimit = 30.0 * kDegToRad;

struct Effectiveness {
  double pdot_per_da = 0.0, qdot_per_de = 0.0, rdot_per_dr = 0.0;
};

double SafeDivide(double num, double den) { return std::abs(den) > 1e-9 ? num / den : 0.0; }

// One recorded sample of the true sensor readings.
struct SampleBuffers {
  std::vector<double> t, airspeed, alpha, beta, p, q, r, phi, theta, psi, ax, ay, az, altitude,
      mach, qbar, temperature, de, da, dr, dsb, pla;
};

// v at `at` from the fine history: cubic Lagrange through the four samples
// around it (linear at the ends), so that the truth's delayed air data err
// far less than any estimator's reading of them between data samples.
double Interpolate(const std::vector<double>& t, const std::vector<double>& v, double at) {
  if (at <= t.front()) return v.front();
  auto it = std::upper_bound(t.begin(), t.end(), at);
  if (it == t.end()) return v.back();
  const size_t i = it - t.begin();
  if (i >= 2 && i + 1 < t.size()) {
    double sum = 0.0;
    for (size_t j = i - 2; j <= i + 1; ++j) {
      double w = 1.0;
      for (size_t m = i - 2; m <= i + 1; ++m)
        if (m != j) w *= (at - t[m]) / (t[j] - t[m]);
      sum += w * v[j];
    }
    return sum;
  }
  const double f = (at - t[i - 1]) / (t[i] - t[i - 1]);
  return v[i - 1] + f * (v[i] - v[i - 1]);
}

}  // namespace

FlownManeuver FlyManeuver(const Aircraft& truth, const ManeuverRecipe& recipe, double altitude_m,
                          double airspeed_mps, const SensorGeometry& sensors,
                          const FlightSettings& settings, uint64_t seed) {
  const int i_de = truth.InputIndex("delta_e"), i_da = truth.InputIndex("delta_a"),
            i_dr = truth.InputIndex("delta_r"), i_pla = truth.InputIndex("power_lever"),
            i_sb = truth.InputIndex("delta_sb");
  if (i_de < 0 || i_da < 0 || i_dr < 0)
    throw InputError(truth.source, "the aircraft has no delta_e, delta_a or delta_r input",
                     "Bind the baseline's elevator, aileron and rudder to those channels");

  TrimOptions request;
  request.altitude_m = altitude_m;
  request.airspeed_mps = airspeed_mps;
  if (i_pla < 0 && truth.InputIndex("thrust") >= 0) request.power = "thrust";
  TrimResult trim = Trim(truth, request);
  if (!trim.converged || !trim.within_limits)
    throw InputError(truth.source,
                     fmt::format("cannot trim at {:.0f} m, {:.1f} m/s: {}", altitude_m,
                                 airspeed_mps, trim.message),
                     "Choose a flight condition inside the aircraft's envelope");
  StateVector x = trim.state.ToVector();
  const InputVector u_trim = trim.inputs;

  DynamicsJacobian jac;
  StateDerivativeWithJacobian(truth, x, u_trim, &jac);
  Effectiveness eff;
  eff.pdot_per_da = jac.d_inputs()(kStateP, i_da);
  eff.qdot_per_de = jac.d_inputs()(kStateQ, i_de);
  eff.rdot_per_dr = jac.d_inputs()(kStateR, i_dr);

  FlownManeuver out;
  out.trim_alpha = std::atan2(x[kStateW], x[kStateU]);
  out.trim_delta_e = u_trim[i_de];
  out.trim_power = i_pla >= 0 ? u_trim[i_pla] : 0.0;
  const double theta_trim = x[kStateTheta];

  const double dt_out = 1.0 / settings.output_rate_hz;
  const double dt = dt_out / settings.substeps;
  const int n_out = static_cast<int>(std::floor(recipe.duration_s * settings.output_rate_hz)) + 1;
  DrydenTurbulence gusts(settings.turbulence, airspeed_mps, altitude_m, dt, seed);
  Aircraft ac = truth;  // the wind carries the gusts, step by step

  // Control law: loops plus the pilot's open-loop inputs, on top of trim.
  auto controls = [&](double t, const StateVector& s, const DynamicsOutputs& o) {
    InputVector u = u_trim;
    const ManeuverRecipe& m = recipe;
    const double alpha = o.flight_condition[FlightVariable::kAlpha];
    const double beta = o.flight_condition[FlightVariable::kBeta];
    double qdot_cmd = 0.0, pdot_cmd = 0.0, rdot_cmd = 0.0;
    // Pitch rate of a steady banked turn, fed forward so that the loops hold
    // altitude in a bank: q = g sin(phi) tan(phi) / V.
    const double phi = std::clamp(s[kStatePhi], -1.4, 1.4);
    const double q_turn = kStandardGravity * std::sin(phi) * std::tan(phi) / airspeed_mps;
    if (m.loops.hold_pitch) {
      const double q_cmd =
          q_turn + kAttitudeBandwidth * (theta_trim + m.pitch_cmd.Value(t) - s[kStateTheta]);
      qdot_cmd = kRateBandwidth * (q_cmd - s[kStateQ]);
    } else if (m.loops.hold_alpha) {
      double target = out.trim_alpha + m.alpha_cmd.Value(t);
      const double nz = -o.specific_force_body.z() / kStandardGravity;
      if (nz > settings.nz_max) target = std::min(target, alpha);
      const double q_cmd = q_turn + 2.0 * kAttitudeBandwidth * (target - alpha);
      qdot_cmd = kRateBandwidth * (q_cmd - s[kStateQ]);
    } else {
      qdot_cmd = -0.5 * kRateBandwidth * s[kStateQ];  // light pitch damping only
    }
    if (m.loops.hold_bank) {
      const double p_cmd = kAttitudeBandwidth * (m.bank_cmd.Value(t) - s[kStatePhi]);
      pdot_cmd = kRateBandwidth * (p_cmd - s[kStateP]);
    }
    if (m.loops.hold_sideslip) {
      const double r_cmd = -kAttitudeBandwidth * (m.sideslip_cmd.Value(t) - beta);
      rdot_cmd = kRateBandwidth * (r_cmd - s[kStateR]);
    } else if (m.loops.yaw_damper) {
      rdot_cmd = -kYawDamping * s[kStateR];
    }
    u[i_de] += SafeDivide(qdot_cmd, eff.qdot_per_de) + m.delta_e.Value(t);
    u[i_da] += SafeDivide(pdot_cmd, eff.pdot_per_da) + m.delta_a.Value(t);
    u[i_dr] += SafeDivide(rdot_cmd, eff.rdot_per_dr) + m.delta_r.Value(t);
    for (int i : {i_de, i_da, i_dr}) u[i] = std::clamp(u[i], -kSurfaceLimit, kSurfaceLimit);
    if (i_pla >= 0 && m.power_target >= 0) {
      const double blend = std::clamp(m.power_lever.Value(t), 0.0, 1.0);
      u[i_pla] = (1 - blend) * u_trim[i_pla] + blend * m.power_target;
    }
    if (i_sb >= 0) u[i_sb] = m.delta_sb.Value(t);
    return u;
  };

  // Fine-grid air data at the sensors, for the time-delayed samples.
  std::vector<double> fine_t, fine_v, fine_a, fine_b;
  SampleBuffers b;
  double t = 0.0;
  DynamicsOutputs o;
  StateDerivative(ac, x, u_trim, &o);
  // The surfaces follow their commands through the actuators: per substep,
  // the exact response of the first-order lag to a held command, rate-limited.
  const std::vector<int> surfaces = [&] {
    std::vector<int> s = {i_de, i_da, i_dr};
    if (i_sb >= 0) s.push_back(i_sb);
    return s;
  }();
  const double lag = settings.actuator_time_constant_s > 0.0
                         ? 1.0 - std::exp(-dt / settings.actuator_time_constant_s)
                         : 1.0;
  auto actuate = [&](const InputVector& command, const InputVector& previous) {
    InputVector next = command;
    const double max_step = settings.actuator_rate_limit_radps * dt;
    for (int i : surfaces)
      next[i] = previous[i] +
                std::clamp(lag * (command[i] - previous[i]), -max_step, max_step);
    return next;
  };
  InputVector u = actuate(controls(0.0, x, o), u_trim);
  for (int k = 0; k < n_out; ++k) {
    // Record sample k at time t (state x, inputs u, outputs o are at t).
    auto record_fine = [&] {
      const Eigen::Vector3d omega = x.segment<3>(kStateP);
      auto va =
          AirDataAtSensor<double>(o.flight_condition.vel_air_body, omega, sensors.airspeed_probe);
      auto aa = AirDataAtSensor<double>(o.flight_condition.vel_air_body, omega, sensors.alpha_vane);
      auto ab = AirDataAtSensor<double>(o.flight_condition.vel_air_body, omega, sensors.beta_vane);
      fine_t.push_back(t);
      fine_v.push_back(va.airspeed);
      fine_a.push_back(aa.alpha);
      fine_b.push_back(ab.beta);
    };
    if (k == 0) record_fine();
    const double td = t - sensors.air_data_delay_s;
    b.t.push_back(t);
    b.airspeed.push_back(Interpolate(fine_t, fine_v, td));
    b.alpha.push_back(Interpolate(fine_t, fine_a, td));
    b.beta.push_back(Interpolate(fine_t, fine_b, td));
    b.p.push_back(x[kStateP]), b.q.push_back(x[kStateQ]), b.r.push_back(x[kStateR]);
    b.phi.push_back(x[kStatePhi]), b.theta.push_back(x[kStateTheta]), b.psi.push_back(x[kStatePsi]);
    const Eigen::Vector3d f_acc = SpecificForceAtSensor<double>(
        o.specific_force_body, x.segment<3>(kStateP), o.omega_dot_body, sensors.accelerometer);
    b.ax.push_back(f_acc.x()), b.ay.push_back(f_acc.y()), b.az.push_back(f_acc.z());
    b.altitude.push_back(-x[kStateDown]);
    b.mach.push_back(o.flight_condition[FlightVariable::kMach]);
    b.qbar.push_back(o.flight_condition[FlightVariable::kQbar]);
    b.temperature.push_back(o.flight_condition[FlightVariable::kTemperature]);
    b.de.push_back(u[i_de]), b.da.push_back(u[i_da]), b.dr.push_back(u[i_dr]);
    b.dsb.push_back(i_sb >= 0 ? u[i_sb] : 0.0);
    b.pla.push_back(i_pla >= 0 ? u[i_pla] : 0.0);
    if (k + 1 == n_out) break;

    // Envelope guard.
    const double alpha = o.flight_condition[FlightVariable::kAlpha];
    std::string why;
    if (!x.allFinite())
      why = "the simulation diverged";
    else if (std::abs(alpha) > settings.alpha_limit_rad)
      why = fmt::format("angle of attack reached {:.1f} deg", alpha / kDegToRad);
    else if (std::abs(x[kStatePhi]) > settings.bank_limit_rad)
      why = "bank angle beyond the limit";
    else if (-x[kStateDown] < settings.min_altitude_m)
      why = "below the minimum altitude";
    if (!why.empty()) {
      out.ended_early = true;
      out.end_reason = fmt::format("ended at {:.1f} s: {}", t, why);
      break;
    }

    for (int s = 0; s < settings.substeps; ++s) {
      const Eigen::Vector3d gust_body =
          settings.turbulence_on ? gusts.Next() : Eigen::Vector3d::Zero();
      const Eigen::Matrix3d r = BodyFromNed(x[kStatePhi], x[kStateTheta], x[kStatePsi]);
      ac.wind_ned = truth.wind_ned + r.transpose() * gust_body;
      const InputVector u_next = actuate(controls(t + dt, x, o), u);
      x = Rk4Step(ac, x, u, u_next, dt);
      t += dt;
      u = u_next;
      StateDerivative(ac, x, u, &o);
      record_fine();
    }
  }
  auto vec = [](const std::vector<double>& v) {
    return Eigen::Map<const Eigen::VectorXd>(v.data(), v.size()).eval();
  };
  out.truth = {{"time", vec(b.t)},
               {"airspeed", vec(b.airspeed)},
               {"alpha", vec(b.alpha)},
               {"beta", vec(b.beta)},
               {"p", vec(b.p)},
               {"q", vec(b.q)},
               {"r", vec(b.r)},
               {"phi", vec(b.phi)},
               {"theta", vec(b.theta)},
               {"psi", vec(b.psi)},
               {"ax", vec(b.ax)},
               {"ay", vec(b.ay)},
               {"az", vec(b.az)},
               {"altitude", vec(b.altitude)},
               {"mach", vec(b.mach)},
               {"qbar", vec(b.qbar)},
               {"temperature", vec(b.temperature)},
               {"delta_e", vec(b.de)},
               {"delta_a", vec(b.da)},
               {"delta_r", vec(b.dr)},
               {"delta_sb", vec(b.dsb)},
               {"power_lever", vec(b.pla)}};
  return out;
}

}  // namespace aeroid
