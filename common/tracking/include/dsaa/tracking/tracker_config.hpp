// Tracker settings (deploy/config/fusion.yaml, section "tracker"; keys in docs/fusion.md).
#pragma once

#include "dsaa/tracking/imm.hpp"
#include "dsaa/tracking/motion_model.hpp"

#include <memory>
#include <string>
#include <vector>

namespace dsaa::config { class Config; }

namespace dsaa::tracking {

/// One motion model: the tracker's single model, or one mode of its IMM.
struct MotionModelConfig {
  std::string model = "white_jerk";      // white_jerk | singer
  double jerk_psd_m2ps5 = 0.5;           // white_jerk: jerk power spectral density
  double singer_tau_s = 20.0;            // singer: manoeuvre time constant
  double singer_sigma_accel_mps2 = 3.0;  // singer: stationary acceleration 1-sigma
  double mean_sojourn_s = 20.0;          // IMM: mean time spent in this mode
  double initial_probability = 0.5;      // IMM: the mode's probability for a new track
  double vertical_noise_scale = 0;       // IMM: this mode's down-axis scale (0: TrackerConfig's)
};

struct TrackerConfig {
  // Process model: one model (white_jerk, singer) or an IMM of the modes in imm_modes.
  std::string motion_model = "white_jerk";  // white_jerk | singer | imm
  double jerk_psd_m2ps5 = 0.5;              // white_jerk: jerk power spectral density
  double singer_tau_s = 20.0;               // singer: manoeuvre time constant
  double singer_sigma_accel_mps2 = 3.0;     // singer: stationary acceleration 1-sigma
  std::vector<MotionModelConfig> imm_modes; // imm: at least two
  double vertical_noise_scale = 1.0;        // down-axis process noise = this x the horizontal one (every model)
  // Gating and track management (thesis 3.3: firm after 3 detections in 5 scans).
  double gate_probability = 0.997;
  int confirm_hits = 3;
  int confirm_window_scans = 5;
  int max_misses_firm = 4;                 // consecutive scans without a plot -> deleted
  double max_position_sigma_m = 1500.0;    // predicted position 1-sigma (largest axis) -> deleted
  // Track score for confirmation (SPRT-style log-likelihood ratio, docs/fusion.md "Clutter"):
  // a tentative track becomes firm at confirm_hits of confirm_window_scans AND a score of at
  // least confirm_min_score. Per scan: hit ln(P_D) - d2/2 - ln det(2 pi S)/2 - ln(lambda),
  // miss ln(1 - P_D P_G), with lambda the clutter density in radar measurement space
  // [1/(m rad^2)] estimated from the plots no firm track took, over the surveillance volume.
  bool use_track_score = true;
  double confirm_min_score = 8.0;              // [nats]
  // Velocity gate at confirmation (needs the own-ship velocity in NavSample): a tentative track
  // with M of N whose intruder velocity (relative + own-ship) is faster than these stays
  // tentative (counted confirm_implausible).
  double confirm_max_speed_mps = 1000.0;           // horizontal ground speed
  double confirm_max_vertical_speed_mps = 1000.0;  // climb or descent
  double detection_probability = 0.9;          // P_D in the score
  double clutter_min_plots_per_scan = 1.0;     // floor of the clutter estimate (plots / scan / volume)
  double clutter_smoothing_scans = 10.0;       // exponential average of the per-scan estimate
  double surveillance_azimuth_deg = 110.0;     // half-width of the radar field of regard (BRF)
  double surveillance_elevation_deg = 15.0;    // half-height
  // Initiation from one radar plot. The velocity prior is on the relative velocity (zero mean),
  // or, with init_velocity_prior "intruder" and navigation carrying the own-ship velocity, on
  // the intruder's own velocity (zero mean; horizontal sigma init_velocity_sigma_mps, vertical
  // init_vertical_velocity_sigma_mps): v_rel = -v_own.
  std::string init_velocity_prior = "relative";  // relative | intruder
  double init_velocity_sigma_mps = 80.0;
  double init_vertical_velocity_sigma_mps = 80.0;
  double init_accel_sigma_mps2 = 3.0;
  // The attitude floor (apply_attitude_floor): after each update the position covariance across
  // the line of sight is at least what the navigation's attitude sigma makes there, because that
  // error is bias and slow drift, common to all of a track's measurements (an EO-locked track
  // otherwise averages it away and its NEES grows).
  bool attitude_floor = false;
  // The heading split (docs/fusion.md "Heading split"): the part of the
  // navigation's heading sigma that is white, at most this [deg], is the only heading term of a
  // measurement's R; the correlated rest (bias, slow drift) turns what radar and cameras see
  // alike about the down axis, so the filter tracks the intruder as the sensors see it through
  // the navigation heading, and that rest is added to the reported covariance (position and
  // velocity). Pitch and roll stay whole in R (and under attitude_floor). Negative: off.
  double heading_white_sigma_deg = -1;
  // With the split: the heading's slow drift, a Gauss-Markov error of this sigma [deg] and time
  // constant [s] (the navigation's own figures), walks the line of sight the sensors see; the
  // prediction covers it (Predictor::set_angle_walk_psd, PSD 2 sigma^2 / tau). 0: none.
  double heading_drift_sigma_deg = 0;
  double heading_drift_tau_s = 20;
  // Fuse the radar plots' Doppler range rate (RadarPlotInput::range_rate_mps, when given) after
  // their position, and into a new track's velocity; a rate whose innovation fails the 0.999
  // chi-square gate is dropped (the position is still used).
  bool fuse_range_rate = false;
  // The id of the first track; the following ones count up (wrapping past 2^32 - 1 to 1). Not a
  // config key: the fusion service sets it from the wall clock in ms, so ids stay unique across
  // a restart (docs/fusion.md, "Track ids").
  uint32_t first_track_id = 1;
  // Late measurements and navigation.
  double oosm_window_s = 3.0;
  int oosm_max_entries = 64;
  double nav_history_s = 10.0;
  double nav_max_extrapolation_s = 0.25;
  // Time base discontinuities (Tracker::add_nav): a navigation sample this much older than the
  // newest, or this much newer, means the clock stepped (a restarted time source, a GPS time
  // step): every track and the navigation history are dropped and tracking starts again.
  double time_jump_back_s = 1.0;
  double time_jump_forward_s = 30.0;
  // EO cueing.
  double eo_request_rate_hz = 5.0;         // [2, 10]
  bool fuse_eo = true;
  // EO acquisition (docs/fusion.md "EO acquisition"): without an EO lock (no EO fused for
  // eo_lock_timeout_s, or the predicted angular sigma above eo_lock_max_sigma_deg) an answer is
  // held, and fused (both, in time order) only when the next answer on the track, within
  // eo_corroboration_window_s, agrees with it: the difference of their residuals passes a
  // chi-square test (eo_corroboration_probability, 2 dof) on both EO noises plus
  // (eo_corroboration_rate_dps * dt)^2. An answer never corroborated is dropped (counted).
  bool eo_acquisition = true;
  double eo_lock_timeout_s = 1.0;
  double eo_lock_max_sigma_deg = 0.5;
  double eo_corroboration_window_s = 0.5;
  double eo_corroboration_probability = 0.99;
  double eo_corroboration_rate_dps = 1.0;
  // Reverse check: a locked track whose nearby radar plots fall outside its gate for this many
  // consecutive scans, while EO keeps being fused, loses the lock; EO answers are then refused
  // until a radar plot is associated again (0 disables).
  int eo_unlock_radar_scans = 3;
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
  /// The single model, or the IMM's modes in order.
  std::vector<std::unique_ptr<MotionModel>> make_motion_models() const;
  /// The estimator over `models` (from make_motion_models()): a plain EKF for one.
  Imm make_imm(const std::vector<std::unique_ptr<MotionModel>>& models) const;
};

/// Reads a TrackerConfig from a config node (unknown keys are errors; missing keys keep the
/// defaults above). Throws config::ConfigError naming file and key.
TrackerConfig load_tracker_config(const config::Config& node);

}  // namespace dsaa::tracking
