// Unit parsing and conversion to SI, against hand-computed factors.
#include "core/units.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace aeroid {
namespace {

TEST(Units, ConvertsCommonFlightTestUnitsToSi) {
  EXPECT_NEAR(ConversionToSi("deg", "rad").ToSi(180.0), kPi, 1e-15);
  EXPECT_NEAR(ConversionToSi("deg/s", "rad/s").ToSi(57.29577951308232), 1.0, 1e-14);
  EXPECT_NEAR(ConversionToSi("deg/s2", "rad/s^2").ToSi(1.0), kDegToRad, 1e-16);
  EXPECT_NEAR(ConversionToSi("ft", "m").ToSi(1000.0), 304.8, 1e-12);
  EXPECT_NEAR(ConversionToSi("ft/s", "m/s").ToSi(1.0), 0.3048, 1e-15);
  EXPECT_NEAR(ConversionToSi("kn", "m/s").ToSi(1.0), 0.514444444, 1e-9);
  EXPECT_NEAR(ConversionToSi("g", "m/s^2").ToSi(-1.0), -9.80665, 1e-14);
  EXPECT_NEAR(ConversionToSi("lbf/ft2", "Pa").ToSi(1.0), 47.88025898034, 1e-9);
  EXPECT_NEAR(ConversionToSi("psf", "Pa").ToSi(1.0), 47.88025898034, 1e-9);
  EXPECT_NEAR(ConversionToSi("slug-ft2", "kg*m^2").ToSi(1.0), 1.3558179483, 1e-9);
  EXPECT_NEAR(ConversionToSi("slug/ft3", "kg/m^3").ToSi(0.0023769), 1.22498, 1e-4);
  EXPECT_NEAR(ConversionToSi("hPa", "Pa").ToSi(1013.25), 101325.0, 1e-9);
  EXPECT_NEAR(ConversionToSi("%", "1").ToSi(50.0), 0.5, 1e-15);
  EXPECT_NEAR(ConversionToSi("m/s/s", "m/s^2").ToSi(2.0), 2.0, 1e-15);
  EXPECT_NEAR(ConversionToSi("1/s", "Hz").ToSi(3.0), 3.0, 1e-15);
}

TEST(Units, ConvertsTemperaturesWithTheirOffsets) {
  EXPECT_NEAR(ConversionToSi("degC", "K").ToSi(15.0), 288.15, 1e-12);
  EXPECT_NEAR(ConversionToSi("degF", "K").ToSi(59.0), 288.15, 1e-12);
  EXPECT_NEAR(ConversionToSi("degC", "K").FromSi(273.15), 0.0, 1e-12);
}

TEST(Units, RefusesAUnitOfTheWrongDimensionNamingWhere) {
  try {
    ConversionToSi("deg/s", "m/s", "map.toml:12 channel airspeed");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("map.toml:12 channel airspeed"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("deg/s"), std::string::npos);
  }
}

TEST(Units, RefusesAnUnknownUnit) {
  EXPECT_THROW(ParseUnit("furlong/fortnight", "x"), InputError);
  EXPECT_THROW(ParseUnit("", "x"), InputError);
  EXPECT_FALSE(UnitsCompatible("parsec", "m"));
}

TEST(Units, NamesTheSiUnitOfADimension) {
  EXPECT_EQ(SiUnitName(ParseUnit("ft/s2").dimension), "m/s^2");
  EXPECT_EQ(SiUnitName(ParseUnit("deg/s").dimension), "rad/s");
  EXPECT_EQ(SiUnitName(ParseUnit("%").dimension), "1");
}

}  // namespace
}  // namespace aeroid
