// Escape manoeuvre search (thesis 2.1): the smallest change of track angle, flight-path angle
// and/or speed that restores separation, flown through the own-ship autopilot dynamics and
// limits. Candidates are evaluated in increasing cost order; the cheapest whose predicted
// trajectory (own-ship through the autopilot model, intruders straight) stays out of the
// separation detector's volume (scaled by separation_margin) over the horizon, and for
// `tail_s` of straight flight after it, is chosen — cost counting the manoeuvre, a reversal of
// the escape being flown, and the time the threat would spend outside the cameras' view. When none is clear, the candidate with the smallest integrated violation depth
// (then the largest minimum normalised separation) is returned with found = false.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "dsaa/autopilot/ownship_autopilot.hpp"
#include "dsaa/avoid/detector.hpp"

namespace dsaa::config {
class Config;
}

namespace dsaa::avoid {

struct IntruderState {
  uint64_t id = 0;
  Vec3 position_ned_m = Vec3::Zero();
  Vec3 velocity_ned_mps = Vec3::Zero();
};

struct ManeuverConfig {
  double horizon_s = 90;                       // [s] simulated manoeuvre time
  double step_s = 0.5;                         // [s] simulation step
  double tail_s = 30;                          // [s] straight-line check after the horizon
  double track_step_rad = 5 * 0.017453292519943295;      // [rad]
  double max_track_change_rad = 120 * 0.017453292519943295;
  double flight_path_step_rad = 1 * 0.017453292519943295;
  double speed_step_mps = 5;                   // [m/s]
  bool use_track = true, use_flight_path = true, use_speed = true, combine = true;
  // Cost = |dtrack|/track_scale + |dgamma|/flight_path_scale + |dV|/speed_scale (+ left bias)
  double track_scale_rad = 30 * 0.017453292519943295;
  double flight_path_scale_rad = 5 * 0.017453292519943295;
  double speed_scale_mps = 10;
  double left_turn_penalty = 0.01;             // [-] prefers right turns at equal magnitude
  // Hysteresis against track noise: the planner (and the release test) use the separation
  // detector with DTHR, HMD and ZTHR scaled by this factor (>= 1), while alerting keeps the
  // standard volume.
  double separation_margin = 1.0;
  // Replanning during an escape: a candidate that reverses the sense being flown (turns the
  // other way, or climbs instead of descending, relative to the nominal path) costs this more.
  double reversal_penalty = 0;
  // Keeping the threat in the cameras' field of view (thesis 3.3: the EO sensors are what make
  // the fused track accurate). While an intruder is still approaching (before its horizontal
  // CPA), every predicted second its line of sight falls outside the body-frame box
  // |az| <= view_half_width, |el| <= view_half_height costs view_cost_per_s. 0 disables.
  double view_half_width_rad = 24 * 0.017453292519943295;
  double view_half_height_rad = 17 * 0.017453292519943295;
  double view_cost_per_s = 0;
  // Terrain floor: a candidate whose predicted path (horizon and tail) takes the own-ship below
  // this height above the ground (or, when it is already below, any lower) is not clear. Needs
  // the own-ship's height above the ground (plan/evaluate `height_agl_m`); unknown (NaN) or 0
  // disables it.
  double min_height_agl_m = 150;
};

/// The sense of a manoeuvre relative to the nominal path: -1 left / down, 0 none, +1 right / up.
struct ManeuverSense {
  int track = 0;
  int vertical = 0;
};

/// What the planner knows of the escape being flown when it replans.
struct PlanContext {
  autopilot::ReferenceSignals nominal{};  // the path the escape departs from
  ManeuverSense sense{};                  // the sense being flown (reversals cost more)
};

/// YAML keys: horizon_s, step_s, tail_s, track_step_deg, max_track_change_deg,
/// flight_path_step_deg, speed_step_mps, use_track, use_flight_path, use_speed, combine,
/// track_scale_deg, flight_path_scale_deg, speed_scale_mps, left_turn_penalty,
/// separation_margin, reversal_penalty, min_height_agl_m, keep_in_view: {half_width_deg,
/// half_height_deg, cost_per_s}.
ManeuverConfig load_maneuver_config(const config::Config& c);

struct ManeuverPrediction {
  bool clear = false;          // no violation of the separation volume
  double min_norm_sep = 0;     // min over time of max(hsep/DTHR, |vsep|/ZTHR) [-]
  double min_hsep_m = 0;       // at the time of min_norm_sep
  double min_vsep_m = 0;
  double min_distance_m = 0;   // minimum 3-D distance over the prediction
  double violation_s = 0;      // integral of max(0, 1 - normalised separation) dt [s]
  double out_of_view_s = 0;    // time approaching intruders spend outside the view box [s]
  double below_floor_s = 0;    // predicted time below the terrain floor (tail included) [s]
  double min_height_agl_m = std::numeric_limits<double>::quiet_NaN();  // lowest predicted height (NaN: unknown)
  uint64_t worst_id = 0;
};

struct Maneuver {
  bool needed = false;  // the current references are not clear
  bool found = false;   // a clear candidate exists
  autopilot::ReferenceSignals reference{};
  double cost = 0;              // manoeuvre cost, plus the view cost of its prediction
  ManeuverSense sense{};        // relative to the nominal path (the context's, else the current)
  ManeuverPrediction prediction;
  std::string description;  // e.g. "track +15 deg", "flight path +3 deg, speed -5 m/s"
};

class ManeuverPlanner {
 public:
  ManeuverPlanner(const autopilot::AutopilotLimits& limits, const ManeuverConfig& cfg,
                  const Detector& separation);

  /// Predicts flying `ref` from `own` (through the autopilot model) against the intruders and,
  /// when `height_agl_m` (the own-ship's height above the ground now) is known, the terrain floor.
  ManeuverPrediction evaluate(const autopilot::AircraftKinematics& own,
                              const autopilot::ReferenceSignals& ref,
                              const std::vector<IntruderState>& intruders,
                              double height_agl_m = std::numeric_limits<double>::quiet_NaN()) const;
  /// Searches the cheapest clear change from the current references (own-ship's state):
  /// manoeuvre cost, plus the reversal penalty against `ctx`'s sense, plus the view cost. With
  /// no clear candidate, the best effort keeps above the terrain floor first.
  Maneuver plan(const autopilot::AircraftKinematics& own,
                const std::vector<IntruderState>& intruders,
                const PlanContext* ctx = nullptr,
                double height_agl_m = std::numeric_limits<double>::quiet_NaN()) const;

  const Detector& separation() const { return separation_; }
  const ManeuverConfig& config() const { return cfg_; }

 private:
  autopilot::AutopilotLimits limits_;
  ManeuverConfig cfg_;
  Detector separation_;
};

}  // namespace dsaa::avoid
