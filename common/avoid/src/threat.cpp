#include "dsaa/avoid/threat.hpp"

#include <cmath>
#include <stdexcept>

namespace dsaa::avoid {

ThreatAssessment assess_state(const DaidalusConfig& cfg, const Alerter& alerter,
                              const RelativeState& r, int current_level) {
  ThreatAssessment a;
  a.alerter = alerter.name;
  a.cpa = compute_cpa(r);
  const Vec3& s = r.position_ned_m;
  const Vec3& v = r.velocity_ned_mps;
  const double t_look = cfg.params.lookahead_time_s;
  a.hsep_m = horiz(s).norm();
  a.vsep_m = std::abs(s.z());
  a.hclosure_mps = horiz(v).norm();
  a.vclosure_mps = std::abs(v.z());
  a.hmd_m = horizontal_hmd(horiz(s), horiz(v), t_look);
  a.vmd_m = vertical_vmd(s.z(), v.z(), t_look);
  a.tcpa_s = std::max(0.0, horizontal_tcpa(horiz(s), horiz(v)));
  // Horizontal.java dcpa: the distance at the clamped tcpa (the current range once past CPA).
  a.dcpa_m = horiz(s + a.tcpa_s * v).norm();
  const Detector& worst = cfg.detector(alerter.levels.back().detector);
  // Daidalus.java modifiedTau: only outside DMOD and converging.
  if (a.hsep_m > worst.table().dthr_m) a.taumod_s = taumod(horiz(s), horiz(v), worst.table().dthr_m);
  a.sum = sum_errors(cfg.params.sum, r);
  const ConflictInterval ci = worst.conflict_interval_sum(s, v, 0.0, t_look, a.sum, r.own_altitude_m);
  if (ci.conflict()) a.time_to_violation_s = ci.time_in_s;
  a.raw_alert_level = raw_alert_level(cfg, alerter, s, v, current_level, a.sum, r.own_altitude_m);
  a.alert_level = a.raw_alert_level;
  a.bubble_threat = bubble_threat(a.cpa, cfg.params.bubble_radius_m, t_look);
  return a;
}

ThreatAssessor::ThreatAssessor(DaidalusConfig cfg) : cfg_(std::move(cfg)) {}

ThreatAssessment ThreatAssessor::assess(double t, uint64_t id, const RelativeState& r,
                                        const std::string& alerter_name) {
  if (!std::isfinite(t)) throw std::invalid_argument("threat assessment: time is not finite");
  const Alerter& alerter =
      cfg_.alerter(alerter_name.empty() ? cfg_.default_alerter : alerter_name);
  auto it = state_.find(id);
  if (it == state_.end())
    it = state_.emplace(id, PerIntruder{AlertingHysteresis(cfg_.params), t}).first;
  ThreatAssessment a = assess_state(cfg_, alerter, r, it->second.hysteresis.level());
  a.alert_level = it->second.hysteresis.update(t, a.raw_alert_level);
  it->second.last_time_s = t;
  return a;
}

bool threatens_well_clear(const DaidalusConfig& cfg, const RelativeState& truth,
                          const std::string& alerter_name) {
  const Alerter& a = cfg.alerter(alerter_name.empty() ? cfg.default_alerter : alerter_name);
  const AlertLevel* corrective = &a.levels.back();
  for (const AlertLevel& l : a.levels)
    if (l.region == Region::kMid) {
      corrective = &l;
      break;
    }
  const Detector& d = cfg.detector(corrective->detector);
  const double t = std::min(cfg.params.lookahead_time_s, corrective->alerting_time_s);
  const Vec3& s = truth.position_ned_m;
  const Vec3& v = truth.velocity_ned_mps;
  return d.violation(s, v, truth.own_altitude_m) ||
         d.conflict(s, v, 0.0, t, truth.own_altitude_m);
}

void ThreatAssessor::prune(double older_than_s) {
  for (auto it = state_.begin(); it != state_.end();) {
    if (it->second.last_time_s < older_than_s) it = state_.erase(it);
    else ++it;
  }
}

}  // namespace dsaa::avoid
