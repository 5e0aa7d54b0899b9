// Camera model against hand-computed values (thesis table 3.4 parameters) and round trips.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dsaa/core/units.hpp"
#include "dsaa/vision/camera_model.hpp"

using namespace dsaa;
using vision::CameraModel;

// Hand computation with kc = [-0.240; 0.201; 0.001; 0.002; 0] at xn = (0.3, -0.2):
// r2 = 0.13, radial = 1 + 0.13 (-0.24 + 0.13 * 0.201) = 0.9721969,
// dx = 2 p1 x y + p2 (r2 + 2x^2) = -0.00012 + 0.00062 = 0.0005,
// dy = p1 (r2 + 2y^2) + 2 p2 x y = 0.00021 - 0.00024 = -0.00003,
// xd = 0.3 * 0.9721969 + 0.0005 = 0.29215907, yd = -0.2 * 0.9721969 - 0.00003 = -0.19446938,
// u = 1434.115 xd + 643.563 = 1062.5527047, v = 1436.389 yd + 473.611 = 194.2773217.
TEST(CameraModel, DistortionByHand) {
  const CameraModel cam = CameraModel::panchromatic_default();
  const Eigen::Vector2d xd = cam.distort_normalized({0.3, -0.2});
  EXPECT_NEAR(xd.x(), 0.29215907, 1e-12);
  EXPECT_NEAR(xd.y(), -0.19446938, 1e-12);
  const auto uv = cam.project_crf({10.0, 3.0, -2.0});
  ASSERT_TRUE(uv.has_value());
  EXPECT_NEAR(uv->x(), 1062.5527047, 1e-6);
  EXPECT_NEAR(uv->y(), 194.2773217, 1e-6);
  const Eigen::Vector2d back = cam.undistort_normalized(xd);
  EXPECT_NEAR(back.x(), 0.3, 1e-12);
  EXPECT_NEAR(back.y(), -0.2, 1e-12);
}

TEST(CameraModel, SkewEntersAsBouguetAlpha) {
  // u = fx (xd + alpha yd) + cx: with no distortion, xn = (0.1, 0.2), alpha = 0.01,
  // u = 1000 (0.1 + 0.002) + 500 = 602, v = 1000 * 0.2 + 400 = 600.
  const CameraModel cam(1000, 800, {1000, 1000, 500, 400, 0.01}, {}, core::Mat3::Identity());
  const auto uv = cam.project_crf({1.0, 0.1, 0.2});
  ASSERT_TRUE(uv);
  EXPECT_NEAR(uv->x(), 602.0, 1e-9);
  EXPECT_NEAR(uv->y(), 600.0, 1e-9);
  const core::Vec3 ray = cam.pixel_to_crf_ray(*uv);
  EXPECT_NEAR(ray.y() / ray.x(), 0.1, 1e-12);
  EXPECT_NEAR(ray.z() / ray.x(), 0.2, 1e-12);
}

TEST(CameraModel, RoundTripWholeImage) {
  const CameraModel cam = CameraModel::panchromatic_default();
  double worst = 0;
  for (int v = 0; v <= 960; v += 16) {
    for (int u = 0; u <= 1280; u += 16) {
      const Eigen::Vector2d uv(u - 0.5, v - 0.5);
      const auto back = cam.project_crf(cam.pixel_to_crf_ray(uv));
      ASSERT_TRUE(back);
      worst = std::max(worst, (*back - uv).norm());
    }
  }
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(worst, 1e-6);  // the Newton undistortion is far better than the requirement
}

TEST(CameraModel, FieldOfView) {
  // Table 3.4 intrinsics give 49.99 x 37.85 deg with distortion (pinhole alone: 48.1 x 36.9);
  // the thesis quotes 49.8 x 38.9 deg nominal.
  const CameraModel pan = CameraModel::panchromatic_default();
  std::printf("panchromatic FOV %.3f x %.3f deg\n", core::rad_to_deg(pan.fov_horizontal_rad()),
              core::rad_to_deg(pan.fov_vertical_rad()));
  EXPECT_NEAR(core::rad_to_deg(pan.fov_horizontal_rad()), 49.8, 0.5);
  EXPECT_NEAR(core::rad_to_deg(pan.fov_vertical_rad()), 38.9, 1.2);
  // IR camera, 24 x 18 deg at 320 x 240: fx = 160 / tan(12 deg) = 752.741 px.
  const CameraModel ir = CameraModel::from_fov(320, 240, core::deg_to_rad(24), core::deg_to_rad(18));
  EXPECT_NEAR(ir.intrinsics().fx, 160.0 / std::tan(core::deg_to_rad(12)), 1e-9);
  EXPECT_NEAR(ir.intrinsics().fx, 752.7408, 1e-3);
  EXPECT_NEAR(core::rad_to_deg(ir.fov_horizontal_rad()), 24.0, 1e-9);
  EXPECT_NEAR(core::rad_to_deg(ir.fov_vertical_rad()), 18.0, 1e-9);
  EXPECT_TRUE(ir.in_fov_brf(core::deg_to_rad(11.9), 0));
  EXPECT_FALSE(ir.in_fov_brf(core::deg_to_rad(12.1), 0));
  EXPECT_TRUE(ir.in_fov_brf(0, core::deg_to_rad(8.9)));
  EXPECT_FALSE(ir.in_fov_brf(0, core::deg_to_rad(-9.1)));
  EXPECT_FALSE(pan.in_fov_brf(core::deg_to_rad(100), 0));   // behind the distortion's fold
  EXPECT_FALSE(pan.in_fov_brf(core::deg_to_rad(180), 0));
  EXPECT_FALSE(pan.in_fov_brf(core::kNaN, 0));
}

TEST(CameraModel, AlignmentYawedCamera) {
  // A camera yawed 30 deg right: a BRF line of sight at az 30 deg, el 0 lands on the principal
  // point; one at az 30 deg, el +5 deg lands above it (v < cy) at v = cy - fy tan(5 deg).
  const core::Mat3 r = core::camera_alignment(core::deg_to_rad(30), 0, 0);
  const CameraModel cam(640, 480, {800, 800, 320, 240, 0}, {}, r);
  auto uv = cam.project_brf(core::los_unit(core::deg_to_rad(30), 0));
  ASSERT_TRUE(uv);
  EXPECT_NEAR(uv->x(), 320, 1e-9);
  EXPECT_NEAR(uv->y(), 240, 1e-9);
  uv = cam.project_brf(core::los_unit(core::deg_to_rad(30), core::deg_to_rad(5)));
  ASSERT_TRUE(uv);
  EXPECT_NEAR(uv->x(), 320, 1e-9);
  EXPECT_NEAR(uv->y(), 240 - 800 * std::tan(core::deg_to_rad(5)), 1e-9);
  const core::Rae rae = core::cartesian_to_rae(cam.pixel_to_brf_ray({320, 240}));
  EXPECT_NEAR(rae.azimuth_rad, core::deg_to_rad(30), 1e-12);
  EXPECT_NEAR(rae.elevation_rad, 0, 1e-12);
  EXPECT_FALSE(cam.project_brf({-1, 0, 0}).has_value());  // behind the camera
  EXPECT_TRUE(cam.in_fov_brf(core::deg_to_rad(40), 0));
  EXPECT_FALSE(cam.in_fov_brf(core::deg_to_rad(-10), 0));
}

TEST(CameraModel, AngleJacobianAtPrincipalPoint) {
  // Pinhole, boresight on the nose: at the principal point d az/du = 1/fx, d el/dv = -1/fy.
  const CameraModel cam(640, 480, {800, 700, 320, 240, 0}, {}, core::Mat3::Identity());
  const Eigen::Matrix2d j = cam.angle_jacobian({320, 240});
  EXPECT_NEAR(j(0, 0), 1.0 / 800, 1e-9);
  EXPECT_NEAR(j(1, 1), -1.0 / 700, 1e-9);
  EXPECT_NEAR(j(0, 1), 0, 1e-9);
  EXPECT_NEAR(j(1, 0), 0, 1e-9);
}

TEST(CameraModel, FromConfigAndErrors) {
  const auto c = config::Config::from_string(
      "width_px: 1280\nheight_px: 960\nfx_px: 1434.115\nfy_px: 1436.389\ncx_px: 643.563\n"
      "cy_px: 473.611\nskew: 0\nk1: -0.24\nk2: 0.201\np1: 0.001\np2: 0.002\nk3: 0\n"
      "alignment: {yaw_deg: 90, pitch_deg: 0, roll_deg: 0}\n",
      "cam.yaml");
  const CameraModel cam = CameraModel::from_config(c);
  EXPECT_EQ(cam.width(), 1280);
  EXPECT_DOUBLE_EQ(cam.distortion().k2, 0.201);
  const core::Rae rae = core::cartesian_to_rae(cam.pixel_to_brf_ray({643.563, 473.611}));
  EXPECT_NEAR(rae.azimuth_rad, core::kPi / 2, 1e-12);
  const auto bad = config::Config::from_string("width_px: 1280\nheight_px: 960\nfx_px: -3\n"
                                               "fy_px: 1\ncx_px: 0\ncy_px: 0\n", "bad.yaml");
  try {
    CameraModel::from_config(bad);
    FAIL() << "negative focal length accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("fx_px"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CameraModel(0, 10, {1, 1, 0, 0, 0}, {}, core::Mat3::Identity()), std::invalid_argument);
  EXPECT_THROW(CameraModel(10, 10, {1, 1, core::kNaN, 0, 0}, {}, core::Mat3::Identity()),
               std::invalid_argument);
  EXPECT_THROW(CameraModel(10, 10, {1, 1, 0, 0, 0}, {}, 2.0 * core::Mat3::Identity()),
               std::invalid_argument);
}
