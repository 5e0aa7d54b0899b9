#include "dsaa/evaluation/run_score.hpp"

namespace dsaa::evaluation {

RunScore score_run(RunSamples s, const EvaluationDefinition& def) {
  RunScore r(std::move(s.truth));
  r.eo = score_eo(s.eo_requests, s.eo_answers, r.truth, def.eo);
  for (const auto& a : r.eo.answers) {
    if (!a.truth || !(a.truth->range_m <= def.eo_near_range_m)) continue;
    r.eo_correct_near += a.outcome == EoOutcome::Correct;
    r.eo_false_near += a.outcome == EoOutcome::FalseAlarm;
    r.eo_scored_near +=
        a.outcome == EoOutcome::Correct || a.outcome == EoOutcome::FalseAlarm || a.outcome == EoOutcome::Missed;
  }
  r.radar = associate_radar(s.plots, r.truth, def.radar_range_gate_m, def.radar_angle_gate_rad);
  r.radar_angles = angle_errors(r.radar.useful);
  r.eo_angles = angle_errors(r.eo.correct_angles);
  r.tracks = track_accuracy(s.tracks, r.truth, def.track_gate_m, def.eo_aided_window_s);
  r.fused_angles = angle_errors(r.tracks.angles);
  r.fused_eo_aided_angles = angle_errors(r.tracks.eo_aided_angles);
  if (!s.radar_only_tracks.empty())
    r.eo_aided_vs_radar_only =
        eo_aided_against_radar_only(s.tracks, s.radar_only_tracks, r.truth, def.track_gate_m, def.eo_aided_window_s);
  r.track_intruder = track_to_intruder(s.tracks, r.truth, def.track_gate_m);
  r.cpa = cpa_error(s.threats, r.truth, r.track_intruder);
  r.alerts = alert_timeline(s.max_alert_levels);
  return r;
}

}  // namespace dsaa::evaluation
