// Loading and validating renderer configuration.
#include <gtest/gtest.h>

#include <cmath>

#include "dsaa/render/scene.hpp"

using namespace dsaa::render;
using dsaa::config::Config;
using dsaa::config::ConfigError;

TEST(SceneConfig, EnvironmentFromYaml) {
  const Config c = Config::from_string(R"(
seed: 42
sky_mean_dn: 150
cloud_cover: 0.4
glare_saturation_radius_deg: 10
haze: {sea_level_visibility_m: 5000}
sun: {azimuth_deg: 90, elevation_deg: 30}
thermal: {air_temperature_k: 270}
)", "env.yaml");
  const Environment e = environment_from_config(c);
  EXPECT_EQ(e.seed, 42u);
  EXPECT_DOUBLE_EQ(e.sky_mean_dn, 150);
  EXPECT_DOUBLE_EQ(e.cloud_cover, 0.4);
  EXPECT_NEAR(e.glare_saturation_radius_rad, 10 * M_PI / 180, 1e-12);
  EXPECT_DOUBLE_EQ(e.haze.sea_level_visibility_m, 5000);
  EXPECT_NEAR(e.sun.azimuth_ned_rad, M_PI / 2, 1e-12);
  EXPECT_NEAR(e.sun.elevation_rad, M_PI / 6, 1e-12);
  EXPECT_DOUBLE_EQ(e.thermal.air_temperature_k, 270);
  EXPECT_DOUBLE_EQ(e.ground_mean_dn, Environment{}.ground_mean_dn);  // default kept
}

TEST(SceneConfig, BadValuesNameTheKey) {
  auto msg = [](const std::string& yaml) {
    try {
      environment_from_config(Config::from_string(yaml, "env.yaml"));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(msg("cloud_cover: 1.5").find("cloud_cover"), std::string::npos);
  EXPECT_NE(msg("sky_mean_dn: abc").find("sky_mean_dn"), std::string::npos);
  EXPECT_NE(msg("sky_mean: 3").find("sky_mean"), std::string::npos);  // unknown key (typo)
  EXPECT_NE(msg("haze: {sea_level_visibility_m: -3}").find("sea_level_visibility_m"), std::string::npos);
  EXPECT_NE(msg("cloud_cover: 1.5").find("env.yaml"), std::string::npos);
}

TEST(SceneConfig, SensorFromYaml) {
  const SensorModel s = sensor_from_config(Config::from_string("modality: thermal\nnetd_k: 0.04\nnoise: false\n"));
  EXPECT_EQ(s.modality, Modality::kThermal);
  EXPECT_DOUBLE_EQ(s.netd_k, 0.04);
  EXPECT_FALSE(s.noise);
  EXPECT_THROW(sensor_from_config(Config::from_string("modality: xray\n")), ConfigError);
  EXPECT_THROW(sensor_from_config(Config::from_string("modality: color\nblur_sigma_px: 9\n")), ConfigError);
}

TEST(SceneConfig, ValidationNamesTheField) {
  OwnShipPose p;
  p.pitch_rad = NAN;
  try {
    validate(p);
    FAIL() << "NaN pitch accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pitch"), std::string::npos);
  }
  p = OwnShipPose{};
  p.height_agl_m = -5;
  EXPECT_THROW(validate(p), std::invalid_argument);
  Environment e;
  e.cloud_cover = -0.1;
  EXPECT_THROW(validate(e), std::invalid_argument);
  Intruder i;
  i.velocity_ned_mps.x() = INFINITY;
  EXPECT_THROW(validate(i), std::invalid_argument);
}

#include "dsaa/render/renderer.hpp"

TEST(SceneConfig, RenderSetupFromOneBlock) {
  const Config c = Config::from_string(R"(
camera: {width_px: 320, height_px: 240, fx_px: 752.0, fy_px: 752.0, cx_px: 159.5, cy_px: 119.5,
         alignment: {yaw_deg: 12}}
sensor: {modality: thermal, netd_k: 0.06}
environment: {cloud_cover: 0.2, seed: 9}
)", "ir_left.yaml");
  const RenderSetup s = render_setup_from_config(c);
  EXPECT_EQ(s.camera.width(), 320);
  EXPECT_DOUBLE_EQ(s.camera.intrinsics().fx, 752.0);
  EXPECT_EQ(s.sensor.modality, Modality::kThermal);
  EXPECT_DOUBLE_EQ(s.sensor.netd_k, 0.06);
  EXPECT_DOUBLE_EQ(s.environment.cloud_cover, 0.2);
  EXPECT_EQ(s.environment.seed, 9u);
  // Camera yawed 12 deg right: the BRF nose direction maps to negative CRF Y.
  EXPECT_NEAR(s.camera.alignment()(1, 0), -std::sin(12 * M_PI / 180), 1e-12);

  auto msg = [](const std::string& yaml) {
    try {
      render_setup_from_config(Config::from_string(yaml, "cam.yaml"));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(msg("sensor: {modality: color}").find("camera"), std::string::npos);
  EXPECT_NE(msg("camera: {width_px: 10, height_px: 10, fx_px: 10, fy_px: 10, cx_px: 5, cy_px: 5}\n"
                "sensor: {modality: sonar}")
                .find("sensor.modality"),
            std::string::npos);
  EXPECT_NE(msg("camera: {width_px: 10, height_px: 10, fx_px: 10, fy_px: 10, cx_px: 5, cy_px: 5}\n"
                "sensor: {modality: color}\nlens: 3")
                .find("lens"),
            std::string::npos);
}
