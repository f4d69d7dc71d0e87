// The 1976 US Standard Atmosphere against the published tables (NOAA-S/T
// 76-1562, geometric altitude) and its Jet derivative against differences.
#include "model/atmosphere.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

namespace aeroid {
namespace {

struct TableRow {
  double z_m, t_k, p_pa, rho;
};

TEST(StandardAtmosphere, MatchesThePublishedTableAtGeometricAltitudes) {
  // US Standard Atmosphere 1976, Table I (geometric altitude).
  const TableRow rows[] = {
      {0.0, 288.150, 101325.0, 1.2250},       {1000.0, 281.651, 89874.6, 1.11166},
      {5000.0, 255.676, 54048.3, 0.736429},   {10000.0, 223.252, 26499.9, 0.413510},
      {11000.0, 216.774, 22699.9, 0.364801},  {15000.0, 216.650, 12111.8, 0.194755},
      {20000.0, 216.650, 5529.31, 0.0889097}, {32000.0, 228.490, 889.063, 0.0135551},
      {50000.0, 270.650, 79.7790, 0.00102688}};
  for (const TableRow& r : rows) {
    const AtmosphereState<double> a = StandardAtmosphere(r.z_m);
    EXPECT_NEAR(a.temperature, r.t_k, 0.002) << r.z_m;
    EXPECT_NEAR(a.pressure / r.p_pa, 1.0, 1e-4) << r.z_m;
    EXPECT_NEAR(a.density / r.rho, 1.0, 1e-4) << r.z_m;
  }
  EXPECT_NEAR(StandardAtmosphere(0.0).speed_of_sound, 340.294, 1e-3);
  EXPECT_NEAR(StandardAtmosphere(11000.0).speed_of_sound, 295.154, 2e-3);
}

TEST(StandardAtmosphere, LayerBasePressuresFollowTheHydrostaticRecursion) {
  // Each base pressure equals the layer below integrated up to it.
  for (int i = 1; i < 7; ++i) {
    const double z = kAtmosphereLayers[i].base_geopotential_m * kEarthRadiusGeopotential /
                     (kEarthRadiusGeopotential - kAtmosphereLayers[i].base_geopotential_m);
    const double below = StandardAtmosphere(z - 1e-6).pressure;
    EXPECT_NEAR(below / kAtmosphereLayers[i].base_pressure_pa, 1.0, 1e-8) << i;
  }
}

TEST(StandardAtmosphere, TemperatureOffsetKeepsPressureAndLowersDensity) {
  const AtmosphereState<double> std_day = StandardAtmosphere(3000.0);
  const AtmosphereState<double> hot = StandardAtmosphere(3000.0, 15.0);
  EXPECT_DOUBLE_EQ(hot.pressure, std_day.pressure);
  EXPECT_NEAR(hot.temperature, std_day.temperature + 15.0, 1e-12);
  EXPECT_NEAR(hot.density, std_day.density * std_day.temperature / hot.temperature, 1e-12);
  EXPECT_GT(hot.speed_of_sound, std_day.speed_of_sound);
}

TEST(StandardAtmosphere, JetDerivativeMatchesCentralDifferencesInEveryLayer) {
  using J = ceres::Jet<double, 2>;
  for (double z : {500.0, 8000.0, 15000.0, 25000.0, 40000.0, 49000.0, 60000.0, 80000.0}) {
    const AtmosphereState<J> a = StandardAtmosphere(J(z, 0), J(3.0, 1));
    const double h = 0.01;
    const auto up = StandardAtmosphere(z + h, 3.0), dn = StandardAtmosphere(z - h, 3.0);
    EXPECT_NEAR(a.density.v[0], (up.density - dn.density) / (2 * h), 1e-7 * std::abs(a.density.a))
        << z;
    EXPECT_NEAR(a.pressure.v[0], (up.pressure - dn.pressure) / (2 * h), 1e-7 * a.pressure.a) << z;
    const auto hot = StandardAtmosphere(z, 3.0 + h), cold = StandardAtmosphere(z, 3.0 - h);
    EXPECT_NEAR(a.speed_of_sound.v[1], (hot.speed_of_sound - cold.speed_of_sound) / (2 * h), 1e-8)
        << z;
  }
}

}  // namespace
}  // namespace aeroid
