#include "dsaa/avoid/avoidance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "dsaa/config/config.hpp"
#include "dsaa/core/units.hpp"

namespace dsaa::avoid {

AvoidanceConfig load_avoidance_config(const config::Config& c) {
  c.check_keys({"trigger_level", "release_clear_s", "replan_period_s", "lost_threat_hold_s",
                "separation_detector", "maneuver"});
  AvoidanceConfig a;
  a.trigger_level = static_cast<int>(c.get_range("trigger_level", 1, 3, a.trigger_level));
  a.release_clear_s = c.get_range("release_clear_s", 0, 600, a.release_clear_s);
  a.replan_period_s = c.get_range("replan_period_s", 0, 60, a.replan_period_s);
  a.lost_threat_hold_s = c.get_range("lost_threat_hold_s", 0, 300, a.lost_threat_hold_s);
  a.separation_detector = c.get<std::string>("separation_detector", "");
  if (auto m = c.optional_child("maneuver")) a.maneuver = load_maneuver_config(*m);
  return a;
}

Detector separation_detector(const DaidalusConfig& alerting, const AvoidanceConfig& cfg) {
  if (!cfg.separation_detector.empty()) return alerting.detector(cfg.separation_detector);
  const Alerter& a = alerting.alerter(alerting.default_alerter);
  const int level = std::clamp(cfg.trigger_level, 1, a.most_severe());
  return alerting.detector(a.levels[static_cast<size_t>(level - 1)].detector);
}

AvoidanceLogic::AvoidanceLogic(DaidalusConfig alerting, const autopilot::AutopilotLimits& limits,
                               const AvoidanceConfig& cfg)
    : assessor_(alerting), cfg_(cfg),
      planner_(limits, cfg.maneuver, separation_detector(alerting, cfg)) {}

namespace {
bool same_ref(const autopilot::ReferenceSignals& a, const autopilot::ReferenceSignals& b) {
  return std::abs(a.speed_mps - b.speed_mps) < 1e-6 &&
         std::abs(a.flight_path_rad - b.flight_path_rad) < 1e-9 &&
         std::abs(core::angle_diff(a.track_rad, b.track_rad)) < 1e-9;
}
}  // namespace

std::vector<Intruder> AvoidanceLogic::with_remembered(double t, const Vec3& own_p, const Vec3& own_v,
                                                      const Vec3& nominal_v,
                                                      const std::vector<Intruder>& intruders,
                                                      std::vector<double>& age_s) {
  std::vector<Intruder> out = intruders;
  age_s.assign(out.size(), 0.0);
  for (auto it = memory_.begin(); it != memory_.end();) {
    const Remembered& m = it->second;
    const double dt = t - m.seen_s;
    const bool tracked = std::any_of(intruders.begin(), intruders.end(),
                                     [&](const Intruder& in) { return in.id == it->first; });
    if (tracked || dt < 0) {
      ++it;
      continue;
    }
    Intruder ghost = m.last;
    ghost.position_ned_m += ghost.velocity_ned_mps * dt;
    // Constant-velocity covariance: F P F^T with F = [I dt I; 0 I].
    Mat6 f = Mat6::Identity();
    f.block<3, 3>(0, 3) = core::Mat3::Identity() * dt;
    ghost.covariance = f * ghost.covariance * f.transpose();
    const Vec3 rel = ghost.position_ned_m - own_p;
    // Passed: its range opens both on the path flown and on the nominal one (an escape alone
    // opens the range for a while; the threat is back once the own-ship returns), and it no
    // longer threatens well clear (a diverging intruder still inside the volume is a loss of
    // well clear: DAIDALUS keeps alerting on it).
    const bool passed =
        rel.dot(ghost.velocity_ned_mps - own_v) > 0 && rel.dot(ghost.velocity_ned_mps - nominal_v) > 0 &&
        !threatens_well_clear(assessor_.config(),
                              relative_state(own_p, own_v, ghost.position_ned_m, ghost.velocity_ned_mps),
                              ghost.alerter);
    // Forgotten when held long enough, when it has passed, or when a new track lies where it
    // is predicted (the sensors found it again: no double).
    const double sigma = std::sqrt(std::max(0.0, ghost.covariance.block<3, 3>(0, 0).trace()));
    const bool refound = std::any_of(intruders.begin(), intruders.end(), [&](const Intruder& in) {
      return (in.position_ned_m - ghost.position_ned_m).norm() < 3.0 * sigma + 300.0;
    });
    if (dt > cfg_.lost_threat_hold_s || passed || refound) {
      it = memory_.erase(it);
      continue;
    }
    out.push_back(ghost);
    age_s.push_back(dt);
    ++it;
  }
  return out;
}

Decision AvoidanceLogic::update(double t, const autopilot::AircraftKinematics& own,
                                const Mat6& own_cov, const std::vector<Intruder>& intruders,
                                const autopilot::ReferenceSignals& nominal, double height_agl_m) {
  if (!std::isfinite(t) || !own.position_ned_m.allFinite() || !own.velocity_ned_mps.allFinite())
    throw std::invalid_argument("avoidance update: non-finite own-ship state or time");
  Decision d;
  d.time_s = t;
  d.active = last_.active;
  d.reference = last_.reference;
  d.maneuver = last_.maneuver;
  std::vector<IntruderState> states;
  double worst_ttv = INFINITY;
  std::vector<double> age_s;
  const Vec3 nominal_v = autopilot::velocity_ned(nominal.speed_mps, nominal.flight_path_rad, nominal.track_rad);
  const std::vector<Intruder> all =
      with_remembered(t, own.position_ned_m, own.velocity_ned_mps, nominal_v, intruders, age_s);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Intruder& in = all[i];
    if (!in.position_ned_m.allFinite() || !in.velocity_ned_mps.allFinite()) continue;
    const RelativeState r = relative_state(own.position_ned_m, own.velocity_ned_mps,
                                           in.position_ned_m, in.velocity_ned_mps, own_cov,
                                           in.covariance);
    IntruderThreat th{in.id, assessor_.assess(t, in.id, r, in.alerter)};
    th.remembered = i >= intruders.size();
    th.remembered_age_s = age_s[i];
    // A tracked intruder that alerts is remembered (its latest state) in case its track
    // disappears, and stays remembered while an escape is flown: the escape is what keeps it
    // from alerting, and the nominal path it returns to is checked against it. Otherwise one
    // that no longer alerts is not a threat to remember.
    if (!th.remembered) {
      const bool keep = th.assessment.alert_level > 0 || (last_.active && memory_.count(in.id) > 0);
      if (keep && cfg_.lost_threat_hold_s > 0) memory_[in.id] = Remembered{in, t};
      else memory_.erase(in.id);
    }
    const double ttv = th.assessment.time_to_violation_s.value_or(INFINITY);
    if (th.assessment.alert_level > d.max_alert_level ||
        (th.assessment.alert_level == d.max_alert_level && th.assessment.alert_level > 0 &&
         ttv < worst_ttv)) {
      d.max_alert_level = th.assessment.alert_level;
      d.cause_id = in.id;
      worst_ttv = ttv;
    }
    d.threats.push_back(std::move(th));
    states.push_back({in.id, in.position_ned_m, in.velocity_ned_mps});
  }
  assessor_.prune(t - 10.0);

  if (d.max_alert_level >= cfg_.trigger_level) {
    nominal_clear_since_s_ = -1;
    bool plan_now = !d.active;
    if (d.active && t - last_plan_s_ >= cfg_.replan_period_s)
      plan_now = !planner_.evaluate(own, d.reference, states, height_agl_m).clear;
    if (plan_now) {
      // Replanning during an escape keeps its sense unless reversing is worth the penalty.
      const PlanContext ctx{nominal, d.maneuver.sense};
      d.maneuver = planner_.plan(own, states, d.active ? &ctx : nullptr, height_agl_m);
      last_plan_s_ = t;
      if (d.maneuver.needed) {
        d.active = true;
        d.reference = d.maneuver.reference;
        d.reason = "alert " + std::to_string(d.max_alert_level) + ": " + d.maneuver.description;
      } else if (!d.active) {
        d.reason = "alert " + std::to_string(d.max_alert_level) + ": current path clear";
      }
    } else {
      d.reason = "alert " + std::to_string(d.max_alert_level) + ": holding " +
                 d.maneuver.description;
    }
  } else if (d.active) {
    const bool nominal_clear = planner_.evaluate(own, nominal, states, height_agl_m).clear;
    if (!nominal_clear) {
      nominal_clear_since_s_ = -1;
      d.reason = "holding " + d.maneuver.description + ": nominal path not clear";
    } else {
      if (nominal_clear_since_s_ < 0) nominal_clear_since_s_ = t;
      if (t - nominal_clear_since_s_ >= cfg_.release_clear_s) {
        d.active = false;
        d.reason = "clear of conflict: back to the nominal path";
      } else {
        d.reason = "holding " + d.maneuver.description + ": nominal clear, confirming";
      }
    }
  }
  // Say when the threat acted on has no track now (operators see it in the command's reason).
  for (const IntruderThreat& th : d.threats)
    if (th.remembered && th.id == d.cause_id && d.max_alert_level > 0 && !d.reason.empty()) {
      char age[48];
      std::snprintf(age, sizeof age, " [track lost %.1f s]", th.remembered_age_s);
      d.reason += age;
    }
  d.changed = d.active != last_.active || (d.active && !same_ref(d.reference, last_.reference));
  if (!d.active) d.reference = nominal;
  last_ = d;
  return d;
}

}  // namespace dsaa::avoid
