// Kinematic own-ship model that follows the autopilot reference signals of thesis 2.1:
// demanded ground speed, flight-path (slope) angle and track angle. Point-mass, no wind:
// heading = track, pitch = flight-path angle, roll = coordinated-turn bank atan(V*omega/g).
//
// Each reference is approached at the aircraft's limit rate and captured without overshoot:
//  - speed: clamped to [min_speed, max_speed], changed at max_accel / max_decel;
//  - flight path: clamped so the vertical speed lies in [-max_descent_rate, max_climb_rate],
//    changed at max_vertical_accel / V (rad/s);
//  - track: turned the short way at the turn rate min(max_turn_rate, g*tan(max_bank)/V).
// Position integrates the exact constant-turn-rate arc within each step.
//
// When no command is active the aircraft follows its nominal path: a route of NED waypoints
// (direct-to the active waypoint, switching within `capture_radius_m` or once its leg's end
// plane is passed, also during a command; altitude by flight path towards the waypoint height), or, without a route, the references it had at reset().
#pragma once

#include <optional>
#include <vector>

#include "dsaa/core/frames.hpp"

namespace dsaa::config {
class Config;
}

namespace dsaa::autopilot {

struct AutopilotLimits {
  double min_speed_mps = 25.0;         // [m/s] ground speed range
  double max_speed_mps = 80.0;         // [m/s]
  double max_accel_mps2 = 1.0;         // [m/s^2] along track, speeding up
  double max_decel_mps2 = 1.0;         // [m/s^2] along track, slowing down (positive number)
  double max_bank_rad = 0.5236;        // [rad] 30 deg
  double max_turn_rate_rad_s = 0.1047; // [rad/s] 6 deg/s; the smaller of this and the bank limit
  double max_climb_rate_mps = 7.5;     // [m/s]
  double max_descent_rate_mps = 7.5;   // [m/s] (positive number)
  double max_vertical_accel_mps2 = 2.5;// [m/s^2] normal acceleration for flight-path changes
};

/// Reads the limits from a YAML map with keys min_speed_mps, max_speed_mps, max_accel_mps2,
/// max_decel_mps2, max_bank_deg, max_turn_rate_rad_s, max_climb_rate_mps,
/// max_descent_rate_mps, max_vertical_accel_mps2. Missing keys keep the defaults; unknown
/// keys and bad values throw config::ConfigError naming the file and key.
AutopilotLimits load_limits(const config::Config& c);
/// Throws std::invalid_argument naming the first inconsistent limit.
void validate(const AutopilotLimits& l);

/// The reference signals of thesis 2.1.
struct ReferenceSignals {
  double speed_mps = 0;        // [m/s] demanded ground speed
  double flight_path_rad = 0;  // [rad] demanded flight-path angle, climb positive
  double track_rad = 0;        // [rad] demanded true track, clockwise from north
};

/// NED velocity [m/s] of a ground speed flown at a flight-path angle (climb positive) along a
/// true track.
core::Vec3 velocity_ned(double speed_mps, double flight_path_rad, double track_rad);

struct AircraftKinematics {
  double time_s = 0;                                // [s] model time
  core::Vec3 position_ned_m = core::Vec3::Zero();   // [m] in the model's NED frame
  core::Vec3 velocity_ned_mps = core::Vec3::Zero(); // [m/s]
  double speed_mps = 0;                             // [m/s] ground speed (3-D)
  double flight_path_rad = 0;                       // [rad] climb positive
  double track_rad = 0;                             // [rad] [0, 2pi)
  double turn_rate_rad_s = 0;                       // [rad/s] right positive
  double heading_rad = 0;                           // [rad] = track (no wind)
  double pitch_rad = 0;                             // [rad] = flight path (zero incidence)
  double roll_rad = 0;                              // [rad] coordinated-turn bank
};

class OwnshipAutopilot {
 public:
  explicit OwnshipAutopilot(const AutopilotLimits& limits = {});

  /// Starts from a state: position, time and (speed, flight path, track). Velocity, attitude and
  /// turn rate are recomputed from them. The nominal references become the current ones.
  void reset(const AircraftKinematics& state);
  /// Convenience: starts at `position` with velocity `velocity_ned` at time t.
  void reset(double time_s, const core::Vec3& position_ned_m, const core::Vec3& velocity_ned_mps);

  /// Nominal path: a route of waypoints flown at `speed_mps` after release() (or at once when
  /// no command is active). An empty route means "hold the references of reset()".
  void set_route(const std::vector<core::Vec3>& waypoints_ned_m, double speed_mps,
                 double capture_radius_m = 300.0);
  void set_nominal(const ReferenceSignals& ref) { nominal_ = ref; }

  /// Follows `ref` until release() or the next command. Non-finite values throw
  /// std::invalid_argument naming the field.
  void command(const ReferenceSignals& ref);
  /// Drops the command: the nominal path is followed again.
  void release();
  bool commanded() const { return command_.has_value(); }

  /// Advances the model by dt (> 0, finite; else std::invalid_argument) and returns the state.
  AircraftKinematics step(double dt_s);

  const AircraftKinematics& state() const { return state_; }
  const AutopilotLimits& limits() const { return limits_; }
  /// The references currently being followed (command, route, or nominal).
  ReferenceSignals active_reference() const;
  /// The references of the nominal path (route or nominal) ignoring any command.
  ReferenceSignals nominal_reference() const;
  /// Reference after clamping to the limits at the current speed (what is actually flown).
  ReferenceSignals achievable(const ReferenceSignals& ref) const;
  /// Turn rate limit at a speed: min(max_turn_rate, g tan(max_bank) / V).
  double max_turn_rate(double speed_mps) const;
  size_t active_waypoint() const { return wp_index_; }

 private:
  void refresh_derived();

  AutopilotLimits limits_;
  AircraftKinematics state_{};
  ReferenceSignals nominal_{};
  std::optional<ReferenceSignals> command_;
  std::vector<core::Vec3> route_;
  core::Vec3 route_start_ = core::Vec3::Zero();
  double route_speed_mps_ = 0;
  double capture_radius_m_ = 300.0;
  size_t wp_index_ = 0;
};

}  // namespace dsaa::autopilot
