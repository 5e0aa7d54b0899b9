// The true horizon in the image (vision/horizon.hpp) against hand formulas for a pinhole camera
// and against pixel geometry for the distorted panchromatic lens.
#include <gtest/gtest.h>

#include <cmath>

#include "dsaa/core/units.hpp"
#include "dsaa/vision/horizon.hpp"

using dsaa::core::deg_to_rad;
using dsaa::vision::CameraModel;
using dsaa::vision::horizon_dip_rad;
using dsaa::vision::horizon_offset_px;
using dsaa::vision::HorizonGeometry;
using dsaa::vision::on_horizon;
using dsaa::vision::HorizonTest;
using dsaa::vision::horizon_direction_rad;
using dsaa::vision::horizon_fragment;
constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kPi = 3.14159265358979323846;

namespace {
CameraModel pinhole() {
  return CameraModel(1280, 960, dsaa::vision::Intrinsics{1434.0, 1434.0, 639.5, 479.5, 0.0}, dsaa::vision::Distortion{},
                     dsaa::core::Mat3::Identity());
}
}  // namespace

TEST(Horizon, DipIsAcosOfRadiusRatio) {
  EXPECT_NEAR(horizon_dip_rad(1000), std::acos(6371008.8 / 6372008.8), 1e-15);
  EXPECT_NEAR(dsaa::core::rad_to_deg(horizon_dip_rad(1000)), 1.015, 0.001);  // the familiar ~1 deg at 1 km
  EXPECT_EQ(horizon_dip_rad(0), 0.0);
  EXPECT_TRUE(std::isnan(horizon_dip_rad(-1)));
  EXPECT_TRUE(std::isnan(horizon_dip_rad(std::nan(""))));
}

TEST(Horizon, LevelAndPitchedPinhole) {
  const CameraModel cam = pinhole();
  for (double pitch_deg : {0.0, 3.0, -2.0}) {
    const HorizonGeometry g{deg_to_rad(pitch_deg), 0, 1000};
    // The horizon row: v = cy + fy tan(dip + pitch) (nose up moves it down the image).
    const double v_h = 479.5 + 1434.0 * std::tan(horizon_dip_rad(1000) + deg_to_rad(pitch_deg));
    const auto on = horizon_offset_px(cam, g, {639.5, v_h});
    ASSERT_TRUE(on.has_value());
    EXPECT_NEAR(*on, 0.0, 0.01) << "pitch " << pitch_deg;
    const auto above = horizon_offset_px(cam, g, {639.5, v_h - 20});
    const auto below = horizon_offset_px(cam, g, {639.5, v_h + 20});
    EXPECT_NEAR(*above, 20.0, 0.1);   // sky side positive
    EXPECT_NEAR(*below, -20.0, 0.1);  // ground side negative
  }
}

TEST(Horizon, RollTiltsTheLine) {
  // h = 0: the horizon is the NED plane z = 0, through the image centre with
  // v - cy = -tan(roll) (u - cx) for a pinhole with fx = fy.
  const CameraModel cam = pinhole();
  const double roll = deg_to_rad(10);
  const HorizonGeometry g{0, roll, 0};
  for (double du : {-300.0, 0.0, 250.0}) {
    const auto o = horizon_offset_px(cam, g, {639.5 + du, 479.5 - std::tan(roll) * du});
    ASSERT_TRUE(o.has_value());
    EXPECT_NEAR(*o, 0.0, 0.01) << "du " << du;
  }
  // Perpendicular to the tilted line the offset is the Euclidean pixel distance.
  const auto o = horizon_offset_px(cam, g, {639.5 - 15 * std::sin(roll), 479.5 - 15 * std::cos(roll)});
  EXPECT_NEAR(*o, 15.0, 0.1);
}

TEST(Horizon, DistortedLensOffsetsArePixelDistances) {
  // Along any column of the real lens (thesis table 3.4), the offset changes by one per pixel
  // near the horizon and changes sign across it.
  const CameraModel cam = CameraModel::panchromatic_default();
  const HorizonGeometry g{deg_to_rad(1.5), deg_to_rad(-4), 1500};
  for (double u : {60.0, 640.0, 1200.0}) {
    double v = 0;
    for (; v < 959; v += 1)
      if (*horizon_offset_px(cam, g, {u, v}) < 0) break;  // first row on the ground side
    ASSERT_LT(v, 959) << "no horizon in column " << u;
    const double a = *horizon_offset_px(cam, g, {u, v - 1}), b = *horizon_offset_px(cam, g, {u, v});
    EXPECT_GT(a, 0);
    EXPECT_LE(b, 0);
    EXPECT_NEAR(a - b, 1.0, 0.05) << "column " << u;  // the horizon is near-horizontal here
  }
}

TEST(Horizon, BadGeometryGivesNothing) {
  const CameraModel cam = pinhole();
  EXPECT_FALSE(horizon_offset_px(cam, {0, 0, -5}, {600, 400}).has_value());
  EXPECT_FALSE(horizon_offset_px(cam, {std::nan(""), 0, 1000}, {600, 400}).has_value());
  EXPECT_FALSE(horizon_offset_px(cam, {0, 0, 1000}, {std::nan(""), 400}).has_value());
}

TEST(Horizon, OnHorizonIsTheBandTest) {
  const CameraModel cam = pinhole();
  const HorizonGeometry g{0, 0, 1000};
  const double v_h = 479.5 + 1434.0 * std::tan(horizon_dip_rad(1000));
  const auto in = on_horizon(cam, g, {639.5, v_h + 2.5}, 3);
  ASSERT_TRUE(in.has_value());
  EXPECT_NEAR(*in, -2.5, 0.05);
  EXPECT_FALSE(on_horizon(cam, g, {639.5, v_h + 3.5}, 3).has_value());  // outside the band
  EXPECT_FALSE(on_horizon(cam, g, {639.5, v_h}, 0).has_value());        // filter off
  EXPECT_FALSE(on_horizon(cam, {std::nan(""), 0, 1000}, {639.5, v_h}, 3).has_value());  // unknown geometry
}

// The shape test (issue 13): in the band, a segment long along the horizon is a fragment of it;
// a compact one, or one across it, is not; outside the band nothing is; min_elongation < 0 is
// the band test.
TEST(Horizon, FragmentsAreLongAlongTheHorizon) {
  const CameraModel cam = CameraModel::from_fov(1280, 960, 50 * kDeg, 38 * kDeg);
  // Level camera 1000 m above the ground, rolled 10 deg: the horizon tilts by 10 deg.
  HorizonTest t{{0.0, 10 * kDeg, 1000.0}, {}};
  t.params.band_px = 5;
  t.params.min_elongation = 2;
  t.params.max_angle_rad = 20 * kDeg;
  // A point on the horizon: bisect the offset along the column through the centre.
  double lo = 300, hi = 700;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (*horizon_offset_px(cam, t.geometry, {640, mid}) > 0 ? lo : hi) = mid;
  }
  const Eigen::Vector2d on(640, 0.5 * (lo + hi));
  const auto dir = horizon_direction_rad(cam, t.geometry, on);
  ASSERT_TRUE(dir.has_value());
  // Rolled right wing down: the horizon rises to the right in the image (v decreases with u),
  // by the roll angle at the centre.
  EXPECT_NEAR(std::abs(std::remainder(*dir - (-10 * kDeg), kPi)), 0.0, 0.5 * kDeg);
  EXPECT_NE(horizon_fragment(cam, t, on, 6.0, *dir).find("horizon fragment"), std::string::npos);
  EXPECT_EQ(horizon_fragment(cam, t, on, 1.2, *dir), "");                 // compact: an aircraft
  EXPECT_EQ(horizon_fragment(cam, t, on, 6.0, *dir + 90 * kDeg), "");     // across the horizon
  EXPECT_EQ(horizon_fragment(cam, t, on + Eigen::Vector2d(0, 30), 6.0, *dir), "");  // outside the band
  // Within the largest expected intruder span (here 100 px), a modestly elongated segment along
  // the horizon is an aircraft seen side-on; a longer one, or a line-like one, is the horizon.
  t.params.span_elongation = 4;
  EXPECT_NE(horizon_fragment(cam, t, on, 2.5, *dir).find("horizon fragment"), std::string::npos);  // no span known
  EXPECT_EQ(horizon_fragment(cam, t, on, 2.5, *dir, 40, 100), "");                                // side-on aircraft
  EXPECT_NE(horizon_fragment(cam, t, on, 2.5, *dir, 140, 100).find("horizon fragment"), std::string::npos);  // longer
  EXPECT_NE(horizon_fragment(cam, t, on, 6.0, *dir, 40, 100).find("horizon fragment"), std::string::npos);   // a line
  t.params.span_elongation = 0;
  EXPECT_NE(horizon_fragment(cam, t, on, 2.5, *dir, 40, 100).find("horizon fragment"), std::string::npos);   // off
  t.params.min_elongation = -1;  // the band test
  EXPECT_NE(horizon_fragment(cam, t, on, 1.2, *dir).find("on the horizon"), std::string::npos);
  t.geometry.pitch_rad = NAN;  // unknown geometry: no test
  EXPECT_EQ(horizon_fragment(cam, t, on, 6.0, 0.0), "");
}

TEST(Horizon, PitchThroughPutsTheHorizonOnThePixel) {
  const CameraModel cam = CameraModel::from_fov(1280, 960, 50 * kDeg, 38 * kDeg);
  for (double v : {300.0, 480.0, 700.0}) {
    const double p = dsaa::vision::pitch_through(cam, 0.05, 1000, {640, v});
    ASSERT_TRUE(std::isfinite(p));
    EXPECT_NEAR(*horizon_offset_px(cam, {p, 0.05, 1000}, {640, v}), 0.0, 1e-6);
  }
  EXPECT_TRUE(std::isnan(dsaa::vision::pitch_through(cam, 0, -5, {640, 480})));  // no horizon below ground
}
