#include "dsaa/avoid/avoidance_inputs.hpp"

#include <cmath>

#include "dsaa/config/config.hpp"
#include "dsaa/core/units.hpp"

namespace dsaa::avoid {

AvoidanceServiceConfig load_avoidance_service_config(const config::Config& c) {
  c.check_keys({"rate_hz", "mode", "alerting_config", "stale_after_s", "stale_release_s", "min_track_status",
                "decision", "autopilot"});
  AvoidanceServiceConfig a;
  a.rate_hz = c.get_range("rate_hz", 1, 50, a.rate_hz);
  a.mode = c.get_enum("mode", {"off", "advisory", "auto"}, a.mode);
  a.alerting_config_path = c.resolve_path(c.get<std::string>("alerting_config", "daidalus/DO_365B_no_SUM.conf"));
  a.stale_after_s = c.get_range("stale_after_s", 0.1, 10, a.stale_after_s);
  a.stale_release_s = c.get_range("stale_release_s", 0, 60, a.stale_release_s);
  a.coasting_ok = c.get_enum("min_track_status", {"firm", "coasting"}, "coasting") == "coasting";
  if (auto d = c.optional_child("decision")) a.decision = load_avoidance_config(*d);
  if (auto l = c.optional_child("autopilot")) a.limits = autopilot::load_limits(*l);
  return a;
}

autopilot::AircraftKinematics own_kinematics(double time_s, const Vec3& position_ned_m, const Vec3& velocity_ned_mps,
                                             double heading_rad, double pitch_rad, double roll_rad) {
  autopilot::AircraftKinematics k;
  k.time_s = time_s;
  k.position_ned_m = position_ned_m;
  k.velocity_ned_mps = velocity_ned_mps;
  k.speed_mps = velocity_ned_mps.norm();
  k.flight_path_rad = std::atan2(-velocity_ned_mps.z(), velocity_ned_mps.head<2>().norm());
  k.track_rad = core::wrap_two_pi(std::atan2(velocity_ned_mps.y(), velocity_ned_mps.x()));
  k.heading_rad = heading_rad;
  k.pitch_rad = pitch_rad;
  k.roll_rad = roll_rad;
  return k;
}

double height_above_ground(double alt_m, double ground_alt_m) {
  return std::isfinite(alt_m) && std::isfinite(ground_alt_m) ? alt_m - ground_alt_m : NAN;
}

IntruderSet intruders_from_tracks(const autopilot::AircraftKinematics& own, const std::vector<TrackInput>& tracks,
                                  bool coasting_ok) {
  IntruderSet out;
  for (const TrackInput& t : tracks) {
    if (t.status == tracking::TrackStatus::Tentative || t.status == tracking::TrackStatus::Deleted) continue;
    if (t.status == tracking::TrackStatus::Coasting && !coasting_ok) continue;
    if (!t.rel_position_ned_m.allFinite() || !t.rel_velocity_ned_mps.allFinite()) {
      ++out.not_finite;
      continue;
    }
    Intruder in;
    in.id = t.id;
    in.position_ned_m = own.position_ned_m + t.rel_position_ned_m;
    in.velocity_ned_mps = own.velocity_ned_mps + t.rel_velocity_ned_mps;
    in.covariance = t.rel_covariance.allFinite() ? t.rel_covariance : Mat6::Zero();
    out.intruders.push_back(in);
  }
  return out;
}

AvoidanceStep::AvoidanceStep(const DaidalusConfig& alerting, const autopilot::AutopilotLimits& limits,
                             const AvoidanceConfig& decision)
    : logic_(alerting, limits, decision) {}

Decision AvoidanceStep::update(double time_s, const autopilot::AircraftKinematics& own, double height_agl_m,
                               const std::vector<Intruder>& intruders) {
  const autopilot::ReferenceSignals cur{own.speed_mps, own.flight_path_rad, own.track_rad};
  if (!logic_.last().active) nominal_ = cur;
  return logic_.update(time_s, own, Mat6::Zero(), intruders, nominal_.value_or(cur), height_agl_m);
}

}  // namespace dsaa::avoid
