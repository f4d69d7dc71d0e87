// The canonical channel table (see channels.h and schemas/channels.md).
#include "core/channels.h"

#include <array>
#include <limits>

namespace aeroid {
namespace {
using G = ChannelGroup;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Ranges are deliberately generous: they catch wrong units and broken
// sensors, not unusual flying.
constexpr std::array kChannels = {
    ChannelInfo{"time", "s", G::kTime, "sample time", -kInf, kInf},
    // Controls (inputs u of the aerodynamic mode).
    ChannelInfo{"delta_e", "rad", G::kControl,
                "elevator / symmetric tail deflection, trailing edge down positive", -60 * kDeg,
                60 * kDeg},
    ChannelInfo{"delta_a", "rad", G::kControl,
                "aileron / differential tail deflection (half the difference of the sides), sign "
                "as the baseline model defines it",
                -60 * kDeg, 60 * kDeg},
    ChannelInfo{"delta_r", "rad", G::kControl, "rudder deflection, trailing edge left positive",
                -60 * kDeg, 60 * kDeg},
    ChannelInfo{"delta_f", "rad", G::kControl, "(maneuvering / trailing-edge) flap deflection",
                -60 * kDeg, 60 * kDeg},
    ChannelInfo{"delta_lef", "rad", G::kControl, "leading-edge flap / slat deflection", -60 * kDeg,
                60 * kDeg},
    ChannelInfo{"delta_sb", "rad", G::kControl, "speed brake deflection", -5 * kDeg, 90 * kDeg},
    ChannelInfo{"delta_sp", "rad", G::kControl, "spoiler deflection", -5 * kDeg, 90 * kDeg},
    ChannelInfo{"delta_sweep", "rad", G::kControl, "wing sweep change from the nominal program",
                -90 * kDeg, 90 * kDeg},
    ChannelInfo{"delta_trim", "rad", G::kControl, "stabiliser trim deflection", -30 * kDeg,
                30 * kDeg},
    ChannelInfo{"gear", "1", G::kControl, "landing gear position, 0 up to 1 down", -0.01, 1.01},
    // Engine.
    ChannelInfo{"power_lever", "1", G::kEngine,
                "power lever / throttle position as a fraction of full travel", -0.05, 1.5},
    ChannelInfo{"thrust", "N", G::kEngine, "total engine thrust along the engine axis", -1e5, 1e6},
    ChannelInfo{"temperature", "K", G::kAirData, "static (outside) air temperature", 150.0, 350.0},
    // Air data.
    ChannelInfo{"airspeed", "m/s", G::kAirData, "true airspeed at the sensor position", 0.0, 700.0},
    ChannelInfo{"calibrated_airspeed", "m/s", G::kAirData, "calibrated airspeed", 0.0, 700.0},
    ChannelInfo{"alpha", "rad", G::kAirData, "angle of attack at the vane / boom position",
                -90 * kDeg, 90 * kDeg},
    ChannelInfo{"beta", "rad", G::kAirData, "angle of sideslip at the vane / boom position",
                -90 * kDeg, 90 * kDeg},
    ChannelInfo{"mach", "1", G::kAirData, "Mach number", 0.0, 3.0},
    ChannelInfo{"qbar", "Pa", G::kAirData, "dynamic pressure", 0.0, 2e5},
    ChannelInfo{"static_pressure", "Pa", G::kAirData, "static pressure", 500.0, 1.1e5},
    ChannelInfo{"density", "kg/m^3", G::kAirData, "air density", 0.01, 1.5},
    // Inertial (inputs of the kinematic mode, outputs of the aerodynamic mode).
    ChannelInfo{"p", "rad/s", G::kInertial, "roll rate, body x axis", -10.0, 10.0},
    ChannelInfo{"q", "rad/s", G::kInertial, "pitch rate, body y axis", -10.0, 10.0},
    ChannelInfo{"r", "rad/s", G::kInertial, "yaw rate, body z axis", -10.0, 10.0},
    ChannelInfo{"pdot", "rad/s^2", G::kInertial, "roll acceleration, body x axis", -100.0, 100.0},
    ChannelInfo{"qdot", "rad/s^2", G::kInertial, "pitch acceleration, body y axis", -100.0, 100.0},
    ChannelInfo{"rdot", "rad/s^2", G::kInertial, "yaw acceleration, body z axis", -100.0, 100.0},
    ChannelInfo{"ax", "m/s^2", G::kInertial, "specific force along body x at the accelerometer",
                -150.0, 150.0},
    ChannelInfo{"ay", "m/s^2", G::kInertial, "specific force along body y at the accelerometer",
                -150.0, 150.0},
    ChannelInfo{"az", "m/s^2", G::kInertial,
                "specific force along body z at the accelerometer (about -g in level flight)",
                -150.0, 150.0},
    // Attitude (Euler angles, body relative to local north-east-down).
    ChannelInfo{"phi", "rad", G::kAttitude, "roll (bank) angle", -200 * kDeg, 200 * kDeg},
    ChannelInfo{"theta", "rad", G::kAttitude, "pitch angle", -95 * kDeg, 95 * kDeg},
    ChannelInfo{"psi", "rad", G::kAttitude, "yaw angle (heading)", -400 * kDeg, 400 * kDeg},
    // Position.
    ChannelInfo{"altitude", "m", G::kPosition,
                "altitude above mean sea level (pressure altitude where that is what is measured)",
                -500.0, 30000.0},
    ChannelInfo{"radio_altitude", "m", G::kPosition, "height above ground", -10.0, 30000.0},
    // Mass properties, where the data system records them per sample.
    ChannelInfo{"mass", "kg", G::kMass, "aircraft mass", 1.0, 1e6},
    ChannelInfo{"ixx", "kg*m^2", G::kMass, "moment of inertia about body x", 0.0, 1e8},
    ChannelInfo{"iyy", "kg*m^2", G::kMass, "moment of inertia about body y", 0.0, 1e8},
    ChannelInfo{"izz", "kg*m^2", G::kMass, "moment of inertia about body z", 0.0, 1e8},
    ChannelInfo{"ixz", "kg*m^2", G::kMass, "product of inertia xz", -1e7, 1e7},
};
}  // namespace

std::span<const ChannelInfo> CanonicalChannels() { return kChannels; }

std::optional<ChannelInfo> FindChannel(std::string_view name) {
  for (const auto& c : kChannels)
    if (c.name == name) return c;
  return std::nullopt;
}

std::string_view ChannelGroupName(ChannelGroup g) {
  switch (g) {
    case G::kTime:
      return "time";
    case G::kControl:
      return "control";
    case G::kEngine:
      return "engine";
    case G::kAirData:
      return "air data";
    case G::kInertial:
      return "inertial";
    case G::kAttitude:
      return "attitude";
    case G::kPosition:
      return "position";
    case G::kMass:
      return "mass";
  }
  return "?";
}

}  // namespace aeroid
