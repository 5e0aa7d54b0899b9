// Library-level closed loop (no DDS): an encounter from a .daa file, the own-ship flying it
// and the avoidance logic commanding the own-ship autopilot model.
//
// The own-ship replays its recorded path until the first escape command; from then on it is
// the kinematic autopilot model (reset to the recorded state at that instant), following the
// commanded references, and after release the rest of the recorded path as a route of
// waypoints. Intruders fly their recorded paths (truth, interpolated). Without avoidance the
// own-ship simply replays its path, so the "off" run is the recorded encounter.
#pragma once

#include <string>
#include <vector>

#include "dsaa/avoid/avoidance.hpp"
#include "dsaa/daa/daa_file.hpp"

namespace dsaa::avoid {

struct ClosedLoopConfig {
  double dt_s = 0.1;                 // [s] simulation step
  double decision_period_s = 0.5;    // [s] avoidance update period
  double route_spacing_s = 10.0;     // [s] recorded own-ship path -> waypoints every this
  double capture_radius_m = 150.0;   // [m]
  bool avoidance = true;
};

struct ClosedLoopSample {
  double time_s = 0;
  Vec3 own_ned_m = Vec3::Zero();
  std::vector<Vec3> intruders_ned_m;
  int max_alert_level = 0;
  bool active = false;
};

struct ClosedLoopResult {
  double min_hsep_m = 0;            // minimum horizontal separation (any intruder)
  double vsep_at_min_hsep_m = 0;    // vertical separation at that time
  double time_of_min_hsep_s = 0;
  double min_distance_m = 0;        // minimum 3-D distance
  bool nmac = false;                // hsep < horizontal_nmac and vsep < vertical_nmac at once
  bool well_clear_violated = false; // inside the separation detector's volume at some time
  int max_alert_level = 0;
  int commands = 0;                 // number of reference changes commanded
  double first_command_time_s = -1; // -1 when never
  std::string first_maneuver;
  double max_track_change_rad = 0;  // largest commanded |track - recorded track at takeover|
};

ClosedLoopResult run_closed_loop(const daa::DaaFile& f, const DaidalusConfig& alerting,
                                 const autopilot::AutopilotLimits& limits,
                                 const AvoidanceConfig& avoid, const ClosedLoopConfig& cfg,
                                 std::vector<ClosedLoopSample>* trace = nullptr);

}  // namespace dsaa::avoid
