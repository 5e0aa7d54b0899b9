// Frames against independently published values, not against the code's own output.
#include <gtest/gtest.h>

#include <random>

#include "dsaa/core/frames.hpp"
#include "dsaa/core/units.hpp"

using namespace dsaa::core;

// The worked example of GeographicLib's CartConvert(1) manual, "echo 33.3 44.4 6000 |
// CartConvert", to the millimetre as GeographicLib 2.1 (Debian geographiclib-tools) prints it
// with -p 3: "3816209.604 3737108.550 3485109.573" (WGS84).
TEST(Wgs84, GeographicLibCartConvertExample) {
  const Vec3 e = geodetic_to_ecef({deg_to_rad(33.3), deg_to_rad(44.4), 6000.0});
  EXPECT_NEAR(e.x(), 3816209.604, 0.001);
  EXPECT_NEAR(e.y(), 3737108.550, 0.001);
  EXPECT_NEAR(e.z(), 3485109.573, 0.001);
}

// Same manual, local cartesian: "echo 33.3 44.4 6000 | CartConvert -l 33 44 20 -p 3" prints
// east, north, up "37288.973 33374.295 5783.647".
TEST(Wgs84, GeographicLibLocalCartesianExample) {
  const LocalNed ned({deg_to_rad(33.0), deg_to_rad(44.0), 20.0});
  const Vec3 p = ned.to_ned({deg_to_rad(33.3), deg_to_rad(44.4), 6000.0});
  EXPECT_NEAR(p.x(), 33374.295, 0.001);   // north
  EXPECT_NEAR(p.y(), 37288.973, 0.001);   // east
  EXPECT_NEAR(p.z(), -5783.647, 0.001);   // down = -up
}

// An NRC intercept own-ship position (45.234728 N, 75.283930 W, 622.28 m), GeographicLib:
// "1143016.0905 -4351944.9202 4506198.1745".
TEST(Wgs84, GeographicLibNrcPoint) {
  const Vec3 e = geodetic_to_ecef({deg_to_rad(45.234728), deg_to_rad(-75.283930), 622.28});
  EXPECT_NEAR(e.x(), 1143016.0905, 1e-4);
  EXPECT_NEAR(e.y(), -4351944.9202, 1e-4);
  EXPECT_NEAR(e.z(), 4506198.1745, 1e-4);
}

// Textbook limits: equator/prime meridian sits at (a, 0, 0); the pole at (0, 0, b).
TEST(Wgs84, AxesAndPoles) {
  Vec3 e = geodetic_to_ecef({0, 0, 0});
  EXPECT_NEAR(e.x(), 6378137.0, 1e-6);
  EXPECT_NEAR(e.y(), 0.0, 1e-6);
  e = geodetic_to_ecef({kPi / 2, 0, 0});
  EXPECT_NEAR(e.z(), 6356752.314245, 1e-5);  // WGS84 semi-minor axis b
  const Geodetic g = ecef_to_geodetic({0, 0, 6356752.314245 + 100});
  EXPECT_NEAR(g.lat_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(g.alt_m, 100.0, 1e-6);
}

// Round trips: angles to 1e-12 rad (6 um on the ground) and heights to 1e-9 m relative to the
// Earth radius (ECEF coordinates are ~6.4e6 m, whose double spacing is ~1e-9 m).
TEST(Wgs84, RoundTripTo1e9) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> lat(-89.9, 89.9), lon(-180, 180), h(-500, 20000);
  for (int i = 0; i < 2000; ++i) {
    const Geodetic g{deg_to_rad(lat(rng)), deg_to_rad(lon(rng)), h(rng)};
    const Geodetic back = ecef_to_geodetic(geodetic_to_ecef(g));
    EXPECT_NEAR(back.lat_rad, g.lat_rad, 1e-12);
    EXPECT_NEAR(angle_diff(back.lon_rad, g.lon_rad), 0.0, 1e-12);
    EXPECT_NEAR(back.alt_m, g.alt_m, 1e-9 * Wgs84::a);
    const Vec3 e = geodetic_to_ecef(g);
    EXPECT_LT((geodetic_to_ecef(back) - e).norm() / e.norm(), 1e-15);
  }
}

TEST(LocalNed, RoundTripTo1e9) {
  const LocalNed ned({deg_to_rad(40.9), deg_to_rad(14.3), 50.0});  // near Naples (CIRA)
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-20000, 20000);
  for (int i = 0; i < 500; ++i) {
    const Vec3 p(d(rng), d(rng), d(rng) / 10);
    EXPECT_LT((ned.to_ned(ned.to_geodetic(p)) - p).norm(), 1e-8);
  }
}

// Thesis eq. 3.3, transcribed entry by entry (γ heading, β pitch, α roll).
TEST(M321, MatchesThesisMatrix) {
  const double g = deg_to_rad(37), b = deg_to_rad(-8), a = deg_to_rad(21);
  Mat3 thesis;
  thesis << std::cos(b) * std::cos(g), std::cos(b) * std::sin(g), -std::sin(b),
      -std::cos(a) * std::sin(g) + std::sin(a) * std::sin(b) * std::cos(g),
      std::cos(a) * std::cos(g) + std::sin(a) * std::sin(b) * std::sin(g), std::sin(a) * std::cos(b),
      std::sin(a) * std::sin(g) + std::cos(a) * std::sin(b) * std::cos(g),
      -std::sin(a) * std::cos(g) + std::cos(a) * std::sin(b) * std::sin(g), std::cos(a) * std::cos(b);
  EXPECT_LT((m321(g, b, a) - thesis).norm(), 1e-15);
}

// The 3-2-1 sequence as a product of elementary frame rotations R1(α) R2(β) R3(γ).
TEST(M321, IsElementaryRotationProduct) {
  auto r1 = [](double t) { Mat3 m; m << 1, 0, 0, 0, std::cos(t), std::sin(t), 0, -std::sin(t), std::cos(t); return m; };
  auto r2 = [](double t) { Mat3 m; m << std::cos(t), 0, -std::sin(t), 0, 1, 0, std::sin(t), 0, std::cos(t); return m; };
  auto r3 = [](double t) { Mat3 m; m << std::cos(t), std::sin(t), 0, -std::sin(t), std::cos(t), 0, 0, 0, 1; return m; };
  const double g = 2.1, b = 0.3, a = -0.7;
  EXPECT_LT((m321(g, b, a) - r1(a) * r2(b) * r3(g)).norm(), 1e-14);
  const Vec3 e = m321_to_euler(m321(g, b, a));
  EXPECT_NEAR(e[0], g, 1e-12);
  EXPECT_NEAR(e[1], b, 1e-12);
  EXPECT_NEAR(e[2], a, 1e-12);
}

TEST(M321, PhysicalMeaning) {
  // Heading east: an object due east is straight ahead on the nose.
  Vec3 body = m321(kPi / 2, 0, 0) * Vec3(0, 1000, 0);
  EXPECT_NEAR(body.x(), 1000, 1e-9);
  EXPECT_NEAR(body.y(), 0, 1e-9);
  // Nose up 10°: an object level ahead appears 10° below the nose (positive-up elevation -10°).
  body = m321(0, deg_to_rad(10), 0) * Vec3(1000, 0, 0);
  EXPECT_NEAR(rad_to_deg(cartesian_to_rae(body).elevation_rad), -10.0, 1e-9);
  // Right wing down 30°: the body Y axis dips, so an object to the right at the same altitude
  // is above the wing line: body z = -1000 sin 30° = -500 m (z is down).
  body = m321(0, 0, deg_to_rad(30)) * Vec3(0, 1000, 0);
  EXPECT_NEAR(body.z(), -500.0, 1e-9);
  EXPECT_NEAR(body.y(), 1000 * std::cos(deg_to_rad(30)), 1e-9);
}

TEST(M321, MagneticDeclination) {
  // AHRS reads 350° magnetic; declination +15° (east) gives 5° true.
  EXPECT_NEAR(rad_to_deg(true_heading_from_magnetic(deg_to_rad(350), deg_to_rad(15))), 5.0, 1e-12);
  EXPECT_NEAR(rad_to_deg(true_heading_from_magnetic(deg_to_rad(10), deg_to_rad(-12))), 358.0, 1e-12);
}

TEST(Rae, ConventionsAndRoundTrip) {
  // Ahead, right, above.
  Rae r = cartesian_to_rae({1, 1, -std::sqrt(2.0)});
  EXPECT_NEAR(rad_to_deg(r.azimuth_rad), 45.0, 1e-12);
  EXPECT_NEAR(rad_to_deg(r.elevation_rad), 45.0, 1e-12);
  EXPECT_NEAR(r.range_m, 2.0, 1e-12);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5000, 5000);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 v(u(rng), u(rng), u(rng));
    EXPECT_LT((rae_to_cartesian(cartesian_to_rae(v)) - v).norm(), 1e-9);
  }
}

TEST(Rae, JacobianMatchesFiniteDifference) {
  const Vec3 v(1200, -340, -85);
  const Eigen::Matrix3d j = rae_jacobian(v);
  const double h = 1e-4;
  for (int k = 0; k < 3; ++k) {
    Vec3 dp = v, dm = v;
    dp[k] += h;
    dm[k] -= h;
    const Rae a = cartesian_to_rae(dp), b = cartesian_to_rae(dm);
    EXPECT_NEAR(j(0, k), (a.range_m - b.range_m) / (2 * h), 1e-7);
    EXPECT_NEAR(j(1, k), (a.azimuth_rad - b.azimuth_rad) / (2 * h), 1e-9);
    EXPECT_NEAR(j(2, k), (a.elevation_rad - b.elevation_rad) / (2 * h), 1e-9);
  }
}

TEST(CameraAlignment, BoresightMapsToCrfX) {
  // A camera yawed 12° right: a target 12° right in BRF is on its boresight.
  const Mat3 a = camera_alignment(deg_to_rad(12), 0, 0);
  const Vec3 crf = a * los_unit(deg_to_rad(12), 0);
  EXPECT_NEAR(crf.x(), 1.0, 1e-12);
  EXPECT_NEAR(crf.y(), 0.0, 1e-12);
  // Orthonormal.
  EXPECT_LT((a * a.transpose() - Mat3::Identity()).norm(), 1e-14);
}

TEST(RebaseBrf, ATurnMovesTheCueTheOtherWay) {
  // A target dead ahead at the cue time; the own-ship has yawed 5 deg right by the frame time:
  // in the frame it lies 5 deg left. Pitching up 3 deg puts a level target 3 deg low.
  auto att = [](double h_deg, double p_deg = 0, double r_deg = 0) {
    return m321(deg_to_rad(h_deg), deg_to_rad(p_deg), deg_to_rad(r_deg));
  };
  const Vec3 ahead(1, 0, 0);
  const auto yawed = cartesian_to_rae(rebase_brf(ahead, att(30), att(35)));
  EXPECT_NEAR(rad_to_deg(yawed.azimuth_rad), -5.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(yawed.elevation_rad), 0.0, 1e-9);
  const auto pitched = cartesian_to_rae(rebase_brf(ahead, att(30), att(30, 3)));
  EXPECT_NEAR(rad_to_deg(pitched.elevation_rad), -3.0, 1e-9);
  // Same attitude: unchanged.
  const Vec3 v = los_unit(0.2, -0.1);
  EXPECT_LT((rebase_brf(v, att(12, 3, 20), att(12, 3, 20)) - v).norm(), 1e-12);
}
