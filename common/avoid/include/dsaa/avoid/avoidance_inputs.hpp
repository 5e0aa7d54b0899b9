// What the avoidance chain makes of its inputs, the same for the avoidance service and the
// batch chain (common/pipeline): the `avoidance` config block, own-ship kinematics from a
// navigation solution, fused tracks (relative to the own-ship) as intruders, and one cycle with
// the memory of the references flown before an escape. DDS-free: the service converts its
// messages to these types, the batch its tracker reports.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dsaa/autopilot/ownship_autopilot.hpp"
#include "dsaa/avoid/avoidance.hpp"
#include "dsaa/tracking/types.hpp"

namespace dsaa::config {
class Config;
}

namespace dsaa::avoid {

/// The `avoidance` block (deploy/config/avoidance.yaml; docs/avoidance.md lists the keys).
struct AvoidanceServiceConfig {
  double rate_hz = 10;                 // [Hz] decision cycles
  std::string mode = "auto";           // off | advisory | auto (the start-up mode)
  std::string alerting_config_path;    // DAIDALUS .conf, resolved against the config file's folder
  double stale_after_s = 1.0;          // [s] an input older than this is stale
  double stale_release_s = 5.0;        // [s] an escape is held this long on stale inputs, then released
  bool coasting_ok = true;             // min_track_status: coasting (true) or firm
  AvoidanceConfig decision;
  autopilot::AutopilotLimits limits;
};
/// Reads and checks the block (unknown keys, ranges: config::ConfigError naming the key).
AvoidanceServiceConfig load_avoidance_service_config(const config::Config& block);

/// Own-ship kinematics from a navigation solution (no wind: track = course over ground).
autopilot::AircraftKinematics own_kinematics(double time_s, const Vec3& position_ned_m, const Vec3& velocity_ned_mps,
                                             double heading_rad, double pitch_rad, double roll_rad);

/// The own-ship's height above the ground from a navigation solution: its WGS84 height minus the
/// ground under it (NavState.ground_alt_m); NaN when either is unknown (no terrain floor).
double height_above_ground(double alt_m, double ground_alt_m);

/// A fused track as the tracker reports it: state relative to the own-ship (intruder minus
/// own-ship) in NED, with its relative (position, velocity) covariance.
struct TrackInput {
  uint64_t id = 0;
  tracking::TrackStatus status = tracking::TrackStatus::Tentative;
  Vec3 rel_position_ned_m = Vec3::Zero();
  Vec3 rel_velocity_ned_mps = Vec3::Zero();
  Mat6 rel_covariance = Mat6::Zero();
};

struct IntruderSet {
  std::vector<Intruder> intruders;
  std::size_t not_finite = 0;  // tracks dropped: a non-finite position or velocity
};
/// The tracks avoidance acts on, in absolute NED: firm ones, and coasting ones when
/// `coasting_ok`; never tentative or deleted ones. A non-finite covariance becomes zero (the
/// track is still used, without sensor-uncertainty mitigation).
IntruderSet intruders_from_tracks(const autopilot::AircraftKinematics& own, const std::vector<TrackInput>& tracks,
                                  bool coasting_ok);

/// One decision cycle after another, remembering the references flown before an escape (the
/// nominal path the own-ship goes back to).
class AvoidanceStep {
 public:
  AvoidanceStep(const DaidalusConfig& alerting, const autopilot::AutopilotLimits& limits, const AvoidanceConfig& decision);
  /// A cycle at `time_s`: the nominal references are the current ones unless an escape is on.
  /// `height_agl_m`: the own-ship's height above the ground (the escape's terrain floor; NaN
  /// when the navigation source gives none: no floor).
  Decision update(double time_s, const autopilot::AircraftKinematics& own, double height_agl_m,
                  const std::vector<Intruder>& intruders);
  /// The references before the escape (none before the first cycle).
  const std::optional<autopilot::ReferenceSignals>& nominal() const { return nominal_; }
  const AvoidanceLogic& logic() const { return logic_; }

 private:
  AvoidanceLogic logic_;
  std::optional<autopilot::ReferenceSignals> nominal_;
};

}  // namespace dsaa::avoid
