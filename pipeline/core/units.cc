// Unit-string parsing and conversion to SI (see units.h).
#include "core/units.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string>
#include <unordered_map>

#include "core/error.h"

namespace aeroid {
namespace {

enum Base { kL = 0, kM = 1, kT = 2, kTemp = 3, kAngle = 4 };

struct Atom {
  double scale;
  Dimension dim;
  double offset = 0.0;
};

Dimension D(int l, int m, int t, int temp = 0, int angle = 0) {
  Dimension d;
  d.exponent = {l, m, t, temp, angle};
  return d;
}

const std::unordered_map<std::string, Atom>& Atoms() {
  static const std::unordered_map<std::string, Atom> atoms = [] {
    std::unordered_map<std::string, Atom> a;
    const Dimension none = D(0, 0, 0), len = D(1, 0, 0), mass = D(0, 1, 0), time = D(0, 0, 1);
    const Dimension force = D(1, 1, -2), pressure = D(-1, 1, -2), angle = D(0, 0, 0, 0, 1);
    const Dimension speed = D(1, 0, -1), accel = D(1, 0, -2), temp = D(0, 0, 0, 1);
    for (const char* s : {"1", "-", "nd", "none", "unitless", "dimensionless", "ratio", "count"})
      a[s] = {1.0, none};
    a["%"] = a["percent"] = a["pct"] = {0.01, none};
    a["m"] = {1.0, len};
    a["km"] = {1000.0, len};
    a["cm"] = {0.01, len};
    a["mm"] = {0.001, len};
    a["ft"] = {kFtToM, len};
    a["in"] = {0.0254, len};
    a["nmi"] = {1852.0, len};
    a["kg"] = {1.0, mass};
    a["slug"] = {kSlugToKg, mass};
    a["lbm"] = {0.45359237, mass};
    a["s"] = a["sec"] = {1.0, time};
    a["ms"] = {1e-3, time};
    a["min"] = {60.0, time};
    a["h"] = a["hr"] = {3600.0, time};
    a["Hz"] = {1.0, D(0, 0, -1)};
    a["K"] = {1.0, temp};
    a["degR"] = {5.0 / 9.0, temp};
    a["degC"] = {1.0, temp, 273.15};
    a["degF"] = {5.0 / 9.0, temp, 459.67 * 5.0 / 9.0};
    a["rad"] = {1.0, angle};
    a["deg"] = {kDegToRad, angle};
    a["crad"] = {0.01, angle};
    a["N"] = {1.0, force};
    a["kN"] = {1000.0, force};
    a["lbf"] = a["lb"] = {kLbfToN, force};
    a["Pa"] = {1.0, pressure};
    a["hPa"] = a["mbar"] = {100.0, pressure};
    a["kPa"] = {1000.0, pressure};
    a["bar"] = {1e5, pressure};
    a["psf"] = {kLbfToN / (kFtToM * kFtToM), pressure};
    a["psi"] = {kLbfToN / (0.0254 * 0.0254), pressure};
    a["inHg"] = {3386.389, pressure};
    a["kn"] = a["kt"] = a["kts"] = {kKnotToMps, speed};
    a["fps"] = {kFtToM, speed};
    a["g"] = {kStandardGravity, accel};
    a["W"] = {1.0, D(2, 1, -3)};
    a["J"] = {1.0, D(2, 1, -2)};
    return a;
  }();
  return atoms;
}

[[noreturn]] void Unknown(std::string_view unit, std::string_view where, const std::string& why) {
  throw InputError(std::string(where), "unit '" + std::string(unit) + "' " + why,
                   "Use SI or a common flight-test unit (deg, ft, kn, g, lbf, psf, hPa, degC, %), "
                   "combined with '/', '*', '-' or ' ' and powers like m/s^2 or ft2");
}

}  // namespace

ParsedUnit ParseUnit(std::string_view unit, std::string_view where) {
  std::string u(unit);
  // Trim and strip brackets some headers use: "[deg/s]", "(m)".
  while (!u.empty() && (std::isspace(static_cast<unsigned char>(u.front())) || u.front() == '[' ||
                        u.front() == '('))
    u.erase(u.begin());
  while (!u.empty() &&
         (std::isspace(static_cast<unsigned char>(u.back())) || u.back() == ']' || u.back() == ')'))
    u.pop_back();
  if (u.empty()) Unknown(unit, where, "is empty");

  ParsedUnit result;
  int sign = +1;  // +1 numerator, -1 after '/'
  int atoms_seen = 0;
  size_t i = 0;
  while (i < u.size()) {
    char c = u[i];
    if (c == '/') {
      sign = -1;
      ++i;
      continue;
    }
    if (c == '1' && (i + 1 == u.size() || u[i + 1] == '/' || u[i + 1] == ' ')) {
      ++i;  // "1" alone or as the numerator of "1/s"
      continue;
    }
    if (c == '*' || c == '-' || c == ' ' || c == '.') {
      // A '-' directly before digits after '^' is handled below; here it joins atoms.
      ++i;
      continue;
    }
    size_t start = i;
    while (i < u.size() && (std::isalpha(static_cast<unsigned char>(u[i])) || u[i] == '%')) ++i;
    if (i == start) Unknown(unit, where, "has an unexpected character '" + std::string(1, c) + "'");
    std::string name = u.substr(start, i - start);
    int power = 1;
    if (i < u.size() && u[i] == '^') ++i;
    if (i < u.size() &&
        (std::isdigit(static_cast<unsigned char>(u[i])) ||
         (u[i] == '-' && i + 1 < u.size() && std::isdigit(static_cast<unsigned char>(u[i + 1]))))) {
      size_t ps = i;
      if (u[i] == '-') ++i;
      while (i < u.size() && std::isdigit(static_cast<unsigned char>(u[i]))) ++i;
      // Bounded before conversion: std::stoi threw std::out_of_range past
      // 2^31 (a crash found by fuzzing the channel-map reader).
      if (i - ps > 3 || std::abs(std::stoi(u.substr(ps, i - ps))) > 64)
        Unknown(unit, where, "has an exponent out of range ('" + u.substr(ps, i - ps) + "')");
      power = std::stoi(u.substr(ps, i - ps));
    }
    const auto& atoms = Atoms();
    auto it = atoms.find(name);
    if (it == atoms.end()) Unknown(unit, where, "is not known (part '" + name + "')");
    const Atom& atom = it->second;
    int p = sign * power;
    result.scale *= std::pow(atom.scale, p);
    for (int k = 0; k < 5; ++k) result.dimension.exponent[k] += atom.dim.exponent[k] * p;
    if (atom.offset != 0.0) result.offset = atom.offset;
    ++atoms_seen;
    // A '/' applies to the one unit after it unless parenthesised; flight-test
    // usage like "lbf/ft2" and "m/s/s" both read naturally with that rule.
    if (sign < 0) sign = +1;
  }
  if (result.offset != 0.0 && atoms_seen != 1)
    Unknown(unit, where, "combines an offset temperature (degC/degF) with other units");
  return result;
}

std::string SiUnitName(const Dimension& d) {
  static const char* names[5] = {"m", "kg", "s", "K", "rad"};
  std::string num, den;
  for (int k : {1, 0, 4, 3, 2}) {
    int e = d.exponent[k];
    if (e == 0) continue;
    std::string& s = e > 0 ? num : den;
    if (!s.empty()) s += "*";
    s += names[k];
    if (std::abs(e) != 1) s += "^" + std::to_string(std::abs(e));
  }
  if (num.empty()) num = "1";
  return den.empty() ? num : num + "/" + den;
}

UnitConversion ConversionToSi(std::string_view unit, std::string_view si_unit,
                              std::string_view where) {
  ParsedUnit from = ParseUnit(unit, where);
  ParsedUnit to = ParseUnit(si_unit, where);
  if (!(from.dimension == to.dimension)) {
    throw InputError(std::string(where),
                     "unit '" + std::string(unit) + "' (" + SiUnitName(from.dimension) +
                         ") does not fit a quantity measured in '" + std::string(si_unit) + "' (" +
                         SiUnitName(to.dimension) + ")",
                     "Give a unit of the right kind for this channel");
  }
  UnitConversion c;
  c.scale = from.scale / to.scale;
  c.offset = (from.offset - to.offset) / to.scale;
  return c;
}

bool UnitsCompatible(std::string_view unit, std::string_view si_unit) {
  try {
    return ParseUnit(unit).dimension == ParseUnit(si_unit).dimension;
  } catch (const InputError&) {
    return false;
  }
}

}  // namespace aeroid
