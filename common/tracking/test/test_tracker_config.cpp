#include "dsaa/tracking/tracker_config.hpp"

#include <dsaa/config/config.hpp>

#include <gtest/gtest.h>

#include <string>

using namespace dsaa::tracking;
using dsaa::config::Config;
using dsaa::config::ConfigError;

namespace {
std::string error_of(const std::string& yaml) {
  try {
    load_tracker_config(Config::from_string(yaml, "fusion.yaml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(TrackerConfig, DeployedFileLoads) {
  const Config c = Config::load_file(std::string(DSAA_DEPLOY_DIR) + "/config/fusion.yaml");
  const TrackerConfig t = load_tracker_config(c.child("tracker"));
  EXPECT_EQ(t.confirm_hits, 3);
  EXPECT_EQ(t.confirm_window_scans, 5);
  EXPECT_GE(t.eo_request_rate_hz, 2.0);
  EXPECT_LE(t.eo_request_rate_hz, 10.0);
  EXPECT_NO_THROW(t.validate());
}

TEST(TrackerConfig, ValuesAndDefaults) {
  const TrackerConfig t = load_tracker_config(Config::from_string("motion_model: singer\nsinger_tau_s: 7\n"));
  EXPECT_EQ(t.motion_model, "singer");
  EXPECT_DOUBLE_EQ(t.singer_tau_s, 7.0);
  EXPECT_EQ(t.make_motion_models().front()->name(), "singer");
  EXPECT_EQ(t.confirm_hits, TrackerConfig{}.confirm_hits);
}

TEST(TrackerConfig, BadValuesNameTheKey) {
  EXPECT_NE(error_of("eo_request_rate_hz: 20\n").find("eo_request_rate_hz"), std::string::npos);
  EXPECT_NE(error_of("motion_model: kalman\n").find("motion_model"), std::string::npos);
  EXPECT_NE(error_of("confirm_hits: 6\nconfirm_window_scans: 5\n").find("confirm_hits"), std::string::npos);
  EXPECT_NE(error_of("confirm_hits: 2.5\n").find("integer"), std::string::npos);
  EXPECT_NE(error_of("jerk_psd_m2ps5: -1\n").find("jerk_psd_m2ps5"), std::string::npos);
  EXPECT_NE(error_of("gate_probabilty: 0.99\n").find("gate_probabilty"), std::string::npos);  // typo
  EXPECT_NE(error_of("jerk_psd_m2ps5: .nan\n").find("jerk_psd_m2ps5"), std::string::npos);
}

TEST(TrackerConfig, ScoreAndEoAcquisitionKeys) {
  const TrackerConfig t = load_tracker_config(Config::from_string(
      "use_track_score: false\nconfirm_min_score: 5\neo_acquisition: false\neo_corroboration_window_s: 0.8\n"
      "eo_unlock_radar_scans: 0\n"));
  EXPECT_FALSE(t.use_track_score);
  EXPECT_DOUBLE_EQ(t.confirm_min_score, 5.0);
  EXPECT_FALSE(t.eo_acquisition);
  EXPECT_DOUBLE_EQ(t.eo_corroboration_window_s, 0.8);
  EXPECT_EQ(t.eo_unlock_radar_scans, 0);
  EXPECT_TRUE(TrackerConfig{}.eo_acquisition);
  EXPECT_NE(error_of("eo_corroboration_probability: 1.5\n").find("eo_corroboration_probability"), std::string::npos);
  EXPECT_NE(error_of("detection_probability: 0\n").find("detection_probability"), std::string::npos);
}

TEST(TrackerConfig, ImmModesAndInitiationKeys) {
  const TrackerConfig t = load_tracker_config(Config::from_string(
      "motion_model: imm\n"
      "imm_modes:\n"
      "  - {model: singer, singer_tau_s: 2, singer_sigma_accel_mps2: 0.5, mean_sojourn_s: 30, initial_probability: 0.6}\n"
      "  - {model: white_jerk, jerk_psd_m2ps5: 1, mean_sojourn_s: 8, initial_probability: 0.4, vertical_noise_scale: 0.01}\n"
      "vertical_noise_scale: 0.1\ninit_velocity_prior: intruder\ninit_vertical_velocity_sigma_mps: 5\n"
      "confirm_max_vertical_speed_mps: 15\n"));
  ASSERT_EQ(t.imm_modes.size(), 2u);
  EXPECT_EQ(t.imm_modes[1].model, "white_jerk");
  EXPECT_DOUBLE_EQ(t.imm_modes[1].mean_sojourn_s, 8.0);
  const auto models = t.make_motion_models();
  ASSERT_EQ(models.size(), 2u);
  EXPECT_DOUBLE_EQ(models[0]->vertical_noise_scale(), 0.1);   // the tracker's
  EXPECT_DOUBLE_EQ(models[1]->vertical_noise_scale(), 0.01);  // the mode's own
  const Imm imm = t.make_imm(models);
  EXPECT_EQ(imm.size(), 2u);
  EXPECT_NEAR(imm.initial(GaussianState{}).mu[0], 0.6, 1e-12);
  EXPECT_EQ(t.init_velocity_prior, "intruder");
  EXPECT_DOUBLE_EQ(t.confirm_max_vertical_speed_mps, 15.0);
  EXPECT_NE(error_of("motion_model: imm\n").find("imm_modes"), std::string::npos);  // needs modes
  EXPECT_NE(error_of("motion_model: imm\nimm_modes:\n  - {model: singer, mean_sojourn_s: 0}\n  - {model: singer}\n")
                .find("mean_sojourn_s"), std::string::npos);
  EXPECT_NE(error_of("imm_modes:\n  - {model: kalman}\n").find("model"), std::string::npos);
  EXPECT_NE(error_of("imm_modes:\n  - {modell: singer}\n").find("modell"), std::string::npos);  // typo
  EXPECT_NE(error_of("init_velocity_prior: absolute\n").find("init_velocity_prior"), std::string::npos);
  EXPECT_NE(error_of("vertical_noise_scale: 0\n").find("vertical_noise_scale"), std::string::npos);
  // The attitude floor: off by default, passed to the estimator (one mode or several).
  EXPECT_FALSE(imm.attitude_floor());
  const TrackerConfig fl = load_tracker_config(Config::from_string("attitude_floor: true\n"));
  EXPECT_TRUE(fl.make_imm(fl.make_motion_models()).attitude_floor());
  EXPECT_NE(error_of("attitude_floor: maybe\n").find("attitude_floor"), std::string::npos);
}

TEST(TrackerConfig, HeadingSplitKeys) {
  const TrackerConfig t = load_tracker_config(
      Config::from_string("heading_white_sigma_deg: 0.02\nheading_drift_sigma_deg: 0.1\nheading_drift_tau_s: 20\n"));
  EXPECT_DOUBLE_EQ(t.heading_white_sigma_deg, 0.02);
  EXPECT_DOUBLE_EQ(t.heading_drift_sigma_deg, 0.1);
  EXPECT_DOUBLE_EQ(t.heading_drift_tau_s, 20.0);
  EXPECT_LT(TrackerConfig{}.heading_white_sigma_deg, 0.0);  // off by default
  EXPECT_NE(error_of("heading_drift_tau_s: 0\n").find("heading_drift_tau_s"), std::string::npos);
  EXPECT_NE(error_of("heading_white_sigma_deg: 20\n").find("heading_white_sigma_deg"), std::string::npos);
}
