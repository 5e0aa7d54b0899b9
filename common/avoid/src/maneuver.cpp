#include "dsaa/avoid/maneuver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "dsaa/config/config.hpp"
#include "dsaa/core/units.hpp"

namespace dsaa::avoid {

using autopilot::AircraftKinematics;
using autopilot::OwnshipAutopilot;
using autopilot::ReferenceSignals;

ManeuverConfig load_maneuver_config(const config::Config& c) {
  c.check_keys({"horizon_s", "step_s", "tail_s", "track_step_deg", "max_track_change_deg",
                "flight_path_step_deg", "speed_step_mps", "use_track", "use_flight_path",
                "use_speed", "combine", "track_scale_deg", "flight_path_scale_deg",
                "speed_scale_mps", "left_turn_penalty"});
  ManeuverConfig m;
  m.horizon_s = c.get_range("horizon_s", 5, 600, m.horizon_s);
  m.step_s = c.get_range("step_s", 0.05, 5, m.step_s);
  m.tail_s = c.get_range("tail_s", 0, 600, m.tail_s);
  m.track_step_rad = c.get_angle("track_step_deg", m.track_step_rad);
  m.max_track_change_rad = c.get_angle("max_track_change_deg", m.max_track_change_rad);
  m.flight_path_step_rad = c.get_angle("flight_path_step_deg", m.flight_path_step_rad);
  m.speed_step_mps = c.get_positive("speed_step_mps", m.speed_step_mps);
  m.use_track = c.get<bool>("use_track", m.use_track);
  m.use_flight_path = c.get<bool>("use_flight_path", m.use_flight_path);
  m.use_speed = c.get<bool>("use_speed", m.use_speed);
  m.combine = c.get<bool>("combine", m.combine);
  m.track_scale_rad = c.get_angle("track_scale_deg", m.track_scale_rad);
  m.flight_path_scale_rad = c.get_angle("flight_path_scale_deg", m.flight_path_scale_rad);
  m.speed_scale_mps = c.get_positive("speed_scale_mps", m.speed_scale_mps);
  m.left_turn_penalty = c.get_range("left_turn_penalty", 0, 10, m.left_turn_penalty);
  if (!(m.track_step_rad > 0)) c.fail("track_step_deg", "must be > 0");
  if (!(m.flight_path_step_rad > 0)) c.fail("flight_path_step_deg", "must be > 0");
  if (!(m.max_track_change_rad > 0 && m.max_track_change_rad <= core::kPi))
    c.fail("max_track_change_deg", "must be in (0, 180]");
  if (!(m.track_scale_rad > 0)) c.fail("track_scale_deg", "must be > 0");
  if (!(m.flight_path_scale_rad > 0)) c.fail("flight_path_scale_deg", "must be > 0");
  return m;
}

ManeuverPlanner::ManeuverPlanner(const autopilot::AutopilotLimits& limits,
                                 const ManeuverConfig& cfg, const Detector& separation)
    : limits_(limits), cfg_(cfg), separation_(separation) {
  autopilot::validate(limits_);
  if (!(cfg_.step_s > 0 && cfg_.horizon_s >= cfg_.step_s))
    throw std::invalid_argument("maneuver config: need 0 < step_s <= horizon_s");
}

ManeuverPrediction ManeuverPlanner::evaluate(const AircraftKinematics& own,
                                             const ReferenceSignals& ref,
                                             const std::vector<IntruderState>& intruders) const {
  OwnshipAutopilot ap(limits_);
  ap.reset(own);
  ap.command(ref);
  const double dthr = std::max(separation_.table().dthr_m, 1.0);
  const double zthr = std::max(separation_.table().zthr_m, 1.0);
  ManeuverPrediction p;
  p.clear = true;
  p.min_norm_sep = std::numeric_limits<double>::infinity();
  p.min_distance_m = std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(std::ceil(cfg_.horizon_s / cfg_.step_s));
  AircraftKinematics k = ap.state();
  for (int i = 0; i <= n; ++i) {
    const double t = i * cfg_.step_s;
    const bool last = i == n;
    for (const IntruderState& in : intruders) {
      const Vec3 s = in.position_ned_m + t * in.velocity_ned_mps - k.position_ned_m;
      const Vec3 v = in.velocity_ned_mps - k.velocity_ned_mps;
      // Exact straight-line check over the next segment (the tail after the last step).
      const double seg = last ? cfg_.tail_s : cfg_.step_s;
      const ConflictInterval ci = separation_.conflict_interval(s, v, 0.0, seg);
      if (ci.conflict()) p.clear = false;
      // Separation metric at the segment's closest point.
      const double tc = std::clamp(horizontal_tcpa(horiz(s), horiz(v)), 0.0, seg);
      const Vec3 sc = s + tc * v;
      const double norm = std::max(horiz(sc).norm() / dthr, std::abs(sc.z()) / zthr);
      if (norm < p.min_norm_sep) {
        p.min_norm_sep = norm;
        p.min_hsep_m = horiz(sc).norm();
        p.min_vsep_m = std::abs(sc.z());
        p.worst_id = in.id;
      }
      p.min_distance_m = std::min(p.min_distance_m, sc.norm());
      const double now = std::max(horiz(s).norm() / dthr, std::abs(s.z()) / zthr);
      p.violation_s += std::max(0.0, 1.0 - now) * (last ? 0.0 : cfg_.step_s);
    }
    if (!last) k = ap.step(cfg_.step_s);
  }
  if (intruders.empty()) p.min_norm_sep = p.min_distance_m = 0;
  return p;
}

namespace {

struct Candidate {
  double dtrack = 0, dgamma = 0, dspeed = 0, cost = 0;
};

std::string describe(const Candidate& c) {
  std::string out;
  char buf[64];
  auto add = [&](const char* s) {
    if (!out.empty()) out += ", ";
    out += s;
  };
  if (c.dtrack != 0) {
    std::snprintf(buf, sizeof buf, "track %+.0f deg", core::rad_to_deg(c.dtrack));
    add(buf);
  }
  if (c.dgamma != 0) {
    std::snprintf(buf, sizeof buf, "flight path %+.1f deg", core::rad_to_deg(c.dgamma));
    add(buf);
  }
  if (c.dspeed != 0) {
    std::snprintf(buf, sizeof buf, "speed %+.0f m/s", c.dspeed);
    add(buf);
  }
  return out.empty() ? "hold" : out;
}

}  // namespace

Maneuver ManeuverPlanner::plan(const AircraftKinematics& own,
                               const std::vector<IntruderState>& intruders) const {
  const ReferenceSignals base{own.speed_mps, own.flight_path_rad, own.track_rad};
  Maneuver m;
  m.reference = base;
  m.prediction = evaluate(own, base, intruders);
  m.description = "hold";
  if (m.prediction.clear) {
    m.found = true;
    return m;
  }
  m.needed = true;

  // Candidate axes.
  std::vector<double> dtracks, dgammas, dspeeds;
  if (cfg_.use_track) {
    for (double d = cfg_.track_step_rad; d <= cfg_.max_track_change_rad + 1e-9;
         d += cfg_.track_step_rad) {
      dtracks.push_back(d);
      dtracks.push_back(-d);
    }
  }
  if (cfg_.use_flight_path) {
    const double v = std::max(own.speed_mps, 1e-3);
    const double up = std::asin(std::min(1.0, limits_.max_climb_rate_mps / v));
    const double down = -std::asin(std::min(1.0, limits_.max_descent_rate_mps / v));
    for (double g = down; g <= up + 1e-12; g += cfg_.flight_path_step_rad) {
      if (std::abs(g - own.flight_path_rad) > 1e-9) dgammas.push_back(g - own.flight_path_rad);
    }
    // Always include the limits themselves.
    if (std::abs(up - own.flight_path_rad) > 1e-9) dgammas.push_back(up - own.flight_path_rad);
    if (std::abs(down - own.flight_path_rad) > 1e-9) dgammas.push_back(down - own.flight_path_rad);
  }
  if (cfg_.use_speed) {
    for (double s = limits_.min_speed_mps; s <= limits_.max_speed_mps + 1e-9; s += cfg_.speed_step_mps)
      if (std::abs(s - own.speed_mps) > 1e-6) dspeeds.push_back(s - own.speed_mps);
    if (std::abs(limits_.max_speed_mps - own.speed_mps) > 1e-6)
      dspeeds.push_back(limits_.max_speed_mps - own.speed_mps);
  }
  auto cost = [&](const Candidate& c) {
    return std::abs(c.dtrack) / cfg_.track_scale_rad +
           std::abs(c.dgamma) / cfg_.flight_path_scale_rad +
           std::abs(c.dspeed) / cfg_.speed_scale_mps + (c.dtrack < 0 ? cfg_.left_turn_penalty : 0);
  };
  std::vector<Candidate> cands;
  for (double d : dtracks) cands.push_back({d, 0, 0});
  for (double g : dgammas) cands.push_back({0, g, 0});
  for (double s : dspeeds) cands.push_back({0, 0, s});
  if (cfg_.combine) {
    for (double d : dtracks)
      for (double g : dgammas) cands.push_back({d, g, 0});
  }
  for (Candidate& c : cands) c.cost = cost(c);
  std::stable_sort(cands.begin(), cands.end(),
                   [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });

  Maneuver best_effort = m;
  for (const Candidate& c : cands) {
    const ReferenceSignals ref{base.speed_mps + c.dspeed, base.flight_path_rad + c.dgamma,
                               core::wrap_two_pi(base.track_rad + c.dtrack)};
    const ManeuverPrediction p = evaluate(own, ref, intruders);
    if (p.clear) {
      m.found = true;
      m.reference = ref;
      m.cost = c.cost;
      m.prediction = p;
      m.description = describe(c);
      return m;
    }
    const auto& b = best_effort.prediction;
    if (p.violation_s < b.violation_s - 1e-9 ||
        (p.violation_s <= b.violation_s + 1e-9 && p.min_norm_sep > b.min_norm_sep)) {
      best_effort.reference = ref;
      best_effort.cost = c.cost;
      best_effort.prediction = p;
      best_effort.description = describe(c) + " (best effort)";
    }
  }
  best_effort.found = false;
  best_effort.needed = true;
  return best_effort;
}

}  // namespace dsaa::avoid
