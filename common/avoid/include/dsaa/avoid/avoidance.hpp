// The avoidance decision loop: assess every intruder (threat.hpp), and when the most severe
// alert reaches the trigger level, command the smallest escape manoeuvre (maneuver.hpp) as
// reference signals; keep it while it stays clear (re-plan when it does not), and release it
// (back to the nominal path) once the alert has dropped and the nominal references have been
// predicted clear for `release_clear_s`.
#pragma once

#include <cstdint>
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
  std::string separation_detector;  // detector restored by the manoeuvre ("" = the trigger
                                    // level's detector of the default alerter)
  ManeuverConfig maneuver;
};

/// YAML: trigger_level, release_clear_s, replan_period_s, separation_detector, maneuver: {...}.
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
  /// would fly without avoidance.
  Decision update(double time_s, const autopilot::AircraftKinematics& own, const Mat6& own_cov,
                  const std::vector<Intruder>& intruders,
                  const autopilot::ReferenceSignals& nominal);

  const Decision& last() const { return last_; }
  const ManeuverPlanner& planner() const { return planner_; }
  const ThreatAssessor& assessor() const { return assessor_; }

 private:
  ThreatAssessor assessor_;
  AvoidanceConfig cfg_;
  ManeuverPlanner planner_;
  Decision last_;
  double last_plan_s_ = -1e300;
  double nominal_clear_since_s_ = -1;
};

/// The separation detector: by id, or the trigger level's detector of the default alerter.
Detector separation_detector(const DaidalusConfig& alerting, const AvoidanceConfig& cfg);

}  // namespace dsaa::avoid
