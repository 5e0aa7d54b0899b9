#include "dsaa/camera/camera_settings.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace dsaa;
using namespace dsaa::camera;

namespace {
CameraSettings load_deploy(const std::string& id) {
  auto c = config::Config::load_file(std::string(DSAA_DEPLOY_DIR) + "/config/camera_" + id + ".yaml");
  return load_camera_settings(c.child("camera"));
}

std::string error_of(const std::string& yaml) {
  try {
    load_camera_settings(config::Config::from_string(yaml, "bad.yaml").child("camera"));
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

const char* kValid = R"(
camera:
  id: pan
  modality: panchromatic
  device: 127.0.0.11
  pixel_format: Mono8
  frame_rate_hz: 10
  exposure_s: 0.005
  model: {width_px: 1280, height_px: 960, fx_px: 1434.115, fy_px: 1436.389, cx_px: 643.563, cy_px: 473.611}
)";

std::string with(const std::string& from, const std::string& to) {
  std::string s = kValid;
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}
}  // namespace

TEST(CameraSettings, DeployedPanIsThesisTable34) {
  const auto s = load_deploy("pan");
  EXPECT_EQ(s.id, "pan");
  EXPECT_EQ(s.modality, Modality::Panchromatic);
  EXPECT_EQ(s.capture.pixel_format, gige::PixelFormat::Mono8);
  EXPECT_EQ(s.capture.region.width, 1280);
  EXPECT_EQ(s.capture.region.height, 960);
  EXPECT_DOUBLE_EQ(s.model.intrinsics().fx, 1434.115);
  EXPECT_DOUBLE_EQ(s.model.intrinsics().cy, 473.611);
  EXPECT_DOUBLE_EQ(s.model.distortion().k1, -0.240);
  EXPECT_DOUBLE_EQ(s.model.distortion().p2, 0.002);
  EXPECT_GE(s.capture.frame_rate_hz, 7.5);
  EXPECT_LE(s.capture.frame_rate_hz, 10.0);
}

TEST(CameraSettings, DeployedColorIsThesisTable35) {
  const auto s = load_deploy("color");
  EXPECT_EQ(s.capture.pixel_format, gige::PixelFormat::BayerRG8);
  EXPECT_DOUBLE_EQ(s.model.intrinsics().fx, 1448.752);
  EXPECT_DOUBLE_EQ(s.model.intrinsics().fy, 1451.470);
  EXPECT_DOUBLE_EQ(s.model.distortion().k2, 0.206);
}

// IR: 320x240, 24 x 18 deg, no distortion; the pair covers the visible camera's azimuth FOV.
TEST(CameraSettings, DeployedInfraredPairCoversTheVisibleAzimuthFov) {
  const auto l = load_deploy("ir_left"), r = load_deploy("ir_right"), pan = load_deploy("pan");
  for (const auto* s : {&l, &r}) {
    EXPECT_EQ(s->capture.pixel_format, gige::PixelFormat::Mono16);
    EXPECT_EQ(s->model.width(), 320);
    EXPECT_EQ(s->model.height(), 240);
    EXPECT_NEAR(s->model.fov_horizontal_rad() * 180 / M_PI, 24.0, 0.01);
    EXPECT_NEAR(s->model.fov_vertical_rad() * 180 / M_PI, 18.0, 0.01);
    EXPECT_EQ(s->model.distortion().k1, 0.0);
    EXPECT_LE(s->capture.frame_rate_hz, 30.0);
  }
  // Boresight azimuths: CRF X axis in BRF is the first row of the BRF->CRF rotation.
  const double az_l = std::atan2(l.model.alignment()(0, 1), l.model.alignment()(0, 0));
  const double az_r = std::atan2(r.model.alignment()(0, 1), r.model.alignment()(0, 0));
  EXPECT_LT(az_l, 0.0);  // left of the nose
  EXPECT_GT(az_r, 0.0);
  const double half = 0.5 * l.model.fov_horizontal_rad();
  const double covered_lo = az_l - half, covered_hi = az_r + half;
  EXPECT_LE(az_r - half, az_l + half + 1e-6);  // no gap (fx rounded to 1e-3 px)
  const double pan_half = 0.5 * pan.model.fov_horizontal_rad();
  EXPECT_LE(covered_lo, -pan_half + 0.02);  // within 1.15 deg of the visible edges (2 x 24 < 50 deg)
  EXPECT_GE(covered_hi, pan_half - 0.02);
}

TEST(CameraSettings, ValidBlockLoads) {
  const auto s = load_camera_settings(config::Config::from_string(kValid).child("camera"));
  EXPECT_EQ(s.capture.device, "127.0.0.11");
  EXPECT_EQ(s.capture.region.x, 0);
  EXPECT_EQ(s.capture.region.width, 1280);
}

TEST(CameraSettings, BadValuesNameTheKey) {
  EXPECT_NE(error_of(with("pixel_format: Mono8", "pixel_format: RGB10")).find(
                "key 'camera.pixel_format': 'RGB10' is not a supported pixel format"),
            std::string::npos);
  EXPECT_NE(error_of(with("pixel_format: Mono8", "pixel_format: Mono16")).find(
                "does not suit a panchromatic camera (use Mono8)"),
            std::string::npos);
  EXPECT_NE(error_of(with("width_px: 1280", "width_px: 2560")).find("exceeds the 1280x960"),
            std::string::npos);
  EXPECT_NE(error_of(with("frame_rate_hz: 10", "frame_rate_hz: .nan")).find("camera.frame_rate_hz"),
            std::string::npos);
  EXPECT_NE(error_of(with("exposure_s: 0.005", "exposure_s: 0.5")).find("camera.exposure_s"),
            std::string::npos);
  EXPECT_NE(error_of(with("device: 127.0.0.11", "device: ''")).find("camera.device"),
            std::string::npos);
  EXPECT_NE(error_of(with("  id: pan\n", "  id: pan\n  colour: 1\n")).find("colour"), std::string::npos);
  EXPECT_NE(error_of(with("model:", "region: {x_px: 100, width_px: 1280}\n  model:")).find("region does not fit"),
            std::string::npos);
}
