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
#include "dsaa/avoid/avoidance_inputs.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/runtime/sensor_convert.hpp"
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


/// The fused tracks as avoidance takes them (states relative to the own-ship).
std::vector<avoid::TrackInput> to_tracks(const msg::TrackList& tl) {
  std::vector<avoid::TrackInput> v;
  v.reserve(tl.tracks().size());
  for (const msg::Track& t : tl.tracks()) {
    avoid::TrackInput in;
    in.id = t.track_id();
    in.status = runtime::from_msg(t.status());
    const auto& x = t.state_ned();
    in.rel_position_ned_m = {x[0], x[1], x[2]};
    in.rel_velocity_ned_mps = {x[3], x[4], x[5]};
    for (int r = 0; r < 6; ++r)
      for (int q = 0; q < 6; ++q) in.rel_covariance(r, q) = t.covariance_ned()[r * 9 + q];
    v.push_back(in);
  }
  return v;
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
    const avoid::AvoidanceServiceConfig cfg = avoid::load_avoidance_service_config(svc.config().child("avoidance"));
    const double rate_hz = cfg.rate_hz;
    const double stale_after_s = cfg.stale_after_s;
    // Fail safe: an escape in progress is held stale_release_s after its inputs went stale (the
    // last command stands: the manoeuvre away from the threat), then released (an inactive
    // command back to the references before the escape) until fresh tracks and navigation
    // decide again.
    const double stale_release_s = cfg.stale_release_s;
    std::atomic<int> mode{static_cast<int>(parse_mode(cfg.mode))};
    const avoid::DaidalusConfig alerting = avoid::load_alerting_config(cfg.alerting_config_path);
    avoid::AvoidanceStep step(alerting, cfg.limits, cfg.decision);
    svc.log().info("alerting {} (default alerter {}), trigger level {}, {} Hz", cfg.alerting_config_path,
                   alerting.default_alerter, cfg.decision.trigger_level, rate_hz);
    if (const std::string note = avoid::unused_keys_note(alerting, cfg.alerting_config_path); !note.empty())
      svc.log().info("{}", note);

    std::mutex m;
    std::optional<msg::TrackList> tracks;
    std::optional<msg::NavState> nav;
    int64_t tracks_rx_ns = 0, nav_rx_ns = 0;
    bool warned_no_ground = false;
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
          if (const auto& nominal = step.nominal()) {  // the references before the escape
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

      const auto own = avoid::own_kinematics(core::ns_to_s(ns->header().sample_time_ns()), v3(ns->position_ned_m()),
                                             v3(ns->velocity_ned_mps()), ns->heading_rad(), ns->pitch_rad(), ns->roll_rad());
      if (!own.position_ned_m.allFinite() || !own.velocity_ned_mps.allFinite()) {
        svc.counters().add("err.nav_not_finite");
        return;
      }
      const avoid::IntruderSet in = avoid::intruders_from_tracks(own, to_tracks(*tl), cfg.coasting_ok);
      if (in.not_finite > 0) svc.counters().add("err.track_not_finite", in.not_finite);
      const double t_s = core::ns_to_s(tl->header().sample_time_ns());
      avoid::Decision d;
      try {
        const double agl = avoid::height_above_ground(ns->alt_m(), ns->ground_alt_m());
        if (!std::isfinite(agl) && !warned_no_ground) {
          warned_no_ground = true;
          svc.log().warn("the navigation state carries no ground height: the escape's terrain floor is off");
        }
        d = step.update(t_s, own, agl, in.intruders);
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
