#include "dsaa/evaluation/definition.hpp"

#include "dsaa/core/units.hpp"

namespace dsaa::evaluation {

EvaluationDefinition load_evaluation_definition(const config::Config& b) {
  b.check_keys({"radar_range_gate_m", "radar_angle_gate_deg", "track_gate_m", "score_coasting", "eo_aided_window_s",
                "eo_tolerance_deg", "eo_cue_gate_deg", "eo_near_range_m"});
  EvaluationDefinition d;
  // An angle in (0, hi_deg] degrees, converted as every config angle is (Config::get_angle).
  const auto angle = [&](const std::string& key, double hi_deg, double fallback_rad) {
    const double v = b.get_angle(key, fallback_rad);
    if (!(v > 0 && v <= core::deg_to_rad(hi_deg))) b.fail(key, "must be in (0, " + std::to_string(hi_deg) + "] deg");
    return v;
  };
  d.radar_range_gate_m = b.get_range("radar_range_gate_m", 1, 10000, d.radar_range_gate_m);
  d.radar_angle_gate_rad = angle("radar_angle_gate_deg", 90, d.radar_angle_gate_rad);
  d.track_gate_m = b.get_range("track_gate_m", 1, 100000, d.track_gate_m);
  d.score_coasting = b.get<bool>("score_coasting", d.score_coasting);
  d.eo_aided_window_s = b.get_range("eo_aided_window_s", 0.01, 60, d.eo_aided_window_s);
  d.eo.tolerance_rad = angle("eo_tolerance_deg", 10, d.eo.tolerance_rad);
  d.eo.cue_gate_rad = angle("eo_cue_gate_deg", 90, d.eo.cue_gate_rad);
  d.eo_near_range_m = b.get_range("eo_near_range_m", 1, 100000, d.eo_near_range_m);
  return d;
}

EvaluationDefinition load_evaluation_definition_file(const std::string& path) {
  const auto root = config::Config::load_file(path);
  root.check_keys({"evaluation"});
  return load_evaluation_definition(root.child("evaluation"));
}

}  // namespace dsaa::evaluation
