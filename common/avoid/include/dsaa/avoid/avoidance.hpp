// The avoidance decision loop: assess every intruder (threat.hpp), and when the most severe
// alert reaches the trigger level, command the smallest escape manoeuvre (maneuver.hpp) as
// reference signals; keep it while it stays clear (re-plan when it does not), and release it
// (back to the nominal path) once the alert has dropped and the nominal references have been
// predicted clear for `release_clear_s`. An alerting intruder whose track disappears (it left
// the radar's field of regard during the escape, or the radar missed it) is not taken as
// resolved: it is remembered and dead-reckoned for up to `lost_threat_hold_s`, so the escape is
// neither released nor reversed towards an aircraft the sensors merely lost.
#pragma once

#include <cstdint>
#include <map>
#include <limits>
#include <string>
#include <vector>

#include "dsaa/avoid/maneuver.hpp"
#include "dsaa/avoid/threat.hpp"

namespace dsaa::config {
class Config;
}

namespace dsaa::avoid {

struct AvoidanceConfig {
  int trigger_level = 2;          // [-] alert level that triggers a manoeuvre (2 = corrective)
  double release_clear_s = 3.0;   // [s] nominal predicted clear this long before release
  double replan_period_s = 1.0;   // [s] minimum time between plans while active
  double lost_threat_hold_s = 20.0;  // [s] an alerting intruder whose track disappears is
                                     // dead-reckoned this long (0 = forgotten at once)
  std::string separation_detector;  // detector restored by the manoeuvre ("" = the trigger
                                    // level's detector of the default alerter)
  ManeuverConfig maneuver;
};

/// YAML: trigger_level, release_clear_s, replan_period_s, lost_threat_hold_s,
/// separation_detector, maneuver: {...}.
AvoidanceConfig load_avoidance_config(const config::Config& c);

struct Intruder {
  uint64_t id = 0;
  Vec3 position_ned_m = Vec3::Zero();
  Vec3 velocity_ned_mps = Vec3::Zero();
  Mat6 covariance = Mat6::Zero();  // track covariance (position, velocity)
  std::string alerter;             // "" = default alerter
};

struct IntruderThreat {
  uint64_t id = 0;
  ThreatAssessment assessment;
  bool remembered = false;  // no track this cycle: dead-reckoned from its last state
  double remembered_age_s = 0;  // [s] since its track was last seen (when remembered)
};

struct Decision {
  double time_s = 0;
  std::vector<IntruderThreat> threats;
  int max_alert_level = 0;
  uint64_t cause_id = 0;       // intruder with the most severe alert (0 = none)
  bool active = false;         // an escape is commanded
  bool changed = false;        // active flag or reference changed at this update
  autopilot::ReferenceSignals reference{};  // valid when active
  Maneuver maneuver;           // last plan
  std::string reason;
};

class AvoidanceLogic {
 public:
  AvoidanceLogic(DaidalusConfig alerting, const autopilot::AutopilotLimits& limits,
                 const AvoidanceConfig& cfg);

  /// One cycle. `own` is the own-ship state in the same NED frame as the intruders,
  /// `own_cov` its (position, velocity) covariance, `nominal` the references the own-ship
  /// would fly without avoidance, `height_agl_m` the own-ship's height above the ground (the
  /// planner's terrain floor, `maneuver.min_height_agl_m`; NaN: unknown, no floor).
  Decision update(double time_s, const autopilot::AircraftKinematics& own, const Mat6& own_cov,
                  const std::vector<Intruder>& intruders,
                  const autopilot::ReferenceSignals& nominal,
                  double height_agl_m = std::numeric_limits<double>::quiet_NaN());

  const Decision& last() const { return last_; }
  const ManeuverPlanner& planner() const { return planner_; }
  const ThreatAssessor& assessor() const { return assessor_; }

 private:
  ThreatAssessor assessor_;
  AvoidanceConfig cfg_;
  ManeuverPlanner planner_;
  /// The intruders to assess at t: the tracked ones, plus every remembered intruder
  /// with no track now, dead-reckoned (see lost_threat_hold_s); updates the memory. A
  /// remembered one is forgotten after the hold, once its range opens on both the flown
  /// (own_v) and the nominal (nominal_v) velocity, or when a new track lies where it is
  /// predicted.
  std::vector<Intruder> with_remembered(double t, const Vec3& own_p, const Vec3& own_v,
                                        const Vec3& nominal_v,
                                        const std::vector<Intruder>& intruders,
                                        std::vector<double>& age_s);

  struct Remembered {
    Intruder last;        // its last tracked state
    double seen_s = 0;    // [s] when
  };
  std::map<uint64_t, Remembered> memory_;  // intruders that alerted (kept while an escape is flown)
  Decision last_;
  double last_plan_s_ = -1e300;
  double nominal_clear_since_s_ = -1;
};

/// The separation detector: by id, or the trigger level's detector of the default alerter.
Detector separation_detector(const DaidalusConfig& alerting, const AvoidanceConfig& cfg);

}  // namespace dsaa::avoid
