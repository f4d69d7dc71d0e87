// The 6-DOF equations' state Jacobian in closed form (StateDerivativeWithStateJacobian):
// d fc / d x of the flight condition by hand, each bound model's own
// d outputs / d inputs chained onto it once (6 x flight variables, then one
// product with d fc / d x), and the rigid-body equations differentiated term
// by term. It replaces 12-lane forward-mode autodiff (ceres::Jet), which
// carried 12 tangents through every operation of the models' bindings;
// StateDerivativeWithJacobian keeps the Jet form as the independent
// reference (tests/model/equations_of_motion_jacobian_test.cc).
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "core/error.h"
#include "model/equations_of_motion.h"
#include "model/frames.h"

namespace aeroid {
namespace {

constexpr int kMaxModelInputs = 256;
constexpr int kMaxModelOutputs = 1024;
using FlightJacobian = Eigen::Matrix<double, kFlightVariableCount, kStateSize>;  // d fc / d x
using Row = Eigen::Matrix<double, 1, kStateSize>;
using Block3 = Eigen::Matrix<double, 3, kStateSize>;
constexpr int Fv(FlightVariable v) { return static_cast<int>(v); }

// Small fixed matrices are filled entry by entry: Eigen's comma
// initializer cost several times the stores at every stage point.
// Sets the 3 x 3 `m` from its entries, row by row.
inline void SetRows(Eigen::Matrix3d* m, double a00, double a01, double a02, double a10, double a11,
                    double a12, double a20, double a21, double a22) {
  Eigen::Matrix3d& r = *m;
  r(0, 0) = a00, r(0, 1) = a01, r(0, 2) = a02;
  r(1, 0) = a10, r(1, 1) = a11, r(1, 2) = a12;
  r(2, 0) = a20, r(2, 1) = a21, r(2, 2) = a22;
}

Eigen::Matrix3d Cross(const Eigen::Vector3d& a) {  // [a]x: [a]x b = a x b
  Eigen::Matrix3d m;
  SetRows(&m, 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0);
  return m;
}

// d / d z (geometric altitude) of the 1976 atmosphere's temperature,
// pressure, density and speed of sound at `atm` (the values at z), with the
// temperature held at a measurement when `measured_temperature` (then the
// offset follows the standard temperature exactly and T does not move).
struct AtmosphereRates {
  double temperature = 0.0, pressure = 0.0, density = 0.0, speed_of_sound = 0.0;
};
AtmosphereRates AtmosphereAltitudeRates(double z, const FlightCondition<double>& fc,
                                        bool measured_temperature) {
  AtmosphereRates r;
  if (z < kAtmosphereMinGeometricAltitude || z > kAtmosphereMaxGeometricAltitude) return r;
  const double r0 = kEarthRadiusGeopotential;
  const double h = GeopotentialAltitude(z), dh_dz = r0 * r0 / ((r0 + z) * (r0 + z));
  int i = 0;
  while (i + 1 < 7 && h >= kAtmosphereLayers[i + 1].base_geopotential_m) ++i;
  const AtmosphereLayer& l = kAtmosphereLayers[i];
  const double t_std = l.base_temperature_k + l.lapse_k_per_m * (h - l.base_geopotential_m);
  const double p = fc[FlightVariable::kStaticPressure], t = fc[FlightVariable::kTemperature];
  // Hydrostatic: dp/dH = -g0 p / (R T_std) in both kinds of layer.
  r.pressure = -kAtmosphereG0 / kAtmosphereR * p / t_std * dh_dz;
  r.temperature = measured_temperature ? 0.0 : l.lapse_k_per_m * dh_dz;
  r.density = r.pressure / (kAtmosphereR * t) - p / (kAtmosphereR * t * t) * r.temperature;
  r.speed_of_sound = kAtmosphereGamma * kAtmosphereR * r.temperature /
                     (2.0 * std::sqrt(kAtmosphereGamma * kAtmosphereR * t));
  return r;
}

// Sines and cosines of the Euler angles, computed once per point.
struct EulerTrig {
  double cf, sf, ct, st, cp, sp;
  explicit EulerTrig(const StateVector& x)
      : cf(std::cos(x[kStatePhi])),
        sf(std::sin(x[kStatePhi])),
        ct(std::cos(x[kStateTheta])),
        st(std::sin(x[kStateTheta])),
        cp(std::cos(x[kStatePsi])),
        sp(std::sin(x[kStatePsi])) {}
};

// BodyFromNed (model/frames.h) from the sines already at hand.
Eigen::Matrix3d BodyFromNedOf(const EulerTrig& e) {
  return BodyFromNedFromTrig(e.sf, e.cf, e.st, e.ct, e.sp, e.cp);
}

// d R / d phi, d theta, d psi of BodyFromNed.
std::array<Eigen::Matrix3d, 3> BodyFromNedRates(const EulerTrig& e) {
  const double cf = e.cf, sf = e.sf, ct = e.ct, st = e.st, cp = e.cp, sp = e.sp;
  std::array<Eigen::Matrix3d, 3> d;
  SetRows(&d[0], 0.0, 0.0, 0.0, cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct,
          -sf * st * cp + cf * sp, -sf * st * sp - cf * cp, -sf * ct);
  SetRows(&d[1], -st * cp, -st * sp, -ct, sf * ct * cp, sf * ct * sp, -sf * st, cf * ct * cp,
          cf * ct * sp, -cf * st);
  SetRows(&d[2], -ct * sp, ct * cp, 0.0, -sf * st * sp - cf * cp, sf * st * cp - cf * sp, 0.0,
          -cf * st * sp + sf * cp, cf * st * cp + sf * sp, 0.0);
  return d;
}

// d fc / d x at x (fc its flight condition), the rows of `rows` (those the
// models read and qbar's; the others are left zero).
void FlightConditionStateJacobian(const Aircraft& ac, const EulerTrig& trig,
                                  const FlightCondition<double>& fc, FlightColumns rows,
                                  FlightJacobian* d) {
  d->setZero();
  auto wanted = [&](FlightVariable f) { return (rows & FlightColumn(f)) != 0; };
  // d vel_air_body / d x: identity on u v w, and -dR/d(euler) wind in a
  // wind (the only other columns).
  const bool wind = !ac.wind_ned.isZero();
  Eigen::Matrix3d dva_euler = Eigen::Matrix3d::Zero();
  if (wind) {
    const auto dr = BodyFromNedRates(trig);
    for (int k = 0; k < 3; ++k) dva_euler.col(k) = -dr[k] * ac.wind_ned;
  }
  auto chain = [&](const Eigen::RowVector3d& g) {
    Row out = Row::Zero();
    out.segment<3>(kStateU) = g;
    if (wind) out.segment<3>(kStatePhi) = g * dva_euler;
    return out;
  };
  const Eigen::Vector3d& va = fc.vel_air_body;
  const double v = fc[FlightVariable::kAirspeed];
  const double xz2 = va.x() * va.x() + va.z() * va.z();
  const Eigen::RowVector3d dv_dva = va.transpose() / v;
  const Row dv = chain(dv_dva);
  d->row(Fv(FlightVariable::kAirspeed)) = dv;
  if (wanted(FlightVariable::kAlpha)) {
    const Eigen::RowVector3d dalpha_dva(-va.z() / xz2, 0.0, va.x() / xz2);
    d->row(Fv(FlightVariable::kAlpha)) = chain(dalpha_dva);
  }
  if (wanted(FlightVariable::kBeta)) {
    const double xz = std::sqrt(xz2);
    const Eigen::RowVector3d dbeta_dva =
        Eigen::RowVector3d(-va.y() * va.x(), xz2, -va.y() * va.z()) / (v * v * xz);
    d->row(Fv(FlightVariable::kBeta)) = chain(dbeta_dva);
  }
  const double half_b = ac.geometry.span_m / 2.0, half_c = ac.geometry.chord_m / 2.0;
  const StateIndex rate[3] = {kStateP, kStateQ, kStateR};
  const FlightVariable hat[3] = {FlightVariable::kPHat, FlightVariable::kQHat,
                                 FlightVariable::kRHat};
  const double half_len[3] = {half_b, half_c, half_b};
  for (int k = 0; k < 3; ++k) {
    (*d)(Fv(FlightVariable::kP) + k, rate[k]) = 1.0;
    if (!wanted(hat[k])) continue;
    d->row(Fv(hat[k])) = -fc[hat[k]] / v * dv;
    (*d)(Fv(hat[k]), rate[k]) += half_len[k] / v;
  }
  // Atmosphere: altitude = -down. Its rates only where a row wanted needs
  // them (a held density leaves qbar's without).
  const bool density_held = ac.density_input >= 0 || ac.fixed_density_kg_m3 > 0.0;
  const FlightColumns atmosphere_rows =
      FlightColumn(FlightVariable::kTemperature) | FlightColumn(FlightVariable::kStaticPressure) |
      FlightColumn(FlightVariable::kDensity) | FlightColumn(FlightVariable::kMach) |
      (density_held ? 0 : FlightColumn(FlightVariable::kQbar));
  const double z = fc[FlightVariable::kAltitude];
  const AtmosphereRates atm = (rows & atmosphere_rows) != 0
                                  ? AtmosphereAltitudeRates(z, fc, ac.temperature_input >= 0)
                                  : AtmosphereRates{};
  (*d)(Fv(FlightVariable::kAltitude), kStateDown) = -1.0;
  (*d)(Fv(FlightVariable::kTemperature), kStateDown) = -atm.temperature;
  (*d)(Fv(FlightVariable::kStaticPressure), kStateDown) = -atm.pressure;
  const double rho = fc[FlightVariable::kDensity];
  const double drho_dz = density_held ? 0.0 : atm.density;
  (*d)(Fv(FlightVariable::kDensity), kStateDown) = -drho_dz;
  // Mach = V / a, with a = V / Mach.
  if (wanted(FlightVariable::kMach)) {
    const double a = v / fc[FlightVariable::kMach];
    d->row(Fv(FlightVariable::kMach)) = dv / a;
    (*d)(Fv(FlightVariable::kMach), kStateDown) += v / (a * a) * atm.speed_of_sound;
  }
  d->row(Fv(FlightVariable::kQbar)) = rho * v * dv;
  (*d)(Fv(FlightVariable::kQbar), kStateDown) -= 0.5 * v * v * drho_dz;
}

// Evaluates the wanted outputs of a bound model (out[k] for b.outputs[k]) and
// their derivatives with respect to the flight variables, row k of
// `d_flight`, from the model's own Jacobian and the bindings' scales. Inputs
// bound to input channels or constants do not move with the state. Returns
// the columns of d_flight that may be other than +0 (those of the flight
// variables bound to inputs).
FlightColumns EvaluateBoundWithFlightJacobian(
    const BoundModel& b, const FlightCondition<double>& fc, const InputVector& u, double* out,
    Eigen::Matrix<double, 6, kFlightVariableCount>* d_flight) {
  const int ni = b.model->num_inputs(), no = b.model->num_outputs();
  AEROID_CHECK(ni <= kMaxModelInputs && no <= kMaxModelOutputs);
  std::array<double, kMaxModelInputs> in;
  std::array<double, kMaxModelOutputs> all_out;
  // Only the inputs bound to flight variables move with the state: the
  // model differentiates with respect to those alone (a DAVE-ML model runs
  // its forward mode on that many lanes, not on every input's).
  std::array<int, kMaxModelInputs> wanted;
  int nw = 0;
  for (int i = 0; i < ni; ++i) {
    const InputSource& s = b.sources[i];
    in[i] = s.offset;
    if (s.kind == InputSource::Kind::kFlightVariable) {
      in[i] = s.scale * fc.value[s.index] + s.offset;
      wanted[nw++] = i;
    }
    if (s.kind == InputSource::Kind::kAircraftInput) in[i] = s.scale * u[s.index] + s.offset;
  }
  thread_local std::vector<double> jac;
  jac.resize(static_cast<size_t>(nw) * no);
  b.model->EvaluateWithJacobianOf(in.data(), all_out.data(), wanted.data(), nw, jac.data());
  d_flight->setZero();
  FlightColumns columns = 0;
  for (int q = 0; q < nw; ++q) columns |= FlightColumns{1} << b.sources[wanted[q]].index;
  for (size_t k = 0; k < b.outputs.size(); ++k) {
    const int o = b.outputs[k];
    out[k] = all_out[o];
    for (int q = 0; q < nw; ++q) {
      const InputSource& s = b.sources[wanted[q]];
      const double g = jac[static_cast<size_t>(o) * nw + q];
      if (g != 0.0) (*d_flight)(static_cast<int>(k), s.index) += g * s.scale;
    }
  }
  return columns;
}

// Stability-axis coefficients (CD CY CL Cl_s Cm Cn_s) in body axes, in place,
// with their flight-variable Jacobian.
void StabilityToBody(double alpha, double* c, Eigen::Matrix<double, 6, kFlightVariableCount>* d) {
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  // body = S^T (-CD, CY, -CL) for forces, S^T (Cl_s, Cm, Cn_s) for moments,
  // S^T = [ca 0 -sa; 0 1 0; sa 0 ca].
  const double f0 = -c[0], f2 = -c[2], m0 = c[3], m2 = c[5];
  Eigen::Matrix<double, 6, kFlightVariableCount> in = *d;
  in.row(0) *= -1.0;
  in.row(2) *= -1.0;
  c[0] = ca * f0 - sa * f2;
  c[2] = sa * f0 + ca * f2;
  c[3] = ca * m0 - sa * m2;
  c[5] = sa * m0 + ca * m2;
  d->row(0) = ca * in.row(0) - sa * in.row(2);
  d->row(2) = sa * in.row(0) + ca * in.row(2);
  d->row(3) = ca * in.row(3) - sa * in.row(5);
  d->row(5) = sa * in.row(3) + ca * in.row(5);
  const int al = Fv(FlightVariable::kAlpha);
  (*d)(0, al) += -sa * f0 - ca * f2;
  (*d)(2, al) += ca * f0 - sa * f2;
  (*d)(3, al) += -sa * m0 - ca * m2;
  (*d)(5, al) += ca * m0 - sa * m2;
}

// The state columns FlightConditionStateJacobian may write in each row (bit
// k for state k), by flight variable: the air data move with u, v, w (and
// the Euler angles in a wind), the rates with their own state, the
// normalised rates with both, the atmosphere with the altitude, Mach and
// qbar with the air data and the altitude.
using RowColumns = std::array<uint32_t, kFlightVariableCount>;
RowColumns FlightJacobianColumns(bool wind) {
  auto bit = [](int k) { return uint32_t{1} << k; };
  const uint32_t air = bit(kStateU) | bit(kStateV) | bit(kStateW) |
                       (wind ? bit(kStatePhi) | bit(kStateTheta) | bit(kStatePsi) : 0);
  RowColumns c{};
  auto set = [&](FlightVariable f, uint32_t columns) { c[Fv(f)] = columns; };
  set(FlightVariable::kAirspeed, air);
  set(FlightVariable::kAlpha, air);
  set(FlightVariable::kBeta, air);
  set(FlightVariable::kP, bit(kStateP));
  set(FlightVariable::kQ, bit(kStateQ));
  set(FlightVariable::kR, bit(kStateR));
  set(FlightVariable::kPHat, air | bit(kStateP));
  set(FlightVariable::kQHat, air | bit(kStateQ));
  set(FlightVariable::kRHat, air | bit(kStateR));
  for (FlightVariable f : {FlightVariable::kAltitude, FlightVariable::kTemperature,
                           FlightVariable::kStaticPressure, FlightVariable::kDensity})
    set(f, bit(kStateDown));
  set(FlightVariable::kMach, air | bit(kStateDown));
  set(FlightVariable::kQbar, air | bit(kStateDown));
  return c;
}

// d outputs / d x = d outputs / d fc * d fc / d x over the flight variables
// the outputs depend on and the states those depend on (a few of 15 and of
// 12: a general 6 x 15 by 15 x 12 product was a tenth of a simulation).
// `columns` holds every column of d_flight that is not +0 (the models say
// which they write), so the others, which the zero test skipped, are not
// visited; the rest go in ascending order as before. Likewise the states
// of each row of dfc outside `row_columns` (exact zeros) are not tested.
Eigen::Matrix<double, 6, kStateSize> ChainToState(
    const Eigen::Matrix<double, 6, kFlightVariableCount>& d_flight, const FlightJacobian& dfc,
    FlightColumns columns, const RowColumns& row_columns) {
  Eigen::Matrix<double, 6, kStateSize> out = Eigen::Matrix<double, 6, kStateSize>::Zero();
  for (; columns != 0; columns &= columns - 1) {
    const int j = std::countr_zero(columns);
    if (d_flight.col(j).isZero()) continue;
    for (uint32_t states = row_columns[j]; states != 0; states &= states - 1) {
      const int k = std::countr_zero(states);
      if (dfc(j, k) != 0.0) out.col(k) += d_flight.col(j) * dfc(j, k);
    }
  }
  return out;
}

// AircraftFlightCondition (model/aircraft.h over model/air_data.h) from the
// Euler-angle sines already at hand: the same formulas, one evaluation of
// the rotation instead of two.
FlightCondition<double> FlightConditionOf(const Aircraft& ac, const StateVector& x,
                                          const InputVector& u,
                                          const Eigen::Matrix3d& body_from_ned) {
  FlightCondition<double> fc;
  const Eigen::Vector3d vel = x.segment<3>(kStateU);
  fc.vel_air_body = vel - body_from_ned * ac.wind_ned;
  const AirAngles<double> air = AirAnglesFromVelocity(fc.vel_air_body);
  const double altitude = -x[kStateDown];
  double offset = 0.0;
  if (ac.temperature_input >= 0) offset = u[ac.temperature_input] - StandardTemperature(altitude);
  const AtmosphereState<double> atm = StandardAtmosphere(altitude, offset);
  const double v = air.airspeed;
  const AircraftGeometry& g = ac.geometry;
  fc[FlightVariable::kAirspeed] = v;
  fc[FlightVariable::kAlpha] = air.alpha;
  fc[FlightVariable::kBeta] = air.beta;
  fc[FlightVariable::kP] = x[kStateP];
  fc[FlightVariable::kQ] = x[kStateQ];
  fc[FlightVariable::kR] = x[kStateR];
  fc[FlightVariable::kPHat] = x[kStateP] * (g.span_m / 2.0) / v;
  fc[FlightVariable::kQHat] = x[kStateQ] * (g.chord_m / 2.0) / v;
  fc[FlightVariable::kRHat] = x[kStateR] * (g.span_m / 2.0) / v;
  fc[FlightVariable::kMach] = v / atm.speed_of_sound;
  fc[FlightVariable::kQbar] = 0.5 * atm.density * v * v;
  fc[FlightVariable::kAltitude] = altitude;
  fc[FlightVariable::kDensity] = atm.density;
  fc[FlightVariable::kTemperature] = atm.temperature;
  fc[FlightVariable::kStaticPressure] = atm.pressure;
  if (ac.density_input >= 0 || ac.fixed_density_kg_m3 > 0.0) {
    const double rho = ac.density_input >= 0 ? u[ac.density_input] : ac.fixed_density_kg_m3;
    fc[FlightVariable::kDensity] = rho;
    fc[FlightVariable::kQbar] = 0.5 * rho * v * v;
  }
  return fc;
}

}  // namespace

StateVector StateDerivativeWithStateJacobian(const Aircraft& ac, const StateVector& x,
                                             const InputVector& u, StateJacobian* jacobian,
                                             DynamicsOutputs* outputs, PointIncrement* increment) {
  AEROID_CHECK(u.size() == ac.num_inputs());
  Eigen::Matrix<double, kStateSize, kStateSize>& js = jacobian->d_state;

  const EulerTrig trig(x);
  const Eigen::Matrix3d body_from_ned = BodyFromNedOf(trig);
  const FlightCondition<double> fc = FlightConditionOf(ac, x, u, body_from_ned);
  const double alpha = fc[FlightVariable::kAlpha];

  // Aerodynamic coefficients, body axes, and d / d flight variables.
  // The first model writes the sums, the next add to them.
  Eigen::Matrix<double, 6, 1> cb = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, kFlightVariableCount> dcb_dfc, part;
  FlightColumns dcb_columns = 0;  // of dcb_dfc that may be other than +0
  bool first = true;
  auto add = [&](const Eigen::Matrix<double, 6, 1>& c) {
    cb += c;
    if (!first) dcb_dfc += part;
    first = false;
  };
  auto add_model = [&](const BoundModel& b, CoefficientAxes axes) {
    Eigen::Matrix<double, 6, 1> c;
    Eigen::Matrix<double, 6, kFlightVariableCount>* d = first ? &dcb_dfc : &part;
    dcb_columns |= EvaluateBoundWithFlightJacobian(b, fc, u, c.data(), d);
    if (axes == CoefficientAxes::kStability) {
      StabilityToBody(alpha, c.data(), d);
      dcb_columns |= FlightColumn(FlightVariable::kAlpha);
    }
    add(c);
  };
  // A null baseline adds nothing (and +0 to the sums, so skipping it keeps
  // every bit).
  if (ac.baseline.bound() && !ac.baseline.model->IsIdenticallyZero())
    add_model(ac.baseline, ac.baseline_axes);
  if (increment) {
    Eigen::Matrix<double, 6, 1> ci;
    increment->Evaluate(fc, u, &ci, first ? &dcb_dfc : &part);
    dcb_columns |= increment->flight_columns();
    add(ci);
  } else if (ac.increment.bound()) {
    add_model(ac.increment, ac.increment_axes);
  }
  if (first) dcb_dfc.setZero();
  // The engine's outputs, unscaled, and their flight-variable Jacobian.
  std::array<double, 6> e;
  Eigen::Matrix<double, 6, kFlightVariableCount> engine_dfc;
  FlightColumns engine_columns = 0;
  if (ac.engine.kind == EngineModel::Kind::kModel)
    engine_columns = EvaluateBoundWithFlightJacobian(ac.engine.model, fc, u, e.data(), &engine_dfc);
  // d fc / d x on the rows the models read, and qbar's.
  FlightJacobian dfc;
  FlightConditionStateJacobian(
      ac, trig, fc, dcb_columns | engine_columns | FlightColumn(FlightVariable::kQbar), &dfc);
  const RowColumns row_columns = FlightJacobianColumns(!ac.wind_ned.isZero());
  const Eigen::Matrix<double, 6, kStateSize> dcb =
      ChainToState(dcb_dfc, dfc, dcb_columns, row_columns);

  const AircraftGeometry& g = ac.geometry;
  const double qs = fc[FlightVariable::kQbar] * g.wing_area_m2;
  const Row dqs = g.wing_area_m2 * dfc.row(Fv(FlightVariable::kQbar));
  const Eigen::Vector3d aero_f = qs * cb.head<3>();
  const Eigen::Vector3d arm(g.span_m, g.chord_m, g.span_m);
  const Eigen::Vector3d r_aero = g.aero_reference_rel_cg_m;
  const Eigen::Vector3d aero_m =
      Eigen::Vector3d(qs * g.span_m * cb[3], qs * g.chord_m * cb[4], qs * g.span_m * cb[5]) +
      r_aero.cross(aero_f);
  const Block3 daero_f = cb.head<3>() * dqs + qs * dcb.topRows<3>();
  Block3 daero_m =
      arm.cwiseProduct(cb.tail<3>()) * dqs + qs * arm.asDiagonal() * dcb.bottomRows<3>();
  if (!r_aero.isZero()) daero_m += Cross(r_aero) * daero_f;

  // Engine, unscaled.
  Eigen::Vector3d eng_f = Eigen::Vector3d::Zero(), eng_m = Eigen::Vector3d::Zero();
  Block3 deng_f = Block3::Zero(), deng_m = Block3::Zero();
  if (ac.engine.kind == EngineModel::Kind::kModel) {
    const Eigen::Matrix<double, 6, kStateSize> de =
        ChainToState(engine_dfc, dfc, engine_columns, row_columns);
    const Eigen::Vector3d r_eng = ac.engine.model_reference_rel_cg_m;
    eng_f = Eigen::Vector3d(e[0], e[1], e[2]);
    eng_m = Eigen::Vector3d(e[3], e[4], e[5]) + r_eng.cross(eng_f);
    deng_f = de.topRows<3>();
    deng_m = de.bottomRows<3>() + Cross(r_eng) * deng_f;
  } else if (ac.engine.kind == EngineModel::Kind::kMeasuredThrust) {
    eng_f = ac.engine.thrust_axis_body * u[ac.engine.thrust_input];
    eng_m = ac.engine.thrust_point_rel_cg_m.cross(eng_f);
  }
  const double ke = ac.engine_scale;
  const Eigen::Vector3d force = aero_f + ke * eng_f, moment = aero_m + ke * eng_m;

  // Rigid body.
  const MassProperties& mp = ac.mass;
  const double theta = x[kStateTheta];
  const Eigen::Vector3d v = x.segment<3>(kStateU), w = x.segment<3>(kStateP);
  const Eigen::Vector3d specific_force = force / mp.mass_kg;
  const double gr = ac.gravity_mps2, cf = trig.cf, sf = trig.sf, ct = trig.ct, st = trig.st;
  const Eigen::Vector3d vdot =
      specific_force + GravityInBodyFromTrig(sf, cf, st, ct, gr) - w.cross(v);
  const Eigen::Vector3d iw = mp.inertia_body * w;
  const Eigen::Vector3d omega_dot = mp.inverse_inertia_body * (moment - w.cross(iw));
  const double q = w.y(), r = w.z(), aa = q * sf + r * cf, bb = q * cf - r * sf;
  const double tt = std::tan(theta), sec = 1.0 / ct;
  const Eigen::Vector3d euler_dot = EulerRatesFromTrig(sf, cf, tt, ct, w);
  const Eigen::Vector3d pos_dot = body_from_ned.transpose() * v;

  // A measured thrust (or none) does not move with the state.
  const bool engine_moves = ac.engine.kind == EngineModel::Kind::kModel;
  const Block3 dsf =
      engine_moves ? Block3((daero_f + ke * deng_f) / mp.mass_kg) : Block3(daero_f / mp.mass_kg);
  jacobian->d_specific_force = dsf;
  Block3 dvdot = dsf;
  dvdot.block<3, 3>(0, kStateU) -= Cross(w);
  dvdot.block<3, 3>(0, kStateP) += Cross(v);
  dvdot.col(kStatePhi) += Eigen::Vector3d(0.0, gr * cf * ct, -gr * sf * ct);
  dvdot.col(kStateTheta) += Eigen::Vector3d(-gr * ct, -gr * sf * st, -gr * cf * st);
  js.block<3, kStateSize>(kStateU, 0) = dvdot;
  Block3 dm = daero_m;
  if (engine_moves) dm += ke * deng_m;
  dm.block<3, 3>(0, kStateP) -= Cross(w) * mp.inertia_body - Cross(iw);
  js.block<3, kStateSize>(kStateP, 0) = mp.inverse_inertia_body * dm;
  // Euler rates: A = q sf + r cf, B = q cf - r sf (dA/dphi = B, dB/dphi = -A).
  js.bottomRows<6>().setZero();
  js(kStatePhi, kStateP) = 1.0;
  js(kStatePhi, kStateQ) = sf * tt;
  js(kStatePhi, kStateR) = cf * tt;
  js(kStatePhi, kStatePhi) = bb * tt;
  js(kStatePhi, kStateTheta) = aa * sec * sec;
  js(kStateTheta, kStateQ) = cf;
  js(kStateTheta, kStateR) = -sf;
  js(kStateTheta, kStatePhi) = -aa;
  js(kStatePsi, kStateQ) = sf * sec;
  js(kStatePsi, kStateR) = cf * sec;
  js(kStatePsi, kStatePhi) = bb * sec;
  js(kStatePsi, kStateTheta) = aa * tt * sec;
  // Position rate R^T v.
  js.block<3, 3>(kStateNorth, kStateU) = body_from_ned.transpose();
  const auto dr = BodyFromNedRates(trig);
  for (int k = 0; k < 3; ++k) js.block<3, 1>(kStateNorth, kStatePhi + k) = dr[k].transpose() * v;

  // K_e and the six body coefficients enter force and moment linearly.
  Eigen::Matrix<double, DynamicsJacobian::kRows, 1>& jk = jacobian->d_engine_scale;
  jk.setZero();
  jk.segment<3>(kStateU) = eng_f / mp.mass_kg;
  jk.segment<3>(kStateP) = mp.inverse_inertia_body * eng_m;
  jk.segment<3>(kStateSize) = eng_f / mp.mass_kg;
  Eigen::Matrix<double, DynamicsJacobian::kRows, 6>& jc = jacobian->d_increment;
  jc.setZero();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d f = qs * Eigen::Vector3d::Unit(i);  // force per unit C_i
    const Eigen::Vector3d m = r_aero.cross(f);
    jc.block<3, 1>(kStateU, i) = f / mp.mass_kg;
    jc.block<3, 1>(kStateP, i) = mp.inverse_inertia_body * m;
    jc.block<3, 1>(kStateSize, i) = f / mp.mass_kg;
    const Eigen::Vector3d moment_i = qs * arm[i] * Eigen::Vector3d::Unit(i);  // per Cl, Cm, Cn
    jc.block<3, 1>(kStateP, 3 + i) = mp.inverse_inertia_body * moment_i;
  }

  StateVector xdot;
  xdot.segment<3>(kStateU) = vdot;
  xdot.segment<3>(kStateP) = omega_dot;
  xdot.segment<3>(kStatePhi) = euler_dot;
  xdot.segment<3>(kStateNorth) = pos_dot;
  if (outputs) {
    outputs->flight_condition = fc;
    outputs->specific_force_body = specific_force;
    outputs->omega_dot_body = omega_dot;
    outputs->aero_force_body = aero_f;
    outputs->aero_moment_body = aero_m;
    outputs->engine_force_body = eng_f;
    outputs->engine_moment_body = eng_m;
    outputs->aero_coefficients_body = cb;
  }
  return xdot;
}

StateVector StateDerivativeWithStateJacobian(const Aircraft& ac, const StateVector& x,
                                             const InputVector& u, DynamicsJacobian* jacobian,
                                             DynamicsOutputs* outputs, PointIncrement* increment) {
  StateJacobian j;
  const StateVector xdot = StateDerivativeWithStateJacobian(ac, x, u, &j, outputs, increment);
  const int nu = ac.num_inputs();
  jacobian->num_inputs = nu;
  jacobian->matrix.setZero(DynamicsJacobian::kRows, kStateSize + nu + 7);
  Eigen::MatrixXd& jm = jacobian->matrix;
  jm.topLeftCorner<kStateSize, kStateSize>() = j.d_state;
  jm.block<3, kStateSize>(kStateSize, 0) = j.d_specific_force;
  jm.col(kStateSize + nu) = j.d_engine_scale;
  jm.rightCols<6>() = j.d_increment;
  return xdot;
}

}  // namespace aeroid
