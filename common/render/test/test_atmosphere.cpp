// Horizon dip, ground intersection, haze attenuation (eq. 6.1) and the thermal sky law.
#include <gtest/gtest.h>

#include <cmath>

#include "dsaa/render/atmosphere.hpp"

using namespace dsaa::render;

TEST(Atmosphere, HorizonDipMatchesHandValues) {
  // acos(R / (R + h)) with R = 6371008.8 m, and its small-angle form sqrt(2 h / R).
  EXPECT_NEAR(horizon_dip_rad(100), 0.0056028379, 1e-9);
  EXPECT_NEAR(horizon_dip_rad(1000), 0.0177166863, 1e-9);
  EXPECT_NEAR(horizon_dip_rad(3000), 0.0306821883, 1e-9);
  EXPECT_NEAR(horizon_dip_rad(1000), std::sqrt(2.0 * 1000 / kEarthRadiusM), 2e-6);
  EXPECT_EQ(horizon_dip_rad(0), 0.0);
  EXPECT_THROW(horizon_dip_rad(-1), std::invalid_argument);
  EXPECT_THROW(horizon_dip_rad(NAN), std::invalid_argument);
}

TEST(Atmosphere, GroundIntersection) {
  EXPECT_NEAR(ground_intersection_m(1000, -M_PI / 2), 1000.0, 1e-6);
  EXPECT_LT(ground_intersection_m(1000, 0.01), 0.0);  // looking up never meets the ground
  // Exactly at the dip the ray grazes: distance to the tangent point sqrt(2 R h + h^2).
  EXPECT_NEAR(ground_intersection_m(1000, -horizon_dip_rad(1000)), 112884.975, 1.0);
  EXPECT_LT(ground_intersection_m(1000, -horizon_dip_rad(1000) + 1e-4), 0.0);
  // 30 deg below the horizontal from 1000 m: flat-Earth 2000 m, curvature shortens nothing measurable.
  EXPECT_NEAR(ground_intersection_m(1000, -M_PI / 6), 2000.0, 0.5);
  // From the sine of the elevation: the same distances.
  for (double el : {-M_PI / 2, -M_PI / 6, -0.05, -horizon_dip_rad(1000), 0.01})
    EXPECT_EQ(ground_intersection_sin_m(1000, std::sin(el)), ground_intersection_m(1000, el)) << el;
}

TEST(Atmosphere, HazeTransmittanceIsEquation61) {
  Haze hz;  // V0 = 8 km, H = 1.2 km
  // Same altitude: C_R = exp(-sigma_v(h) R), sigma_v(h) = 3.912 / V0 exp(-h / H).
  EXPECT_NEAR(hz.transmittance(1000, 1000, 2000), 0.65374556, 1e-7);
  EXPECT_NEAR(hz.sigma_per_m(0), 3.912 / 8000, 1e-15);
  EXPECT_DOUBLE_EQ(hz.transmittance(500, 500, 0), 1.0);
  // Slant path: compare with a numerical (Simpson) integral of sigma along the path.
  const double h1 = 300, h2 = 2500, r = 6000;
  const int n = 2000;
  double integral = 0;
  for (int i = 0; i <= n; ++i) {
    const double s = r * i / n, h = h1 + (h2 - h1) * i / n;
    const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    integral += w * hz.sigma_per_m(h);
    (void)s;
  }
  integral *= r / n / 3.0;
  EXPECT_NEAR(hz.transmittance(h1, h2, r), std::exp(-integral), 1e-9);
  EXPECT_NEAR(hz.transmittance(h2, h1, r), std::exp(-integral), 1e-9);
  // Thinner air higher up: the same range attenuates less.
  EXPECT_GT(hz.transmittance(3000, 3000, 2000), hz.transmittance(0, 0, 2000));
  EXPECT_THROW(hz.transmittance(0, 0, -1), std::invalid_argument);
  EXPECT_THROW(hz.transmittance(NAN, 0, 1), std::invalid_argument);
  // A path between two fixed altitudes gives the same numbers for every range.
  for (const auto& [a, b] : {std::pair{1000.0, 0.0}, std::pair{700.0, 700.0}, std::pair{h1, h2}}) {
    const HazePath p = hz.path(a, b);
    for (double range : {0.0, 850.0, 12000.0, 113000.0}) EXPECT_EQ(p.transmittance(range), hz.transmittance(a, b, range));
  }
  EXPECT_THROW(hz.path(0, NAN), std::invalid_argument);
}

TEST(Atmosphere, ThermalSkyIsColdestAtZenith) {
  const double t_air = 288.15;
  EXPECT_NEAR(sky_brightness_temperature_k(t_air, 0.75, M_PI / 2), 288.15 * std::pow(0.75, 0.25), 1e-9);
  EXPECT_NEAR(sky_brightness_temperature_k(t_air, 0.75, M_PI / 2), 268.1538, 1e-3);
  EXPECT_DOUBLE_EQ(sky_brightness_temperature_k(t_air, 0.75, 0.0), t_air);
  EXPECT_DOUBLE_EQ(sky_brightness_temperature_k(t_air, 0.75, -0.1), t_air);
  double prev = t_air + 1;
  for (int i = 1; i <= 9; ++i) {
    const double t = sky_brightness_temperature_k(t_air, 0.75, i * M_PI / 18);
    EXPECT_LT(t, prev);
    prev = t;
  }
}
