#include "dsaa/tracking/tracker_config.hpp"

#include <dsaa/config/config.hpp>
#include <dsaa/core/units.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace dsaa::tracking {

namespace {
void require(bool ok, const char* field, const char* why) {
  if (!ok) throw std::invalid_argument(std::string("tracker config: ") + field + ": " + why);
}
int get_int(const config::Config& c, const std::string& key, int lo, int hi, int fallback) {
  const double v = c.get_range(key, lo, hi, fallback);
  if (v != std::floor(v)) c.fail(key, "must be an integer (got " + std::to_string(v) + ")");
  return int(v);
}
void validate_mode(const MotionModelConfig& m) {
  require(m.model == "white_jerk" || m.model == "singer", "imm_modes.model", "must be white_jerk or singer");
  require(m.jerk_psd_m2ps5 > 0, "imm_modes.jerk_psd_m2ps5", "must be > 0");
  require(m.singer_tau_s > 0, "imm_modes.singer_tau_s", "must be > 0");
  require(m.singer_sigma_accel_mps2 > 0, "imm_modes.singer_sigma_accel_mps2", "must be > 0");
  require(m.mean_sojourn_s > 0, "imm_modes.mean_sojourn_s", "must be > 0");
  require(m.initial_probability >= 0 && m.initial_probability <= 1, "imm_modes.initial_probability", "must be in [0, 1]");
  require(m.vertical_noise_scale >= 0 && m.vertical_noise_scale <= 100, "imm_modes.vertical_noise_scale", "must be in [0, 100]");
}

std::unique_ptr<MotionModel> make_model(const MotionModelConfig& m, double vertical_scale) {
  if (m.model == "singer") return std::make_unique<SingerModel>(m.singer_tau_s, m.singer_sigma_accel_mps2, vertical_scale);
  return std::make_unique<WhiteJerkModel>(m.jerk_psd_m2ps5, vertical_scale);
}
}  // namespace

void TrackerConfig::validate() const {
  require(motion_model == "white_jerk" || motion_model == "singer" || motion_model == "imm", "motion_model",
          "must be white_jerk, singer or imm");
  if (motion_model == "imm") {
    require(imm_modes.size() >= 2 && imm_modes.size() <= 8, "imm_modes", "needs 2 to 8 modes with motion_model imm");
    double sum = 0;
    for (const auto& m : imm_modes) {
      validate_mode(m);
      sum += m.initial_probability;
    }
    require(sum > 0, "imm_modes.initial_probability", "must not all be 0");
  }
  require(jerk_psd_m2ps5 > 0, "jerk_psd_m2ps5", "must be > 0");
  require(singer_tau_s > 0, "singer_tau_s", "must be > 0");
  require(singer_sigma_accel_mps2 > 0, "singer_sigma_accel_mps2", "must be > 0");
  require(vertical_noise_scale > 0 && vertical_noise_scale <= 100, "vertical_noise_scale", "must be in (0, 100]");
  require(init_velocity_prior == "relative" || init_velocity_prior == "intruder", "init_velocity_prior",
          "must be relative or intruder");
  require(init_vertical_velocity_sigma_mps > 0, "init_vertical_velocity_sigma_mps", "must be > 0");
  require(gate_probability > 0.5 && gate_probability < 1, "gate_probability", "must be in (0.5, 1)");
  require(confirm_window_scans >= 1 && confirm_window_scans <= 32, "confirm_window_scans", "must be in [1, 32]");
  require(confirm_hits >= 1 && confirm_hits <= confirm_window_scans, "confirm_hits", "must be in [1, confirm_window_scans]");
  require(max_misses_firm >= 1, "max_misses_firm", "must be >= 1");
  require(max_position_sigma_m > 0, "max_position_sigma_m", "must be > 0");
  require(confirm_max_speed_mps > 0, "confirm_max_speed_mps", "must be > 0");
  require(confirm_max_vertical_speed_mps > 0, "confirm_max_vertical_speed_mps", "must be > 0");
  require(confirm_min_score > -1000 && confirm_min_score < 1000, "confirm_min_score", "must be in (-1000, 1000)");
  require(detection_probability > 0 && detection_probability < 1, "detection_probability", "must be in (0, 1)");
  require(clutter_min_plots_per_scan > 0, "clutter_min_plots_per_scan", "must be > 0");
  require(clutter_smoothing_scans >= 1, "clutter_smoothing_scans", "must be >= 1");
  require(surveillance_azimuth_deg > 0 && surveillance_azimuth_deg <= 180, "surveillance_azimuth_deg", "must be in (0, 180]");
  require(surveillance_elevation_deg > 0 && surveillance_elevation_deg <= 90, "surveillance_elevation_deg", "must be in (0, 90]");
  require(eo_lock_timeout_s > 0, "eo_lock_timeout_s", "must be > 0");
  require(eo_lock_max_sigma_deg > 0, "eo_lock_max_sigma_deg", "must be > 0");
  require(eo_corroboration_window_s > 0, "eo_corroboration_window_s", "must be > 0");
  require(eo_corroboration_probability > 0.5 && eo_corroboration_probability < 1, "eo_corroboration_probability",
          "must be in (0.5, 1)");
  require(eo_corroboration_rate_dps >= 0, "eo_corroboration_rate_dps", "must be >= 0");
  require(eo_unlock_radar_scans >= 0, "eo_unlock_radar_scans", "must be >= 0");
  require(init_velocity_sigma_mps > 0, "init_velocity_sigma_mps", "must be > 0");
  require(init_accel_sigma_mps2 > 0, "init_accel_sigma_mps2", "must be > 0");
  require(oosm_window_s >= 0, "oosm_window_s", "must be >= 0");
  require(oosm_max_entries >= 1, "oosm_max_entries", "must be >= 1");
  require(nav_history_s > 0, "nav_history_s", "must be > 0");
  require(nav_max_extrapolation_s >= 0, "nav_max_extrapolation_s", "must be >= 0");
  require(time_jump_back_s > 0, "time_jump_back_s", "must be > 0");
  require(time_jump_forward_s > nav_max_extrapolation_s, "time_jump_forward_s", "must be > nav_max_extrapolation_s");
  require(eo_request_rate_hz >= 2 && eo_request_rate_hz <= 10, "eo_request_rate_hz", "must be in [2, 10]");
  require(bias_max_eo_age_s > 0, "bias_max_eo_age_s", "must be > 0");
  require(bias_min_eo_updates >= 0, "bias_min_eo_updates", "must be >= 0");
  require(bias_min_samples >= 1, "bias_min_samples", "must be >= 1");
  require(min_range_m > 0 && max_range_m > min_range_m, "min_range_m/max_range_m", "need 0 < min < max");
}

std::vector<std::unique_ptr<MotionModel>> TrackerConfig::make_motion_models() const {
  std::vector<std::unique_ptr<MotionModel>> out;
  if (motion_model == "imm") {
    for (const auto& m : imm_modes)
      out.push_back(make_model(m, m.vertical_noise_scale > 0 ? m.vertical_noise_scale : vertical_noise_scale));
    return out;
  }
  MotionModelConfig one;
  one.model = motion_model;
  one.jerk_psd_m2ps5 = jerk_psd_m2ps5;
  one.singer_tau_s = singer_tau_s;
  one.singer_sigma_accel_mps2 = singer_sigma_accel_mps2;
  out.push_back(make_model(one, vertical_noise_scale));
  return out;
}

Imm TrackerConfig::make_imm(const std::vector<std::unique_ptr<MotionModel>>& models) const {
  Imm imm = [&] {
    if (models.size() == 1) return Imm(*models.front());
    std::vector<const MotionModel*> ms;
    std::vector<double> sojourn, mu0;
    for (std::size_t i = 0; i < models.size(); ++i) {
      ms.push_back(models[i].get());
      sojourn.push_back(imm_modes.at(i).mean_sojourn_s);
      mu0.push_back(imm_modes.at(i).initial_probability);
    }
    return Imm(std::move(ms), std::move(sojourn), std::move(mu0));
  }();
  imm.set_attitude_floor(attitude_floor);
  if (heading_white_sigma_deg >= 0 && heading_drift_sigma_deg > 0) {
    const double sigma = core::deg_to_rad(heading_drift_sigma_deg);
    imm.set_angle_walk_psd(2 * sigma * sigma / heading_drift_tau_s);
  }
  return imm;
}

TrackerConfig load_tracker_config(const config::Config& c) {
  TrackerConfig t;
  c.check_keys({"motion_model", "jerk_psd_m2ps5", "singer_tau_s", "singer_sigma_accel_mps2", "gate_probability",
                "confirm_hits", "confirm_window_scans", "max_misses_firm", "max_position_sigma_m",
                "init_velocity_sigma_mps", "init_accel_sigma_mps2", "oosm_window_s", "oosm_max_entries",
                "nav_history_s", "nav_max_extrapolation_s", "time_jump_back_s", "time_jump_forward_s", "eo_request_rate_hz", "fuse_eo", "estimate_radar_bias",
                "correct_radar_bias", "bias_max_eo_age_s", "bias_min_eo_updates", "bias_min_samples", "max_range_m",
                "min_range_m", "use_track_score", "confirm_min_score", "detection_probability",
                "clutter_min_plots_per_scan", "clutter_smoothing_scans", "surveillance_azimuth_deg",
                "surveillance_elevation_deg", "eo_acquisition", "eo_lock_timeout_s", "eo_lock_max_sigma_deg",
                "eo_corroboration_window_s", "eo_corroboration_probability", "eo_corroboration_rate_dps",
                "eo_unlock_radar_scans", "vertical_noise_scale", "init_velocity_prior",
                "init_vertical_velocity_sigma_mps", "imm_modes", "confirm_max_speed_mps",
                "confirm_max_vertical_speed_mps", "attitude_floor", "fuse_range_rate",
                "heading_white_sigma_deg", "heading_drift_sigma_deg", "heading_drift_tau_s"});
  t.motion_model = c.get_enum("motion_model", {"white_jerk", "singer", "imm"}, t.motion_model);
  if (c.has("imm_modes")) {
    t.imm_modes.clear();
    for (const auto& m : c.list("imm_modes")) {
      m.check_keys({"model", "jerk_psd_m2ps5", "singer_tau_s", "singer_sigma_accel_mps2", "mean_sojourn_s",
                    "initial_probability", "vertical_noise_scale"});
      MotionModelConfig mc;
      mc.model = m.get_enum("model", {"white_jerk", "singer"}, mc.model);
      mc.jerk_psd_m2ps5 = m.get_positive("jerk_psd_m2ps5", mc.jerk_psd_m2ps5);
      mc.singer_tau_s = m.get_positive("singer_tau_s", mc.singer_tau_s);
      mc.singer_sigma_accel_mps2 = m.get_positive("singer_sigma_accel_mps2", mc.singer_sigma_accel_mps2);
      mc.mean_sojourn_s = m.get_positive("mean_sojourn_s", mc.mean_sojourn_s);
      mc.initial_probability = m.get_range("initial_probability", 0, 1, mc.initial_probability);
      if (m.has("vertical_noise_scale")) mc.vertical_noise_scale = m.get_range("vertical_noise_scale", 1e-4, 100, 1.0);
      t.imm_modes.push_back(mc);
    }
  }
  t.jerk_psd_m2ps5 = c.get_positive("jerk_psd_m2ps5", t.jerk_psd_m2ps5);
  t.singer_tau_s = c.get_positive("singer_tau_s", t.singer_tau_s);
  t.singer_sigma_accel_mps2 = c.get_positive("singer_sigma_accel_mps2", t.singer_sigma_accel_mps2);
  t.gate_probability = c.get_range("gate_probability", 0.9, 0.99999, t.gate_probability);
  t.confirm_window_scans = get_int(c, "confirm_window_scans", 1, 32, t.confirm_window_scans);
  t.confirm_hits = get_int(c, "confirm_hits", 1, t.confirm_window_scans, t.confirm_hits);
  t.max_misses_firm = get_int(c, "max_misses_firm", 1, 100, t.max_misses_firm);
  t.max_position_sigma_m = c.get_positive("max_position_sigma_m", t.max_position_sigma_m);
  t.use_track_score = c.get<bool>("use_track_score", t.use_track_score);
  t.confirm_min_score = c.get_range("confirm_min_score", -100, 100, t.confirm_min_score);
  t.confirm_max_speed_mps = c.get_positive("confirm_max_speed_mps", t.confirm_max_speed_mps);
  t.confirm_max_vertical_speed_mps = c.get_positive("confirm_max_vertical_speed_mps", t.confirm_max_vertical_speed_mps);
  t.detection_probability = c.get_range("detection_probability", 0.05, 0.999, t.detection_probability);
  t.clutter_min_plots_per_scan = c.get_range("clutter_min_plots_per_scan", 1e-6, 1e6, t.clutter_min_plots_per_scan);
  t.clutter_smoothing_scans = c.get_range("clutter_smoothing_scans", 1, 1000, t.clutter_smoothing_scans);
  t.surveillance_azimuth_deg = c.get_range("surveillance_azimuth_deg", 1, 180, t.surveillance_azimuth_deg);
  t.surveillance_elevation_deg = c.get_range("surveillance_elevation_deg", 1, 90, t.surveillance_elevation_deg);
  t.eo_acquisition = c.get<bool>("eo_acquisition", t.eo_acquisition);
  t.eo_lock_timeout_s = c.get_range("eo_lock_timeout_s", 0.05, 60, t.eo_lock_timeout_s);
  t.eo_lock_max_sigma_deg = c.get_range("eo_lock_max_sigma_deg", 0.01, 10, t.eo_lock_max_sigma_deg);
  t.eo_corroboration_window_s = c.get_range("eo_corroboration_window_s", 0.05, 5, t.eo_corroboration_window_s);
  t.eo_corroboration_probability = c.get_range("eo_corroboration_probability", 0.9, 0.99999, t.eo_corroboration_probability);
  t.eo_corroboration_rate_dps = c.get_range("eo_corroboration_rate_dps", 0, 30, t.eo_corroboration_rate_dps);
  t.eo_unlock_radar_scans = get_int(c, "eo_unlock_radar_scans", 0, 100, t.eo_unlock_radar_scans);
  t.vertical_noise_scale = c.get_range("vertical_noise_scale", 1e-4, 100, t.vertical_noise_scale);
  t.attitude_floor = c.get<bool>("attitude_floor", t.attitude_floor);
  t.fuse_range_rate = c.get<bool>("fuse_range_rate", t.fuse_range_rate);
  t.heading_white_sigma_deg = c.get_range("heading_white_sigma_deg", -1, 10, t.heading_white_sigma_deg);
  t.heading_drift_sigma_deg = c.get_range("heading_drift_sigma_deg", 0, 10, t.heading_drift_sigma_deg);
  t.heading_drift_tau_s = c.get_range("heading_drift_tau_s", 0.1, 3600, t.heading_drift_tau_s);
  t.init_velocity_prior = c.get_enum("init_velocity_prior", {"relative", "intruder"}, t.init_velocity_prior);
  t.init_velocity_sigma_mps = c.get_positive("init_velocity_sigma_mps", t.init_velocity_sigma_mps);
  t.init_vertical_velocity_sigma_mps = c.get_positive("init_vertical_velocity_sigma_mps", t.init_vertical_velocity_sigma_mps);
  t.init_accel_sigma_mps2 = c.get_positive("init_accel_sigma_mps2", t.init_accel_sigma_mps2);
  t.oosm_window_s = c.get_range("oosm_window_s", 0, 30, t.oosm_window_s);
  t.oosm_max_entries = get_int(c, "oosm_max_entries", 1, 1000, t.oosm_max_entries);
  t.nav_history_s = c.get_range("nav_history_s", 0.5, 120, t.nav_history_s);
  t.nav_max_extrapolation_s = c.get_range("nav_max_extrapolation_s", 0, 2, t.nav_max_extrapolation_s);
  t.time_jump_back_s = c.get_range("time_jump_back_s", 0.05, 3600, t.time_jump_back_s);
  t.time_jump_forward_s = c.get_range("time_jump_forward_s", 1, 86400, t.time_jump_forward_s);
  t.eo_request_rate_hz = c.get_range("eo_request_rate_hz", 2, 10, t.eo_request_rate_hz);
  t.fuse_eo = c.get<bool>("fuse_eo", t.fuse_eo);
  t.estimate_radar_bias = c.get<bool>("estimate_radar_bias", t.estimate_radar_bias);
  t.correct_radar_bias = c.get<bool>("correct_radar_bias", t.correct_radar_bias);
  t.bias_max_eo_age_s = c.get_positive("bias_max_eo_age_s", t.bias_max_eo_age_s);
  t.bias_min_eo_updates = get_int(c, "bias_min_eo_updates", 0, 1000, t.bias_min_eo_updates);
  t.bias_min_samples = get_int(c, "bias_min_samples", 1, 100000, t.bias_min_samples);
  t.min_range_m = c.get_positive("min_range_m", t.min_range_m);
  t.max_range_m = c.get_range("max_range_m", t.min_range_m, 100000, t.max_range_m);
  try {
    t.validate();
  } catch (const std::invalid_argument& e) {
    c.fail("", e.what());
  }
  return t;
}

}  // namespace dsaa::tracking
