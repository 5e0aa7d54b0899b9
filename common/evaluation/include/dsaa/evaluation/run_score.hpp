// One run scored by the evaluation definition: the figures dsaa-report gives for a recording of
// the multi-process system and dsaa-batch for an encounter of the single-process chain, from the
// same samples by the same code.
#pragma once

#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "dsaa/evaluation/definition.hpp"
#include "dsaa/evaluation/metrics.hpp"

namespace dsaa::evaluation {

/// What a run produced, on its sample-time base (scenario time).
struct RunSamples {
  std::vector<TruthFrame> truth;
  std::vector<RadarPlotSample> plots;
  /// Track samples; `firm` set where the definition scores the sample's state (scored()).
  std::vector<TrackSample> tracks;
  /// The radar-only shadow tracker's samples (dsaa-batch with EO; empty otherwise).
  std::vector<TrackSample> radar_only_tracks;
  std::vector<EoRequestSample> eo_requests;
  std::vector<EoAnswerSample> eo_answers;
  std::vector<ThreatSample> threats;
  std::vector<std::pair<double, int>> max_alert_levels;  // (t, highest alert level) per decision
};

struct RunScore {
  explicit RunScore(std::vector<TruthFrame> frames) : truth(std::move(frames)) {}
  TruthTrack truth;
  EoScore eo;
  /// EO answers whose cued intruder was within eo_near_range_m: scored (correct, missed, false),
  /// correct, false alarms.
  std::size_t eo_scored_near = 0, eo_correct_near = 0, eo_false_near = 0;
  RadarAssociation radar;
  AngleErrors radar_angles, eo_angles, fused_angles, fused_eo_aided_angles;
  TrackAccuracy tracks;
  std::optional<PairedAccuracy> eo_aided_vs_radar_only;  // when radar_only_tracks is not empty
  std::map<uint32_t, uint32_t> track_intruder;
  CpaError cpa;
  std::vector<AlertStep> alerts;
};

RunScore score_run(RunSamples samples, const EvaluationDefinition& def);

}  // namespace dsaa::evaluation
