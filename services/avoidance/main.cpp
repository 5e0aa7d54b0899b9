// avoidance — turns fused tracks and the own-ship navigation state into DO-365 threats (10 Hz)
// and escape manoeuvres as autopilot reference signals (thesis 2.1), published on change.
// The logic is common/avoid (AvoidanceLogic); this file only converts messages. README.md here.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <optional>

#include "dsaa/autopilot/ownship_autopilot.hpp"
#include "dsaa/avoid/avoidance.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/runtime/service.hpp"
#include "dsaa_msgs/Avoid.h"
#include "dsaa_msgs/AvoidPubSubTypes.h"
#include "dsaa_msgs/Gcs.h"
#include "dsaa_msgs/GcsPubSubTypes.h"
#include "dsaa_msgs/Navigation.h"
#include "dsaa_msgs/NavigationPubSubTypes.h"
#include "dsaa_msgs/Tracks.h"
#include "dsaa_msgs/TracksPubSubTypes.h"

using namespace dsaa;

namespace {

core::Vec3 v3(const msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }

msg::AvoidMode parse_mode(const std::string& s) {
  if (s == "off") return msg::AVOID_OFF;
  if (s == "advisory") return msg::AVOID_ADVISORY;
  return msg::AVOID_AUTO;
}

/// Own-ship kinematics from a navigation solution (no wind: track = course over ground).
autopilot::AircraftKinematics own_from_nav(const msg::NavState& n) {
  autopilot::AircraftKinematics k;
  k.time_s = core::ns_to_s(n.header().sample_time_ns());
  k.position_ned_m = v3(n.position_ned_m());
  k.velocity_ned_mps = v3(n.velocity_ned_mps());
  k.speed_mps = k.velocity_ned_mps.norm();
  k.flight_path_rad = std::atan2(-k.velocity_ned_mps.z(), k.velocity_ned_mps.head<2>().norm());
  k.track_rad = core::wrap_two_pi(std::atan2(k.velocity_ned_mps.y(), k.velocity_ned_mps.x()));
  k.heading_rad = n.heading_rad();
  k.pitch_rad = n.pitch_rad();
  k.roll_rad = n.roll_rad();
  return k;
}

double nan_if_none(const std::optional<double>& v) { return v ? *v : core::kNaN; }

msg::Threat to_msg(const avoid::IntruderThreat& t) {
  const avoid::ThreatAssessment& a = t.assessment;
  msg::Threat m;
  m.track_id(static_cast<uint32_t>(t.id));
  m.alert_level(static_cast<uint8_t>(a.alert_level));
  m.alerter(a.alerter.substr(0, 32));
  m.bubble_threat(a.bubble_threat);
  m.time_to_violation_s(nan_if_none(a.time_to_violation_s));
  m.hsep_m(a.hsep_m);
  m.vsep_m(a.cpa.vsep_m);
  m.hclosure_mps(a.hclosure_mps);
  m.vclosure_mps(a.vclosure_mps);
  m.hmd_m(a.hmd_m);
  m.vmd_m(a.vmd_m);
  m.tcpa_s(a.tcpa_s);
  m.dcpa_m(a.dcpa_m);
  m.vcpa_m(a.cpa.vcpa_m);
  m.taumod_s(nan_if_none(a.taumod_s));
  m.dcpa_sigma_m(a.cpa.dcpa_sigma_m);
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  return runtime::run_service(argc, argv, "avoidance", [](runtime::Service& svc) {
    const auto c = svc.config().child("avoidance");
    c.check_keys({"rate_hz", "mode", "alerting_config", "stale_after_s", "stale_release_s", "min_track_status",
                  "decision", "autopilot"});
    const double rate_hz = c.get_range("rate_hz", 1, 50, 10);
    const double stale_after_s = c.get_range("stale_after_s", 0.1, 10, 1.0);
    // Fail safe: an escape in progress is held this long after its inputs went stale (the
    // last command stands: the manoeuvre away from the threat), then released (an inactive
    // command back to the references before the escape) until fresh tracks and navigation
    // decide again.
    const double stale_release_s = c.get_range("stale_release_s", 0, 60, 5.0);
    std::atomic<int> mode{static_cast<int>(parse_mode(c.get_enum("mode", {"off", "advisory", "auto"}, "auto")))};
    const bool coasting_ok =
        c.get_enum("min_track_status", {"firm", "coasting"}, "coasting") == "coasting";
    const std::string alerting_path = svc.resolve_path(
        c.get<std::string>("alerting_config", "daidalus/DO_365B_no_SUM.conf"));
    const avoid::DaidalusConfig alerting = avoid::load_alerting_config(alerting_path);
    avoid::AvoidanceConfig decision;
    if (auto d = c.optional_child("decision")) decision = avoid::load_avoidance_config(*d);
    autopilot::AutopilotLimits limits;
    if (auto a = c.optional_child("autopilot")) limits = autopilot::load_limits(*a);
    avoid::AvoidanceLogic logic(alerting, limits, decision);
    svc.log().info("alerting {} (default alerter {}), trigger level {}, {} Hz", alerting_path,
                   alerting.default_alerter, decision.trigger_level, rate_hz);
    if (const std::string note = avoid::unused_keys_note(alerting, alerting_path); !note.empty())
      svc.log().info("{}", note);

    std::mutex m;
    std::optional<msg::TrackList> tracks;
    std::optional<msg::NavState> nav;
    int64_t tracks_rx_ns = 0, nav_rx_ns = 0;
    core::MonotonicClock mono;

    auto tracks_r = svc.reader<msg::TrackListPubSubType>(
        svc.topic("tracks", "dsaa/tracks"), "state_reliable",
        [&](const msg::TrackList& t, const runtime::SampleMeta&) {
          std::lock_guard<std::mutex> l(m);
          tracks = t;
          tracks_rx_ns = mono.now_ns();
        });
    auto nav_r = svc.reader<msg::NavStatePubSubType>(
        svc.topic("nav", "dsaa/nav/state"), "sensor_fast",
        [&](const msg::NavState& n, const runtime::SampleMeta&) {
          if (!n.valid()) return;
          std::lock_guard<std::mutex> l(m);
          nav = n;
          nav_rx_ns = mono.now_ns();
        });
    auto gcs_r = svc.reader<msg::GcsCommandPubSubType>(
        svc.topic("gcs_commands", "dsaa/gcs/commands"), "command",
        [&](const msg::GcsCommand& g, const runtime::SampleMeta&) {
          if (g.command() != msg::GCS_SET_AVOID_MODE) return;
          if (g.int_param() < static_cast<int>(msg::AVOID_OFF) || g.int_param() > static_cast<int>(msg::AVOID_AUTO)) {
            svc.counters().add("err.bad_avoid_mode");
            svc.log().warn("GCS_SET_AVOID_MODE with unknown mode {} from {}", g.int_param(), g.origin());
            return;
          }
          mode = static_cast<int>(g.int_param());
          svc.log().info("avoid mode set to {} by {}", g.int_param(), g.origin());
        });
    auto threats_w = svc.writer<msg::ThreatListPubSubType>(svc.topic("threats", "dsaa/avoid/threats"),
                                                           "state_reliable");
    auto command_w = svc.writer<msg::ManeuverCommandPubSubType>(
        svc.topic("command", "dsaa/avoid/command"), "latched");

    std::optional<autopilot::ReferenceSignals> nominal;  // references before the escape
    int last_mode = -1;
    bool last_active = false;
    int64_t last_tracks_sample_ns = 0;
    int64_t stale_since_ns = 0;  // mono time the inputs went stale (0: fresh)
    msg::ManeuverCommand last_cmd;
    svc.set_state(runtime::State::Degraded, "waiting for tracks and navigation");
    svc.run_at(rate_hz, [&] {
      std::optional<msg::TrackList> tl;
      std::optional<msg::NavState> ns;
      {
        std::lock_guard<std::mutex> l(m);
        const int64_t now = mono.now_ns();
        // Stale after stale_after_s without a sample, or at once when the producer is gone
        // (its liveliness lapsed: 0.75 s after a kill, deploy/qos).
        if (tracks && !tracks_r->writers_lost() && core::ns_to_s(now - tracks_rx_ns) <= stale_after_s) tl = tracks;
        if (nav && !nav_r->writers_lost() && core::ns_to_s(now - nav_rx_ns) <= stale_after_s) ns = nav;
      }
      if (!tl || !ns) {
        const std::string what = !ns ? (nav_r->writers_lost() ? "navigation stale (no live writer)" : "navigation stale")
                                     : (tracks_r->writers_lost() ? "tracks stale (no live writer)" : "tracks stale");
        if (svc.state() == runtime::State::Running) svc.set_state(runtime::State::Degraded, what);
        const int64_t now = mono.now_ns();
        if (stale_since_ns == 0) stale_since_ns = now;
        if (last_active && core::ns_to_s(now - stale_since_ns) >= stale_release_s) {
          msg::ManeuverCommand cmd = last_cmd;
          // In the tracks' time base: the last track sample plus the time since.
          cmd.header().sample_time_ns(last_tracks_sample_ns + (now - stale_since_ns) + core::s_to_ns(stale_after_s));
          cmd.active(false);
          if (nominal) {
            cmd.demanded_speed_mps(nominal->speed_mps);
            cmd.demanded_flight_path_rad(nominal->flight_path_rad);
            cmd.demanded_track_rad(core::wrap_two_pi(nominal->track_rad));
          }
          cmd.predicted_miss_m(core::kNaN);
          cmd.reason((what + ": escape released after " + fmt::format("{:g}", stale_release_s) + " s").substr(0, 96));
          command_w->publish(cmd);
          svc.counters().add("commands");
          svc.counters().add("released_stale");
          svc.log().warn("{} for {:.1f} s: escape released (inactive command, references before the escape)", what,
                         core::ns_to_s(now - stale_since_ns));
          last_active = false;
          last_cmd = cmd;
        }
        return;
      }
      stale_since_ns = 0;
      if (tl->header().sample_time_ns() == last_tracks_sample_ns) return;  // nothing new
      last_tracks_sample_ns = tl->header().sample_time_ns();
      if (svc.state() != runtime::State::Running) svc.set_state(runtime::State::Running);

      const auto own = own_from_nav(*ns);
      if (!own.position_ned_m.allFinite() || !own.velocity_ned_mps.allFinite()) {
        svc.counters().add("err.nav_not_finite");
        return;
      }
      std::vector<avoid::Intruder> intruders;
      for (const msg::Track& t : tl->tracks()) {
        if (t.status() == msg::TRACK_TENTATIVE || t.status() == msg::TRACK_DELETED) continue;
        if (t.status() == msg::TRACK_COASTING && !coasting_ok) continue;
        const auto& x = t.state_ned();
        avoid::Intruder in;
        in.id = t.track_id();
        // Track states are relative (intruder minus own-ship) with a relative covariance.
        const core::Vec3 p_rel(x[0], x[1], x[2]), v_rel(x[3], x[4], x[5]);
        if (!p_rel.allFinite() || !v_rel.allFinite()) {
          svc.counters().add("err.track_not_finite");
          continue;
        }
        in.position_ned_m = own.position_ned_m + p_rel;
        in.velocity_ned_mps = own.velocity_ned_mps + v_rel;
        for (int r = 0; r < 6; ++r)
          for (int q = 0; q < 6; ++q) in.covariance(r, q) = t.covariance_ned()[r * 9 + q];
        if (!in.covariance.allFinite()) in.covariance.setZero();
        intruders.push_back(in);
      }
      const double t_s = core::ns_to_s(tl->header().sample_time_ns());
      const auto cur = autopilot::ReferenceSignals{own.speed_mps, own.flight_path_rad, own.track_rad};
      if (!logic.last().active) nominal = cur;
      avoid::Decision d;
      try {
        d = logic.update(t_s, own, avoid::Mat6::Zero(), intruders, nominal.value_or(cur));
      } catch (const std::exception& e) {
        svc.counters().add("err.decision");
        svc.log().error("decision failed: {}", e.what());
        return;
      }

      msg::ThreatList list;
      list.header().sample_time_ns(tl->header().sample_time_ns());
      list.max_alert_level(static_cast<uint8_t>(d.max_alert_level));
      for (const auto& th : d.threats) {
        if (list.threats().size() >= 128) break;
        list.threats().push_back(to_msg(th));
      }
      threats_w->publish(list);
      const auto lost = std::count_if(d.threats.begin(), d.threats.end(), [](const avoid::IntruderThreat& th) { return th.remembered; });
      if (lost > 0) svc.counters().add("threats_dead_reckoned", static_cast<uint64_t>(lost));

      const int md = mode.load();
      const bool active = d.active && md != msg::AVOID_OFF;
      if (d.changed || md != last_mode || active != last_active) {
        msg::ManeuverCommand cmd;
        cmd.header().sample_time_ns(tl->header().sample_time_ns());
        cmd.mode(static_cast<msg::AvoidMode>(md));
        cmd.active(active);
        cmd.track_id(static_cast<uint32_t>(d.cause_id));
        cmd.alert_level(static_cast<uint8_t>(d.max_alert_level));
        cmd.demanded_speed_mps(d.reference.speed_mps);
        cmd.demanded_flight_path_rad(d.reference.flight_path_rad);
        cmd.demanded_track_rad(core::wrap_two_pi(d.reference.track_rad));
        cmd.predicted_miss_m(d.active ? d.maneuver.prediction.min_distance_m : core::kNaN);
        cmd.reason(d.reason.substr(0, 96));
        command_w->publish(cmd);
        last_cmd = cmd;
        svc.counters().add("commands");
        svc.log().info("command: {} mode {} track {:.1f} deg, flight path {:.1f} deg, speed {:.1f} m/s ({})",
                       active ? "ACTIVE" : "inactive", md, core::rad_to_deg(cmd.demanded_track_rad()),
                       core::rad_to_deg(cmd.demanded_flight_path_rad()), cmd.demanded_speed_mps(), d.reason);
        last_mode = md;
        last_active = active;
      }
    });
  });
}
