// Tracker settings (deploy/config/fusion.yaml, section "tracker"; keys in docs/fusion.md).
#pragma once

#include "dsaa/tracking/motion_model.hpp"

#include <memory>
#include <string>

namespace dsaa::config { class Config; }

namespace dsaa::tracking {

struct TrackerConfig {
  // Process model.
  std::string motion_model = "white_jerk";  // white_jerk | singer
  double jerk_psd_m2ps5 = 0.5;              // white_jerk: jerk power spectral density
  double singer_tau_s = 20.0;               // singer: manoeuvre time constant
  double singer_sigma_accel_mps2 = 3.0;     // singer: stationary acceleration 1-sigma
  // Gating and track management (thesis 3.3: firm after 3 detections in 5 scans).
  double gate_probability = 0.997;
  int confirm_hits = 3;
  int confirm_window_scans = 5;
  int max_misses_firm = 4;                 // consecutive scans without a plot -> deleted
  double max_position_sigma_m = 1500.0;    // predicted position 1-sigma (largest axis) -> deleted
  // Initiation from one radar plot.
  double init_velocity_sigma_mps = 80.0;
  double init_accel_sigma_mps2 = 3.0;
  // Late measurements and navigation.
  double oosm_window_s = 3.0;
  int oosm_max_entries = 64;
  double nav_history_s = 10.0;
  double nav_max_extrapolation_s = 0.25;
  // EO cueing.
  double eo_request_rate_hz = 5.0;         // [2, 10]
  bool fuse_eo = true;
  // Radar misalignment.
  bool estimate_radar_bias = true;
  bool correct_radar_bias = false;
  double bias_max_eo_age_s = 0.5;          // a plot's residual counts when the track had EO this recently
  int bias_min_eo_updates = 5;             // and at least this many EO updates
  int bias_min_samples = 10;               // estimate valid after this many residuals
  // Input validation limits.
  double max_range_m = 20000.0;
  double min_range_m = 1.0;

  /// Checks every value; throws std::invalid_argument naming the field.
  void validate() const;
  std::unique_ptr<MotionModel> make_motion_model() const;
};

/// Reads a TrackerConfig from a config node (unknown keys are errors; missing keys keep the
/// defaults above). Throws config::ConfigError naming file and key.
TrackerConfig load_tracker_config(const config::Config& node);

}  // namespace dsaa::tracking
