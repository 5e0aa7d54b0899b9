// The single-process DSAA chain of batch mode (issue 8 section 4), DDS-free: scenario engine
// (50 Hz truth, closed loop through the autopilot), navigation error model, radar model (plots
// per scan), tracker (10 Hz reports, EO cues for firm tracks), EO processing of each cue on the
// rendered search window only (Renderer::render_window gives the same pixels as the full frame),
// and the avoidance logic. The same library calls as services/{scenario,navigation,radar_sim,
// fusion,eo_detection,avoidance}; the message glue those services hold is reproduced here.
// Time is simulated; the only clock read is the wall time of each EO processing (the latency
// figure), injected as a core::Clock.
#pragma once
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>
#include "dsaa/autopilot/ownship_autopilot.hpp"
#include "dsaa/avoid/avoidance.hpp"
#include "dsaa/avoid/avoidance_inputs.hpp"
#include "dsaa/core/clock.hpp"
#include "dsaa/radar/radar_model.hpp"
#include "dsaa/render/scene.hpp"
#include "dsaa/sim/encounter.hpp"
#include "dsaa/sim/engine.hpp"
#include "dsaa/sim/nav_errors.hpp"
#include "dsaa/tracking/reference_tracker.hpp"
#include "dsaa/tracking/tracker_config.hpp"
#include "dsaa/vision/camera_model.hpp"
#include "dsaa/eo/processor.hpp"
#include "dsaa/evaluation/definition.hpp"
#include "dsaa/vision/detector.hpp"

namespace dsaa::pipeline {


struct PipelineConfig {
  uint64_t seed = 1;
  double truth_rate_hz = 50;
  double report_rate_hz = 10;          // tracker reports, EO cues and avoidance cycles
  double camera_frame_rate_hz = 10;    // renderer frame index = round(t * rate)
  evaluation::EvaluationDefinition evaluation;  // sources.evaluation: the same definition as dsaa-report's
  bool closed_loop = true;             // the own-ship flies the avoidance commands
  bool eo_enabled = true;              // false: radar-only (no EO cue is answered; dsaa-batch --no-eo)
  sim::RcsTable rcs;                   // radar_sim.rcs_m2
  eo::EoConfig eo;                     // eo_detection.yaml: cameras (in order of preference), detectors, EO rules
  std::vector<render::SensorModel> sensors;  // the renderer's sensor of each EO camera, same order
  /// batch.scene_cameras: camera id -> the model its scene is rendered with (the true camera),
  /// while the EO processor keeps eo_detection's (e.g. a calibration's result); by default both
  /// are eo_detection's.
  std::map<std::string, vision::CameraModel> scene_models;
  radar::RadarModelConfig radar;
  sim::NavErrorConfig nav;
  tracking::TrackerConfig tracker;
  bool reference_tracker = false;      // true: the textbook ReferenceTracker instead (dsaa-batch --tracker reference)
  tracking::ReferenceTrackerConfig reference;
  render::Environment environment;
  avoid::AvoidanceServiceConfig avoidance;  // avoidance.yaml's block, as the service reads it
};

/// deploy/config/batch.yaml (docs/batch.md lists the keys): a `batch` block and `sources`, the
/// services' own config files (navigation, radar_sim, fusion, eo_detection, avoidance,
/// scene_projector) read for the same sections the services read, and the evaluation definition
/// (evaluation.yaml, dsaa-report's). Relative paths are resolved
/// against the referring file's folder. Throws config::ConfigError naming the key.
PipelineConfig load_pipeline_config(const std::string& path);

/// What one encounter gives: the summary row and the raw samples the ALL row pools.
struct EncounterResult {
  std::string encounter;
  double duration_s = 0;
  std::size_t eo_requests = 0, eo_correct = 0, eo_missed = 0, eo_false_alarms = 0;
  std::size_t radar_scans = 0, firm_tracks = 0, eo_fused = 0;
  std::optional<double> first_eo_detection_range_m;
  std::vector<double> radar_az_err, radar_el_err;  // [rad] useful plots minus truth
  std::vector<double> fused_az_err, fused_el_err;  // [rad] firm tracks minus truth (10 Hz)
  std::vector<double> eo_az_err, eo_el_err;        // [rad] correct EO answers minus truth
  std::vector<double> fused_eo_aided_az_err, fused_eo_aided_el_err;  // [rad] the firm samples with an EO update < 1 s old
  std::vector<double> eo_latency_s;                // wall time of EO processing per request (rendering excluded)
  // The search region against truth: cues answered on a camera whose frame shows the cued
  // intruder (visible, in the image), how many regions held its truth pixel, and how many of
  // those were answered horizon clutter.
  std::size_t eo_truth_in_view = 0, eo_region_has_truth = 0, eo_horizon_clutter_on_truth = 0;
  std::size_t eo_scored_3km = 0, eo_correct_3km = 0, eo_false_3km = 0;  // scored answers with the truth within 3 km
  std::size_t eo_multi_frame = 0;                  // answers that integrated more than one frame
  // Firm-track accuracy of the relative state (evaluation::track_accuracy), pooled by sums.
  std::size_t track_samples = 0;                   // firm samples associated to an intruder
  double track_pos_sq_sum_m2 = 0, track_vel_sq_sum_m2ps2 = 0;  // sums of |p err|^2, |v err|^2
  std::size_t nees_samples = 0;                    // samples with a positive definite covariance
  double nees_sum = 0;                             // sum of the 6-dof NEES
  // The gain of the cameras on the state (evaluation::eo_aided_against_radar_only): the EO-aided
  // firm samples against a radar-only shadow tracker (same config, same plots, no EO) at the same
  // instants; sums of squares pooled like the others. The shadow runs whenever EO does.
  std::size_t eo_aided_pairs = 0;
  double eo_aided_pos_sq_sum_m2 = 0, eo_aided_vel_sq_sum_m2ps2 = 0;
  double radar_only_pos_sq_sum_m2 = 0, radar_only_vel_sq_sum_m2ps2 = 0;
  std::size_t eo_aided_nees_samples = 0;           // EO-aided samples with a positive definite covariance
  double eo_aided_nees_sum = 0;
  double min_true_sep_m = 0;
  std::optional<double> first_alert_time_s;
  int first_alert_level = 0;
  int max_alert_level = 0;
  int alert_dropouts = 0;  // alert level > 0 -> 0 while the truth still threatens well clear
  bool nmac = false;
  std::size_t nmac_count = 0;                      // encounters with an NMAC (ALL row)
  double wall_s = 0;                               // wall time of the whole run
  double render_wall_s = 0;                        // of which rendering the cameras' regions
};

/// Runs one encounter to its end. `wall` times the EO processing and the run.
EncounterResult run_encounter(const sim::Encounter& e, const PipelineConfig& cfg, uint64_t seed,
                              const core::Clock& wall);

/// Per-encounter seed from the run seed and the encounter name (independent of job order).
uint64_t encounter_seed(uint64_t run_seed, const std::string& name);

// The batch chain's own conversions between the libraries, where the services convert messages
// (the per-core parity tests feed both the same inputs: docs/testing.md, "Per-core parity").
/// A navigation solution at `t_ns` as the tracker takes it (fusion: NavState -> NavSample).
tracking::NavSample nav_sample(int64_t t_ns, const sim::NavSolution& nav);
/// A radar model's scan as the tracker takes it (radar -> dsaa/radar/plots -> fusion).
tracking::RadarScanInput scan_input(const radar::PlotBatch& batch);
/// Tracker reports as avoidance takes them (fusion's dsaa/tracks -> avoidance: relative state,
/// its (position, velocity) covariance, the status).
std::vector<avoid::TrackInput> track_inputs(const std::vector<tracking::TrackReport>& reports);

/// The ALL row: counts summed, errors and latencies pooled, minimum separation the smallest,
/// first detection range the largest, alert level the highest, nmac the number of encounters
/// with one; first_alert_time_s empty.
EncounterResult combine(const std::vector<EncounterResult>& rs);

std::string csv_header();
/// One CSV row; empty cells for figures without data. `all_row` formats the ALL conventions.
std::string csv_row(const EncounterResult& r, bool all_row = false);

/// Sample standard deviation in degrees of radian errors (NaN when fewer than 2).
double std_deg(const std::vector<double>& v);

}  // namespace dsaa::pipeline
