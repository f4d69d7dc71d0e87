// Unit strings at the edges of aeroid, and their conversion to SI.
//
// Inside the library every quantity is SI (m, kg, s, K, rad, Pa, N) and
// dimensionless quantities are plain fractions ("1"). Raw files, channel maps
// and DAVE-ML models name their units as strings; this file turns such a string
// into a factor (and, for temperatures, an offset) to the SI unit of the same
// dimension, and refuses a unit whose dimension does not match.
//
// Accepted: products and quotients of known units with integer powers, e.g.
// "deg/s", "deg/s2", "m/s^2", "lbf/ft2", "slug-ft2", "kg*m^2", "ft/s", "kn",
// "g" (standard gravity, as flight-test systems use it), "%", "hPa", "degC".
//   UnitConversion c = ConversionToSi("deg/s", "rad/s", "map.toml: channel q");
//   double q = c.ToSi(raw);   // raw * pi/180
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace aeroid {

// Exponents of the base dimensions: length, mass, time, temperature, angle.
struct Dimension {
  std::array<int, 5> exponent{0, 0, 0, 0, 0};
  bool operator==(const Dimension&) const = default;
};

struct ParsedUnit {
  double scale = 1.0;   // SI value = raw * scale + offset
  double offset = 0.0;  // non-zero only for a lone degC/degF
  Dimension dimension;
};

// Parses `unit`; throws InputError naming `where` and the unit if it is unknown.
ParsedUnit ParseUnit(std::string_view unit, std::string_view where = "");

// Readable SI form of a dimension, e.g. "m/s^2" or "rad/s" ("1" if none).
std::string SiUnitName(const Dimension& d);

struct UnitConversion {
  double scale = 1.0;
  double offset = 0.0;
  double ToSi(double raw) const { return raw * scale + offset; }
  double FromSi(double si) const { return (si - offset) / scale; }
};

// Conversion from `unit` to `si_unit` (itself any unit string of the wanted
// dimension, normally the canonical SI one). Throws InputError naming `where`
// when the dimensions differ ("deg/s given where m/s is expected").
UnitConversion ConversionToSi(std::string_view unit, std::string_view si_unit,
                              std::string_view where = "");

// True if `unit` parses and has the same dimension as `si_unit`.
bool UnitsCompatible(std::string_view unit, std::string_view si_unit);

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kFtToM = 0.3048;
inline constexpr double kStandardGravity = 9.80665;  // m/s^2
inline constexpr double kLbfToN = 4.4482216152605;
inline constexpr double kSlugToKg = 14.593902937206364;
inline constexpr double kKnotToMps = 1852.0 / 3600.0;

}  // namespace aeroid
