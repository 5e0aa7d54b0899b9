#include "dsaa/autopilot/ownship_autopilot.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dsaa/config/config.hpp"
#include "dsaa/core/units.hpp"

namespace dsaa::autopilot {

using core::Vec3;

AutopilotLimits load_limits(const config::Config& c) {
  c.check_keys({"min_speed_mps", "max_speed_mps", "max_accel_mps2", "max_decel_mps2",
                "max_bank_deg", "max_turn_rate_rad_s", "max_climb_rate_mps",
                "max_descent_rate_mps", "max_vertical_accel_mps2"});
  AutopilotLimits l;
  l.min_speed_mps = c.get_range("min_speed_mps", 0.1, 1000.0, l.min_speed_mps);
  l.max_speed_mps = c.get_range("max_speed_mps", 0.1, 1000.0, l.max_speed_mps);
  if (l.max_speed_mps < l.min_speed_mps) c.fail("max_speed_mps", "must be >= min_speed_mps");
  l.max_accel_mps2 = c.get_positive("max_accel_mps2", l.max_accel_mps2);
  l.max_decel_mps2 = c.get_positive("max_decel_mps2", l.max_decel_mps2);
  l.max_bank_rad = c.get_angle("max_bank_deg", l.max_bank_rad);
  if (!(l.max_bank_rad > 0 && l.max_bank_rad < core::deg_to_rad(85)))
    c.fail("max_bank_deg", "must be in (0, 85)");
  l.max_turn_rate_rad_s = c.get_positive("max_turn_rate_rad_s", l.max_turn_rate_rad_s);
  l.max_climb_rate_mps = c.get_positive("max_climb_rate_mps", l.max_climb_rate_mps);
  l.max_descent_rate_mps = c.get_positive("max_descent_rate_mps", l.max_descent_rate_mps);
  l.max_vertical_accel_mps2 =
      c.get_positive("max_vertical_accel_mps2", l.max_vertical_accel_mps2);
  return l;
}

void validate(const AutopilotLimits& l) {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("autopilot limits: ") + what);
  };
  need(std::isfinite(l.min_speed_mps) && l.min_speed_mps > 0, "min_speed_mps must be > 0");
  need(std::isfinite(l.max_speed_mps) && l.max_speed_mps >= l.min_speed_mps,
       "max_speed_mps must be >= min_speed_mps");
  need(std::isfinite(l.max_accel_mps2) && l.max_accel_mps2 > 0, "max_accel_mps2 must be > 0");
  need(std::isfinite(l.max_decel_mps2) && l.max_decel_mps2 > 0, "max_decel_mps2 must be > 0");
  need(l.max_bank_rad > 0 && l.max_bank_rad < core::kPi / 2, "max_bank must be in (0, 90) deg");
  need(std::isfinite(l.max_turn_rate_rad_s) && l.max_turn_rate_rad_s > 0,
       "max_turn_rate_rad_s must be > 0");
  need(std::isfinite(l.max_climb_rate_mps) && l.max_climb_rate_mps > 0,
       "max_climb_rate_mps must be > 0");
  need(std::isfinite(l.max_descent_rate_mps) && l.max_descent_rate_mps > 0,
       "max_descent_rate_mps must be > 0");
  need(std::isfinite(l.max_vertical_accel_mps2) && l.max_vertical_accel_mps2 > 0,
       "max_vertical_accel_mps2 must be > 0");
}

core::Vec3 velocity_ned(double speed_mps, double flight_path_rad, double track_rad) {
  const double h = speed_mps * std::cos(flight_path_rad);
  return {h * std::cos(track_rad), h * std::sin(track_rad), -speed_mps * std::sin(flight_path_rad)};
}

OwnshipAutopilot::OwnshipAutopilot(const AutopilotLimits& limits) : limits_(limits) {
  validate(limits_);
}

void OwnshipAutopilot::refresh_derived() {
  AircraftKinematics& s = state_;
  s.track_rad = core::wrap_two_pi(s.track_rad);
  s.velocity_ned_mps = velocity_ned(s.speed_mps, s.flight_path_rad, s.track_rad);
  s.heading_rad = s.track_rad;
  s.pitch_rad = s.flight_path_rad;
  s.roll_rad = std::atan(s.speed_mps * s.turn_rate_rad_s / core::kStandardGravity);
}

void OwnshipAutopilot::reset(const AircraftKinematics& state) {
  if (!core::all_finite(state.time_s, state.speed_mps, state.flight_path_rad, state.track_rad) ||
      !state.position_ned_m.allFinite())
    throw std::invalid_argument("autopilot reset: state has a non-finite value");
  state_ = state;
  state_.turn_rate_rad_s = 0;
  refresh_derived();
  nominal_ = {state_.speed_mps, state_.flight_path_rad, state_.track_rad};
  command_.reset();
}

void OwnshipAutopilot::reset(double time_s, const Vec3& position_ned_m,
                             const Vec3& velocity_ned_mps) {
  if (!velocity_ned_mps.allFinite())
    throw std::invalid_argument("autopilot reset: velocity has a non-finite value");
  AircraftKinematics k;
  k.time_s = time_s;
  k.position_ned_m = position_ned_m;
  k.speed_mps = velocity_ned_mps.norm();
  const double h = velocity_ned_mps.head<2>().norm();
  k.flight_path_rad = std::atan2(-velocity_ned_mps.z(), h);
  k.track_rad = std::atan2(velocity_ned_mps.y(), velocity_ned_mps.x());
  reset(k);
}

void OwnshipAutopilot::set_route(const std::vector<Vec3>& waypoints_ned_m, double speed_mps,
                                 double capture_radius_m) {
  for (size_t i = 0; i < waypoints_ned_m.size(); ++i)
    if (!waypoints_ned_m[i].allFinite())
      throw std::invalid_argument("autopilot route: waypoint " + std::to_string(i) +
                                  " is not finite");
  if (!(std::isfinite(speed_mps) && speed_mps > 0))
    throw std::invalid_argument("autopilot route: speed must be > 0");
  if (!(std::isfinite(capture_radius_m) && capture_radius_m > 0))
    throw std::invalid_argument("autopilot route: capture radius must be > 0");
  route_ = waypoints_ned_m;
  route_start_ = state_.position_ned_m;
  route_speed_mps_ = speed_mps;
  capture_radius_m_ = capture_radius_m;
  wp_index_ = 0;
}

void OwnshipAutopilot::command(const ReferenceSignals& ref) {
  if (!std::isfinite(ref.speed_mps)) throw std::invalid_argument("autopilot command: speed_mps is not finite");
  if (!std::isfinite(ref.flight_path_rad))
    throw std::invalid_argument("autopilot command: flight_path_rad is not finite");
  if (!std::isfinite(ref.track_rad)) throw std::invalid_argument("autopilot command: track_rad is not finite");
  command_ = ref;
}

void OwnshipAutopilot::release() { command_.reset(); }

double OwnshipAutopilot::max_turn_rate(double speed_mps) const {
  const double v = std::max(speed_mps, 1e-3);
  return std::min(limits_.max_turn_rate_rad_s,
                  core::kStandardGravity * std::tan(limits_.max_bank_rad) / v);
}

ReferenceSignals OwnshipAutopilot::achievable(const ReferenceSignals& ref) const {
  ReferenceSignals r = ref;
  r.speed_mps = std::clamp(ref.speed_mps, limits_.min_speed_mps, limits_.max_speed_mps);
  const double v = std::max(state_.speed_mps, 1e-3);
  const double up = std::asin(std::min(1.0, limits_.max_climb_rate_mps / v));
  const double down = std::asin(std::min(1.0, limits_.max_descent_rate_mps / v));
  r.flight_path_rad = std::clamp(ref.flight_path_rad, -down, up);
  r.track_rad = core::wrap_two_pi(ref.track_rad);
  return r;
}

ReferenceSignals OwnshipAutopilot::active_reference() const {
  if (command_) return *command_;
  return nominal_reference();
}

ReferenceSignals OwnshipAutopilot::nominal_reference() const {
  if (wp_index_ < route_.size()) {
    const Vec3 d = route_[wp_index_] - state_.position_ned_m;
    const double hd = d.head<2>().norm();
    return {route_speed_mps_, std::atan2(-d.z(), std::max(hd, 1.0)),
            std::atan2(d.y(), d.x())};
  }
  return nominal_;
}

AircraftKinematics OwnshipAutopilot::step(double dt) {
  if (!(std::isfinite(dt) && dt > 0))
    throw std::invalid_argument("autopilot step: dt must be finite and > 0");
  // Waypoint sequencing, also while a command is flown: a waypoint is done when inside the
  // capture radius or when the aircraft has passed the plane normal to its leg.
  while (wp_index_ < route_.size()) {
    const Vec3& wp = route_[wp_index_];
    const Vec3& prev = wp_index_ == 0 ? route_start_ : route_[wp_index_ - 1];
    const Eigen::Vector2d leg = (wp - prev).head<2>();
    const Eigen::Vector2d rel = (state_.position_ned_m - wp).head<2>();
    const bool passed = rel.norm() < capture_radius_m_ || (leg.norm() > 1.0 && rel.dot(leg) > 0);
    if (!passed) break;
    ++wp_index_;
    if (wp_index_ >= route_.size()) nominal_ = {route_speed_mps_, 0.0, state_.track_rad};
  }
  const ReferenceSignals ref = achievable(active_reference());
  AircraftKinematics& s = state_;
  const double v0 = s.speed_mps, g0 = s.flight_path_rad, c0 = s.track_rad;

  const double v1 = v0 + std::clamp(ref.speed_mps - v0, -limits_.max_decel_mps2 * dt,
                                    limits_.max_accel_mps2 * dt);
  const double vm = 0.5 * (v0 + v1);
  const double gamma_rate = limits_.max_vertical_accel_mps2 / std::max(vm, 1e-3);
  const double g1 = g0 + std::clamp(ref.flight_path_rad - g0, -gamma_rate * dt, gamma_rate * dt);
  const double dchi = core::angle_diff(ref.track_rad, c0);
  const double wmax = max_turn_rate(vm);
  const double w = std::copysign(std::min(wmax, std::abs(dchi) / dt), dchi);
  const double c1 = c0 + w * dt;

  const double hm = 0.5 * (v0 * std::cos(g0) + v1 * std::cos(g1));
  Vec3 dp;
  if (std::abs(w) > 1e-12) {
    dp.x() = hm / w * (std::sin(c1) - std::sin(c0));
    dp.y() = hm / w * (std::cos(c0) - std::cos(c1));
  } else {
    dp.x() = hm * std::cos(c0) * dt;
    dp.y() = hm * std::sin(c0) * dt;
  }
  dp.z() = -0.5 * (v0 * std::sin(g0) + v1 * std::sin(g1)) * dt;

  s.time_s += dt;
  s.position_ned_m += dp;
  s.speed_mps = v1;
  s.flight_path_rad = g1;
  s.track_rad = c1;
  s.turn_rate_rad_s = w;
  refresh_derived();
  return s;
}

}  // namespace dsaa::autopilot
