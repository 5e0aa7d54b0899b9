#include "dsaa/avoid/maneuver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "dsaa/config/config.hpp"
#include "dsaa/core/frames.hpp"
#include "dsaa/core/units.hpp"

namespace dsaa::avoid {

using autopilot::AircraftKinematics;
using autopilot::OwnshipAutopilot;
using autopilot::ReferenceSignals;

ManeuverConfig load_maneuver_config(const config::Config& c) {
  c.check_keys({"horizon_s", "step_s", "tail_s", "track_step_deg", "max_track_change_deg",
                "flight_path_step_deg", "speed_step_mps", "use_track", "use_flight_path",
                "use_speed", "combine", "track_scale_deg", "flight_path_scale_deg",
                "speed_scale_mps", "left_turn_penalty", "separation_margin", "reversal_penalty",
                "min_height_agl_m", "keep_in_view"});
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
  m.separation_margin = c.get_range("separation_margin", 1, 5, m.separation_margin);
  m.reversal_penalty = c.get_range("reversal_penalty", 0, 100, m.reversal_penalty);
  m.min_height_agl_m = c.get_range("min_height_agl_m", 0, 3000, m.min_height_agl_m);
  if (auto v = c.optional_child("keep_in_view")) {
    v->check_keys({"half_width_deg", "half_height_deg", "cost_per_s"});
    m.view_half_width_rad = v->get_angle("half_width_deg", m.view_half_width_rad);
    m.view_half_height_rad = v->get_angle("half_height_deg", m.view_half_height_rad);
    m.view_cost_per_s = v->get_range("cost_per_s", 0, 100, m.view_cost_per_s);
    if (!(m.view_half_width_rad > 0 && m.view_half_width_rad < core::kPi / 2))
      v->fail("half_width_deg", "must be in (0, 90)");
    if (!(m.view_half_height_rad > 0 && m.view_half_height_rad < core::kPi / 2))
      v->fail("half_height_deg", "must be in (0, 90)");
  }
  if (!(m.track_step_rad > 0)) c.fail("track_step_deg", "must be > 0");
  if (!(m.flight_path_step_rad > 0)) c.fail("flight_path_step_deg", "must be > 0");
  if (!(m.max_track_change_rad > 0 && m.max_track_change_rad <= core::kPi))
    c.fail("max_track_change_deg", "must be in (0, 180]");
  if (!(m.track_scale_rad > 0)) c.fail("track_scale_deg", "must be > 0");
  if (!(m.flight_path_scale_rad > 0)) c.fail("flight_path_scale_deg", "must be > 0");
  return m;
}

namespace {
Detector with_margin(const Detector& d, double margin) {
  if (!(margin >= 1.0)) throw std::invalid_argument("maneuver config: separation_margin must be >= 1");
  if (margin == 1.0) return d;
  WcvTable t = d.table();
  t.dthr_m *= margin;
  t.hmd_m *= margin;
  t.zthr_m *= margin;
  return Detector(d.name() + " x" + std::to_string(margin).substr(0, 4), d.kind(), t);
}

/// Whether the line of sight `s` (NED, intruder - own) is inside the body-frame view box.
bool in_view(const AircraftKinematics& k, const Vec3& s, double half_w, double half_h) {
  const Vec3 b = core::m321(k.heading_rad, k.pitch_rad, k.roll_rad) * s;
  if (!(b.x() > 0)) return false;
  const core::Rae r = core::cartesian_to_rae(b);
  return std::abs(r.azimuth_rad) <= half_w && std::abs(r.elevation_rad) <= half_h;
}
}  // namespace

ManeuverPlanner::ManeuverPlanner(const autopilot::AutopilotLimits& limits,
                                 const ManeuverConfig& cfg, const Detector& separation)
    : limits_(limits), cfg_(cfg), separation_(with_margin(separation, cfg.separation_margin)) {
  autopilot::validate(limits_);
  if (!(cfg_.step_s > 0 && cfg_.horizon_s >= cfg_.step_s))
    throw std::invalid_argument("maneuver config: need 0 < step_s <= horizon_s");
}

ManeuverPrediction ManeuverPlanner::evaluate(const AircraftKinematics& own,
                                             const ReferenceSignals& ref,
                                             const std::vector<IntruderState>& intruders,
                                             double height_agl_m) const {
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
  // Terrain floor: never below it, or below the height now when already under it.
  const bool floor_on = cfg_.min_height_agl_m > 0 && std::isfinite(height_agl_m);
  const double floor_m = floor_on ? std::min(cfg_.min_height_agl_m, height_agl_m) : 0.0;
  for (int i = 0; i <= n; ++i) {
    const double t = i * cfg_.step_s;
    const bool last = i == n;
    if (floor_on) {
      const double h = height_agl_m + (own.position_ned_m.z() - k.position_ned_m.z());
      // The tail flies the last state straight: its lowest point is its end when descending.
      const double h_low = last ? std::min(h, h - cfg_.tail_s * k.velocity_ned_mps.z()) : h;
      p.min_height_agl_m = std::fmin(p.min_height_agl_m, h_low);  // NaN (none yet) gives way
      if (h_low < floor_m - 1e-6) {
        p.clear = false;
        if (last) {
          const double vz = k.velocity_ned_mps.z();  // descending (> 0) when the tail ends below
          p.below_floor_s += h < floor_m - 1e-6 ? cfg_.tail_s : std::max(0.0, cfg_.tail_s - (h - floor_m) / vz);
        } else {
          p.below_floor_s += cfg_.step_s;
        }
      }
    }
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
      // Out of view while still approaching (horizontal range closing).
      if (cfg_.view_cost_per_s > 0 && !last && horiz(s).dot(horiz(v)) < 0 &&
          !in_view(k, s, cfg_.view_half_width_rad, cfg_.view_half_height_rad))
        p.out_of_view_s += cfg_.step_s;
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
                               const std::vector<IntruderState>& intruders,
                               const PlanContext* ctx, double height_agl_m) const {
  const ReferenceSignals base{own.speed_mps, own.flight_path_rad, own.track_rad};
  const ReferenceSignals& nominal = ctx ? ctx->nominal : base;
  auto sense_of = [&](const ReferenceSignals& r) {
    auto sign = [](double x) { return x > 1e-9 ? 1 : (x < -1e-9 ? -1 : 0); };
    return ManeuverSense{sign(core::angle_diff(r.track_rad, nominal.track_rad)),
                         sign(r.flight_path_rad - nominal.flight_path_rad)};
  };
  Maneuver m;
  m.reference = base;
  m.prediction = evaluate(own, base, intruders, height_agl_m);
  m.description = "hold";
  m.sense = sense_of(base);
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
  auto reference_of = [&](const Candidate& c) {
    return ReferenceSignals{base.speed_mps + c.dspeed, base.flight_path_rad + c.dgamma,
                            core::wrap_two_pi(base.track_rad + c.dtrack)};
  };
  auto reverses = [&](const Candidate& c) {
    if (!ctx) return false;
    const ManeuverSense s = sense_of(reference_of(c));
    return (ctx->sense.track != 0 && s.track == -ctx->sense.track) ||
           (ctx->sense.vertical != 0 && s.vertical == -ctx->sense.vertical);
  };
  auto cost = [&](const Candidate& c) {
    return std::abs(c.dtrack) / cfg_.track_scale_rad +
           std::abs(c.dgamma) / cfg_.flight_path_scale_rad +
           std::abs(c.dspeed) / cfg_.speed_scale_mps + (c.dtrack < 0 ? cfg_.left_turn_penalty : 0) +
           (reverses(c) ? cfg_.reversal_penalty : 0);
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

  // Cheapest clear candidate; the view cost is only known after the prediction, so search in
  // manoeuvre-cost order and stop once the manoeuvre cost alone reaches the best total.
  Maneuver best_effort = m;
  for (const Candidate& c : cands) {
    if (m.found && c.cost >= m.cost) break;
    const ReferenceSignals ref = reference_of(c);
    const ManeuverPrediction p = evaluate(own, ref, intruders, height_agl_m);
    if (p.clear) {
      const double total = c.cost + cfg_.view_cost_per_s * p.out_of_view_s;
      if (!m.found || total < m.cost) {
        m.found = true;
        m.reference = ref;
        m.cost = total;
        m.prediction = p;
        m.description = describe(c);
        m.sense = sense_of(ref);
      }
      continue;
    }
    if (m.found) continue;
    // Best effort: above the terrain floor first, then the least violation, then the widest miss.
    const auto& b = best_effort.prediction;
    const bool lower = p.below_floor_s > b.below_floor_s + 1e-9;
    if (!lower && (p.below_floor_s < b.below_floor_s - 1e-9 || p.violation_s < b.violation_s - 1e-9 ||
                   (p.violation_s <= b.violation_s + 1e-9 && p.min_norm_sep > b.min_norm_sep))) {
      best_effort.reference = ref;
      best_effort.cost = c.cost;
      best_effort.prediction = p;
      best_effort.description = describe(c) + " (best effort)";
      best_effort.sense = sense_of(ref);
    }
  }
  if (m.found) return m;
  best_effort.found = false;
  best_effort.needed = true;
  return best_effort;
}

}  // namespace dsaa::avoid
