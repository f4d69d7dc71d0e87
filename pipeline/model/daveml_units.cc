// DAVE-ML unit strings mapped onto core/units.h (see daveml_units.h).
#include "model/daveml_units.h"

#include <array>
#include <cctype>
#include <string>

#include "core/error.h"

namespace aeroid {
namespace {

struct AtomName {
  const char* daveml;
  const char* core;  // "" for a dimensionless marker that drops out of a product
};

// Longest names first where one is a prefix of another ("lbf" before "lb").
constexpr std::array<AtomName, 31> kAtoms = {{
    {"slug", "slug"}, {"lbf", "lbf"}, {"lbm", "lbm"}, {"lb", "lbf"},  {"nmi", "nmi"}, {"ft", "ft"},
    {"in", "in"},     {"km", "km"},   {"kg", "kg"},   {"kN", "kN"},   {"min", "min"}, {"sec", "s"},
    {"hr", "h"},      {"deg", "deg"}, {"rad", "rad"}, {"psf", "psf"}, {"psi", "psi"}, {"Pa", "Pa"},
    {"N", "N"},       {"kts", "kn"},  {"kt", "kn"},   {"nd", ""},     {"pct", "%"},   {"K", "K"},
    {"R", "degR"},    {"Hz", "Hz"},   {"W", "W"},     {"J", "J"},     {"m", "m"},     {"s", "s"},
    {"h", "h"},
}};

[[noreturn]] void Unknown(std::string_view unit, std::string_view where, const std::string& why) {
  throw InputError(std::string(where), "DAVE-ML unit '" + std::string(unit) + "' " + why,
                   "Write units the S-119 way: atoms such as ft, m, s, deg, rad, lbf, slug, kg, "
                   "nd, pct with digit powers, concatenated for products and '_' for per (ft_s2, "
                   "slugft2, _rad)");
}

// Appends the atoms of one '_'-separated part to `out`, each prefixed by `sep`.
// Returns the number of dimensioned atoms written.
int AppendPart(std::string_view part, std::string_view unit, std::string_view where,
               const char* sep, bool first_is_bare, std::string* out) {
  int written = 0;
  size_t i = 0;
  while (i < part.size()) {
    const AtomName* match = nullptr;
    for (const AtomName& atom : kAtoms) {
      std::string_view name(atom.daveml);
      if (part.substr(i, name.size()) == name) {
        match = &atom;
        break;
      }
    }
    if (match == nullptr)
      Unknown(unit, where, "has an unknown part '" + std::string(part.substr(i)) + "'");
    i += std::string_view(match->daveml).size();
    size_t digits = i;
    while (i < part.size() && std::isdigit(static_cast<unsigned char>(part[i]))) ++i;
    if (*match->core == '\0') {
      if (digits != i) Unknown(unit, where, "raises 'nd' to a power");
      continue;
    }
    if (!(first_is_bare && written == 0)) *out += sep;
    *out += match->core;
    if (digits != i) {
      out->push_back('^');
      out->append(part.substr(digits, i - digits));
    }
    ++written;
  }
  return written;
}

}  // namespace

std::string DaveMlUnitToCore(std::string_view unit, std::string_view where) {
  std::string_view u = unit;
  while (!u.empty() && std::isspace(static_cast<unsigned char>(u.front()))) u.remove_prefix(1);
  while (!u.empty() && std::isspace(static_cast<unsigned char>(u.back()))) u.remove_suffix(1);
  if (u.empty()) return "1";  // S-119: a missing unit means dimensionless
  std::string out;
  size_t underscore = u.find('_');
  std::string_view numerator = u.substr(0, underscore);
  if (AppendPart(numerator, unit, where, "*", true, &out) == 0) out.push_back('1');
  while (underscore != std::string_view::npos) {
    size_t next = u.find('_', underscore + 1);
    std::string_view part =
        u.substr(underscore + 1,
                 next == std::string_view::npos ? std::string_view::npos : next - underscore - 1);
    if (part.empty()) Unknown(unit, where, "has an empty part between '_'");
    AppendPart(part, unit, where, "/", false, &out);
    underscore = next;
  }
  return out;
}

std::string DaveMlSiUnit(std::string_view unit, std::string_view where) {
  return SiUnitName(ParseUnit(DaveMlUnitToCore(unit, where), where).dimension);
}

UnitConversion DaveMlUnitToSi(std::string_view unit, std::string_view where) {
  ParsedUnit parsed = ParseUnit(DaveMlUnitToCore(unit, where), where);
  UnitConversion c;
  c.scale = parsed.scale;
  c.offset = parsed.offset;
  return c;
}

}  // namespace aeroid
