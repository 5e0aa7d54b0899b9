#include "dsaa/avoid/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "dsaa/core/units.hpp"

namespace dsaa::avoid {

using autopilot::AircraftKinematics;

namespace {

struct Truth {
  Vec3 p, v;
};

bool truth_at(const daa::DaaFile& f, const core::LocalNed& frame, size_t i, double t, Truth& out) {
  daa::DaaSample s;
  if (!daa::state_at(f.aircraft[i], t, s)) return false;
  out.p = daa::position_ned(s, f.geodetic, frame);
  out.v = daa::velocity_ned(s);
  return true;
}

AircraftKinematics kinematics_of(double t, const Truth& tr) {
  AircraftKinematics k;
  k.time_s = t;
  k.position_ned_m = tr.p;
  k.velocity_ned_mps = tr.v;
  k.speed_mps = tr.v.norm();
  k.flight_path_rad = std::atan2(-tr.v.z(), horiz(tr.v).norm());
  k.track_rad = core::wrap_two_pi(std::atan2(tr.v.y(), tr.v.x()));
  k.heading_rad = k.track_rad;
  k.pitch_rad = k.flight_path_rad;
  return k;
}

}  // namespace

ClosedLoopResult run_closed_loop(const daa::DaaFile& f, const DaidalusConfig& alerting,
                                 const autopilot::AutopilotLimits& limits,
                                 const AvoidanceConfig& avoid, const ClosedLoopConfig& cfg,
                                 std::vector<ClosedLoopSample>* trace) {
  if (f.aircraft.size() < 2) throw std::invalid_argument("closed loop: no intruder in the file");
  if (!(cfg.dt_s > 0 && cfg.decision_period_s >= cfg.dt_s))
    throw std::invalid_argument("closed loop: need 0 < dt_s <= decision_period_s");
  core::LocalNed frame;
  if (f.geodetic) frame = core::LocalNed(f.aircraft[0].samples.front().lla);
  double t0 = f.aircraft[0].samples.front().time_s, t1 = f.aircraft[0].samples.back().time_s;
  for (size_t i = 1; i < f.aircraft.size(); ++i) {
    t0 = std::max(t0, f.aircraft[i].samples.front().time_s);
    t1 = std::min(t1, f.aircraft[i].samples.back().time_s);
  }
  if (!(t1 > t0)) throw std::invalid_argument("closed loop: aircraft do not overlap in time");

  AvoidanceLogic logic(alerting, limits, avoid);
  const Detector sep = logic.planner().separation();
  autopilot::OwnshipAutopilot ap(limits);
  bool takeover = false;
  double track_at_takeover = 0;
  ClosedLoopResult res;
  res.min_hsep_m = res.min_distance_m = std::numeric_limits<double>::infinity();
  autopilot::ReferenceSignals last_ref{};
  bool last_active = false;

  const int steps = static_cast<int>(std::floor((t1 - t0) / cfg.dt_s));
  const int decide_every = std::max(1, static_cast<int>(std::lround(cfg.decision_period_s / cfg.dt_s)));
  Truth own_truth;
  AircraftKinematics own;
  for (int k = 0; k <= steps; ++k) {
    const double t = t0 + k * cfg.dt_s;
    if (!takeover) {
      truth_at(f, frame, 0, t, own_truth);
      own = kinematics_of(t, own_truth);
    }
    std::vector<Intruder> intruders;
    std::vector<Truth> intr;
    for (size_t i = 1; i < f.aircraft.size(); ++i) {
      Truth tr;
      if (!truth_at(f, frame, i, t, tr)) continue;
      intr.push_back(tr);
      Intruder in;
      in.id = i;
      in.position_ned_m = tr.p;
      in.velocity_ned_mps = tr.v;
      intruders.push_back(in);
    }
    // Separation metrics over the coming step (straight-line segment minimum).
    for (const Truth& tr : intr) {
      const Vec3 s = tr.p - own.position_ned_m;
      const Vec3 v = tr.v - own.velocity_ned_mps;
      const double tc = k < steps ? std::clamp(horizontal_tcpa(horiz(s), horiz(v)), 0.0, cfg.dt_s) : 0.0;
      const Vec3 sc = s + tc * v;
      const double h = horiz(sc).norm(), vv = std::abs(sc.z());
      if (h < res.min_hsep_m) {
        res.min_hsep_m = h;
        res.vsep_at_min_hsep_m = vv;
        res.time_of_min_hsep_s = t + tc;
      }
      res.min_distance_m = std::min(res.min_distance_m, sc.norm());
      if (h < alerting.params.horizontal_nmac_m && vv < alerting.params.vertical_nmac_m) res.nmac = true;
      if (sep.violation(sc, v)) res.well_clear_violated = true;
    }
    if (cfg.avoidance && k % decide_every == 0) {
      const autopilot::ReferenceSignals nominal =
          takeover ? ap.nominal_reference()
                   : autopilot::ReferenceSignals{own.speed_mps, own.flight_path_rad, own.track_rad};
      const Decision d = logic.update(t, own, Mat6::Zero(), intruders, nominal);
      res.max_alert_level = std::max(res.max_alert_level, d.max_alert_level);
      if (d.active && !takeover) {
        takeover = true;
        ap.reset(own);
        track_at_takeover = own.track_rad;
        std::vector<Vec3> route;
        double speed_sum = 0;
        int n = 0;
        for (double tw = t + cfg.route_spacing_s; tw <= t1; tw += cfg.route_spacing_s) {
          Truth w;
          if (!truth_at(f, frame, 0, tw, w)) break;
          route.push_back(w.p);
          speed_sum += w.v.norm();
          ++n;
        }
        if (n > 0) ap.set_route(route, speed_sum / n, cfg.capture_radius_m);
        res.first_command_time_s = t;
        res.first_maneuver = d.maneuver.description;
      }
      if (takeover) {
        if (d.active) {
          if (!last_active || std::abs(core::angle_diff(d.reference.track_rad, last_ref.track_rad)) > 1e-9 ||
              std::abs(d.reference.flight_path_rad - last_ref.flight_path_rad) > 1e-9 ||
              std::abs(d.reference.speed_mps - last_ref.speed_mps) > 1e-9)
            ++res.commands;
          ap.command(d.reference);
          res.max_track_change_rad = std::max(
              res.max_track_change_rad, std::abs(core::angle_diff(d.reference.track_rad, track_at_takeover)));
          last_ref = d.reference;
        } else {
          ap.release();
        }
      }
      last_active = d.active;
    }
    if (trace) {
      ClosedLoopSample smp;
      smp.time_s = t;
      smp.own_ned_m = own.position_ned_m;
      for (const Truth& tr : intr) smp.intruders_ned_m.push_back(tr.p);
      smp.max_alert_level = logic.last().max_alert_level;
      smp.active = logic.last().active;
      trace->push_back(std::move(smp));
    }
    if (takeover && k < steps) own = ap.step(cfg.dt_s);
  }
  return res;
}

}  // namespace dsaa::avoid
