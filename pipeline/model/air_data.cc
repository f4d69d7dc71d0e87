// Names of the flight-condition variables (model/air_data.h).
#include "model/air_data.h"

namespace aeroid {
namespace {
constexpr std::array<std::string_view, kFlightVariableCount> kNames = {
    "airspeed", "alpha", "beta", "p",        "q",       "r",           "p_hat",          "q_hat",
    "r_hat",    "mach",  "qbar", "altitude", "density", "temperature", "static_pressure"};
}  // namespace

std::string_view FlightVariableName(FlightVariable v) { return kNames[static_cast<int>(v)]; }

std::optional<FlightVariable> FindFlightVariable(std::string_view name) {
  for (int i = 0; i < kFlightVariableCount; ++i)
    if (kNames[i] == name) return static_cast<FlightVariable>(i);
  return std::nullopt;
}

}  // namespace aeroid
