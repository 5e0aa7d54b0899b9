// The evaluation definition (docs/evaluation.md, "The evaluation definition"): what counts as a
// useful radar plot, which tracks are scored and against which intruder, when an EO answer is
// correct. One definition, read from one file (deploy/config/evaluation.yaml, block
// `evaluation`) by dsaa-report (recordings of the multi-process system) and dsaa-batch (the
// single-process chain), so the figures of the two runners are comparable.
#pragma once

#include <string>

#include "dsaa/config/config.hpp"
#include "dsaa/evaluation/metrics.hpp"

namespace dsaa::evaluation {

/// The track states of the tracker's output, as the evaluation sees them.
enum class TrackState { Tentative, Firm, Coasting, Deleted };

struct EvaluationDefinition {
  /// A radar plot is useful (scored for the radar's error) when within this range of an
  /// intruder's truth... [m]
  double radar_range_gate_m = 300;
  /// ...and within this angle of its line of sight [rad] (3.5 x the radar's 1.7 deg sigma: the
  /// gate truncates < 0.3 % of the intruder's plots, so the error std is not cut short).
  double radar_angle_gate_rad = 6.0 * 3.14159265358979323846 / 180.0;
  /// A scored track follows the intruder whose truth is within this (mean relative position
  /// distance) [m]; farther, it is counted unassociated.
  double track_gate_m = 500;
  /// Which tracks are scored: FIRM only (false, the default) or COASTING too. A coasting track
  /// is an extrapolation without a plot for its last scan; it is not the sensor chain's accuracy.
  bool score_coasting = false;
  /// A scored sample is EO-aided when its track had an EO update at most this long before [s].
  double eo_aided_window_s = 1.0;
  /// EO answers: correct within eo.tolerance_rad of the cued intruder's truth LOS; the cued
  /// intruder the nearest within eo.cue_gate_rad.
  EoScoreOptions eo;
  /// The "within N km" subset of the EO shares [m].
  double eo_near_range_m = 3000;

  /// Whether a track sample in this state is scored.
  bool scored(TrackState s) const { return s == TrackState::Firm || (score_coasting && s == TrackState::Coasting); }
};

/// The `evaluation` block (keys: radar_range_gate_m, radar_angle_gate_deg, track_gate_m,
/// score_coasting, eo_aided_window_s, eo_tolerance_deg, eo_cue_gate_deg, eo_near_range_m; every
/// one optional, defaults as above). Throws config::ConfigError naming a key out of range or
/// unknown.
EvaluationDefinition load_evaluation_definition(const config::Config& block);
/// A file holding an `evaluation` block (and nothing else).
EvaluationDefinition load_evaluation_definition_file(const std::string& path);

}  // namespace dsaa::evaluation
