// DAVE-ML (S-119) unit strings and their SI counterparts.
//
// S-119 writes units without separators for products and with '_' for "per":
// "ft_s" (ft/s), "slugft2" (slug*ft^2), "ftlbf" (ft*lbf), "_rad" (1/rad),
// "s_rad" (s/rad), "deg_rad", "nd" (dimensionless), "pct" (percent). This
// file splits such a string into known atoms and hands the result to
// core/units.h, so a DAVE-ML model converts at its boundary like everything else.
//   UnitConversion c = DaveMlUnitToSi("ft_s", "F16_aero.dml:263 variableDef vt");
//   // c.scale == 0.3048; DaveMlSiUnit("ft_s") == "m/s"
#pragma once

#include <string>
#include <string_view>

#include "core/units.h"

namespace aeroid {

// The core/units.h spelling of a DAVE-ML unit, e.g. "slugft2" -> "slug*ft^2".
// Throws InputError naming `where` if a part of it is not a known unit.
std::string DaveMlUnitToCore(std::string_view daveml_unit, std::string_view where);

// SI name of the unit's dimension ("m/s", "kg*m^2" style from SiUnitName).
std::string DaveMlSiUnit(std::string_view daveml_unit, std::string_view where);

// Conversion from the DAVE-ML unit to SI.
UnitConversion DaveMlUnitToSi(std::string_view daveml_unit, std::string_view where);

}  // namespace aeroid
