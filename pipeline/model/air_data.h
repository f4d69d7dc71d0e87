// Air data of the CG from the rigid-body state: airspeed, flow angles, Mach,
// dynamic pressure, dimensionless rates and the atmosphere, templated on the
// scalar (ceres::Jet passes through). These are also the flight-condition
// variables a model input of an aircraft can be bound to, by the names of
// FlightVariableName (the canonical channel names where one exists).
//
//   FlightCondition<double> fc = ComputeFlightCondition(x.data(), geometry, wind_ned, nullptr);
//   double mach = fc[FlightVariable::kMach];
#pragma once

#include <array>
#include <optional>
#include <string_view>

#include <Eigen/Core>

#include "model/atmosphere.h"
#include "model/frames.h"
#include "model/rigid_body_state.h"

namespace aeroid {

// Reference geometry of the aerodynamic coefficients (SI).
struct AircraftGeometry {
  double wing_area_m2 = 0.0;  // S, > 0
  double span_m = 0.0;        // b, > 0
  double chord_m = 0.0;       // mean aerodynamic chord cbar, > 0
  // The aerodynamic moment reference point relative to the CG, body axes (m).
  Eigen::Vector3d aero_reference_rel_cg_m = Eigen::Vector3d::Zero();
};

enum class FlightVariable : int {
  kAirspeed,        // "airspeed", true airspeed at the CG, m/s
  kAlpha,           // "alpha", angle of attack at the CG, rad
  kBeta,            // "beta", sideslip at the CG, rad
  kP,               // "p", body roll rate, rad/s
  kQ,               // "q", body pitch rate, rad/s
  kR,               // "r", body yaw rate, rad/s
  kPHat,            // "p_hat", p b / (2 V)
  kQHat,            // "q_hat", q cbar / (2 V)
  kRHat,            // "r_hat", r b / (2 V)
  kMach,            // "mach"
  kQbar,            // "qbar", dynamic pressure, Pa
  kAltitude,        // "altitude", geometric altitude above MSL, m
  kDensity,         // "density", kg/m^3
  kTemperature,     // "temperature", static air temperature, K
  kStaticPressure,  // "static_pressure", Pa
  kCount
};
inline constexpr int kFlightVariableCount = static_cast<int>(FlightVariable::kCount);

std::string_view FlightVariableName(FlightVariable v);
std::optional<FlightVariable> FindFlightVariable(std::string_view name);

template <typename T>
struct FlightCondition {
  std::array<T, kFlightVariableCount> value;
  Eigen::Matrix<T, 3, 1> vel_air_body;  // air-relative velocity of the CG, body axes, m/s
  T& operator[](FlightVariable v) { return value[static_cast<int>(v)]; }
  const T& operator[](FlightVariable v) const { return value[static_cast<int>(v)]; }
};

// Flight condition of state x (StateVector layout) in a constant wind
// (wind_ned, m/s, the air's velocity over the ground). If
// measured_temperature_k is given, the atmosphere is the standard one shifted
// to that static temperature (model/atmosphere.h); else the standard day.
template <typename T>
FlightCondition<T> ComputeFlightCondition(const T* x, const AircraftGeometry& geometry,
                                          const Eigen::Vector3d& wind_ned,
                                          const T* measured_temperature_k) {
  using std::sqrt;
  FlightCondition<T> fc;
  const Eigen::Matrix<T, 3, 1> vel(x[kStateU], x[kStateV], x[kStateW]);
  // In calm air the attitude does not enter (vel - R 0 is vel: the rotation
  // of a zero wind, three sines and cosines, changed no bit).
  if (wind_ned.isZero()) {
    fc.vel_air_body = vel;
  } else {
    const Eigen::Matrix<T, 3, 3> body_from_ned =
        BodyFromNed(x[kStatePhi], x[kStateTheta], x[kStatePsi]);
    fc.vel_air_body = vel - body_from_ned * wind_ned.cast<T>();
  }
  const AirAngles<T> air = AirAnglesFromVelocity(fc.vel_air_body);
  const T altitude = -x[kStateDown];
  T offset(0.0);
  if (measured_temperature_k) offset = *measured_temperature_k - StandardTemperature(altitude);
  const AtmosphereState<T> atm = StandardAtmosphere(altitude, offset);
  const T v = air.airspeed;
  fc[FlightVariable::kAirspeed] = v;
  fc[FlightVariable::kAlpha] = air.alpha;
  fc[FlightVariable::kBeta] = air.beta;
  fc[FlightVariable::kP] = x[kStateP];
  fc[FlightVariable::kQ] = x[kStateQ];
  fc[FlightVariable::kR] = x[kStateR];
  fc[FlightVariable::kPHat] = x[kStateP] * (geometry.span_m / 2.0) / v;
  fc[FlightVariable::kQHat] = x[kStateQ] * (geometry.chord_m / 2.0) / v;
  fc[FlightVariable::kRHat] = x[kStateR] * (geometry.span_m / 2.0) / v;
  fc[FlightVariable::kMach] = v / atm.speed_of_sound;
  fc[FlightVariable::kQbar] = 0.5 * atm.density * v * v;
  fc[FlightVariable::kAltitude] = altitude;
  fc[FlightVariable::kDensity] = atm.density;
  fc[FlightVariable::kTemperature] = atm.temperature;
  fc[FlightVariable::kStaticPressure] = atm.pressure;
  return fc;
}

}  // namespace aeroid
