// can_bridge — the RTT box's CAN link to the flight control computer (docs/can.md).
// CAN -> DDS: the nine NAV frames of one counter become one dsaa/nav/state (nav_source CAN).
// DDS -> CAN: tracks, threats and the manoeuvre command, sent every 100 ms (the catalogue's
// period) as TRACK/TRACK_ANGLES, THREAT/THREAT_GEOM, MNVR_CMD/MNVR_INFO and DAA_STATUS.
// Every invalid frame is counted and logged by reason (can_service.hpp). README.md here.
#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>

#include "can_service.hpp"
#include "dsaa/can/codec.hpp"
#include "dsaa/core/frames.hpp"
#include "dsaa/core/stats.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/runtime/msg_convert.hpp"
#include "dsaa/runtime/service.hpp"
#include "dsaa_msgs/Avoid.h"
#include "dsaa_msgs/AvoidPubSubTypes.h"
#include "dsaa_msgs/Navigation.h"
#include "dsaa_msgs/NavigationPubSubTypes.h"
#include "dsaa_msgs/Tracks.h"
#include "dsaa_msgs/TracksPubSubTypes.h"

using namespace dsaa;

namespace {

msg::NavState to_msg(const can::NavData& n, const core::LocalNed& frame) {
  msg::NavState s;
  s.header().sample_time_ns(n.sample_time_us * 1000);
  s.nav_source(msg::NAV_SOURCE_CAN);
  s.valid(n.valid);
  s.lat_rad(n.lat_rad);
  s.lon_rad(n.lon_rad);
  s.alt_m(n.alt_m);
  s.position_ned_m(runtime::to_msg(frame.to_ned({n.lat_rad, n.lon_rad, n.alt_m})));
  s.velocity_ned_mps(runtime::to_msg(n.vel_ned_mps[0], n.vel_ned_mps[1], n.vel_ned_mps[2]));
  s.heading_rad(n.heading_rad);
  s.pitch_rad(n.pitch_rad);
  s.roll_rad(n.roll_rad);
  s.magnetic_declination_rad(n.declination_rad);
  s.body_rates_radps(runtime::to_msg(n.rates_radps[0], n.rates_radps[1], n.rates_radps[2]));
  s.accel_body_mps2(runtime::to_msg(n.accel_mps2[0], n.accel_mps2[1], n.accel_mps2[2]));
  s.position_sigma_ned_m(runtime::to_msg(n.pos_sigma_m[0], n.pos_sigma_m[1], n.pos_sigma_m[2]));
  s.velocity_sigma_ned_mps(runtime::to_msg(n.vel_sigma_mps[0], n.vel_sigma_mps[1], n.vel_sigma_mps[2]));
  s.attitude_sigma_rad(runtime::to_msg(n.att_sigma_rad[0], n.att_sigma_rad[1], n.att_sigma_rad[2]));
  s.ground_alt_m(std::numeric_limits<double>::quiet_NaN());  // the catalogue carries no terrain height (docs/can.md)
  return s;
}

can::ManeuverData from_msg(const msg::ManeuverCommand& c) {
  can::ManeuverData m;
  m.mode = static_cast<unsigned>(c.mode());
  m.active = c.active();
  m.alert_level = c.alert_level();
  m.speed_mps = c.demanded_speed_mps();
  m.flight_path_rad = c.demanded_flight_path_rad();
  m.track_rad = core::wrap_two_pi(c.demanded_track_rad());
  m.track_id = c.track_id();
  m.predicted_miss_m = std::isfinite(c.predicted_miss_m()) ? c.predicted_miss_m() : std::nan("");
  return m;
}

can::ThreatData from_msg(const msg::Threat& t, unsigned slot) {
  can::ThreatData d;
  d.slot = slot;
  d.alert_level = t.alert_level();
  d.bubble = t.bubble_threat();
  d.track_id = t.track_id();
  d.time_to_violation_s = t.time_to_violation_s();
  d.hmd_m = t.hmd_m();
  d.hsep_m = t.hsep_m();
  d.vsep_m = t.vsep_m();
  d.tcpa_s = t.tcpa_s();
  return d;
}

can::TrackData from_msg(const msg::Track& t, unsigned slot) {
  can::TrackData d;
  d.slot = slot;
  d.status = static_cast<unsigned>(t.status());
  d.sensors = t.sensors() & 3u;
  d.track_id = t.track_id();
  d.range_m = t.range_m();
  d.range_sigma_m = t.range_sigma_m();
  d.azimuth_rad = core::wrap_pi(t.azimuth_rad());
  d.elevation_rad = t.elevation_rad();
  d.range_rate_mps = t.range_rate_mps();
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  return runtime::run_service(argc, argv, "can_bridge", [](runtime::Service& svc) {
    const auto c = svc.config().child("can_bridge");
    c.check_keys({"interface", "reconnect_s", "error_frames", "filters", "ned_origin", "nav_stale_after_s", "log_first_rejects"});
    // Default filter: the FCC's identifiers (0x100-0x1FF); the rest of the bus is dropped by the kernel.
    can::CanLink link(canlink::link_options(c, {{0x100, 0x700}}));
    const auto o = c.child("ned_origin");
    o.check_keys({"lat_deg", "lon_deg", "alt_m"});
    const core::LocalNed frame({core::deg_to_rad(o.get_range("lat_deg", -90, 90)), core::deg_to_rad(o.get_range("lon_deg", -180, 180)),
                                o.get_range("alt_m", -500, 20000)});
    const double stale_s = c.get_range("nav_stale_after_s", 0.02, 10, 0.2);
    const int log_first = static_cast<int>(c.get_range("log_first_rejects", 0, 1e6, 20));

    auto nav_writer = svc.writer<msg::NavStatePubSubType>(svc.topic("state", "dsaa/nav/state"), "sensor_fast");
    std::mutex m;
    std::optional<msg::TrackList> tracks;
    std::optional<msg::ThreatList> threats;
    std::optional<msg::ManeuverCommand> command;
    auto r_tracks = svc.reader<msg::TrackListPubSubType>(svc.topic("tracks", "dsaa/tracks"), "state_reliable",
                                                         [&](const msg::TrackList& t, const runtime::SampleMeta&) {
                                                           std::lock_guard<std::mutex> l(m);
                                                           tracks = t;
                                                         });
    auto r_threats = svc.reader<msg::ThreatListPubSubType>(svc.topic("threats", "dsaa/avoid/threats"), "state_reliable",
                                                           [&](const msg::ThreatList& t, const runtime::SampleMeta&) {
                                                             std::lock_guard<std::mutex> l(m);
                                                             threats = t;
                                                           });
    auto r_command = svc.reader<msg::ManeuverCommandPubSubType>(svc.topic("command", "dsaa/avoid/command"), "latched",
                                                                [&](const msg::ManeuverCommand& t, const runtime::SampleMeta&) {
                                                                  std::lock_guard<std::mutex> l(m);
                                                                  command = t;
                                                                });

    // CAN -> DDS. Latency: kernel receive time of the frame that completed the solution to
    // the return of publish (both CLOCK_REALTIME).
    can::NavAssembler assembler;
    std::vector<double> latency_us, wakeup_us;  // frame in -> publish returned; frame in -> bridge has it
    latency_us.reserve(1 << 16);
    wakeup_us.reserve(1 << 16);
    std::atomic<int64_t> last_nav_mono{0};
    uint64_t published = 0;
    core::MonotonicClock mono;
    std::mutex nav_m;
    canlink::Receiver rx(svc, link, can::Node::kRtt, log_first, [&](const can::Decoded& d, const can::RxFrame& f) {
      const int64_t got = svc.wall_clock().now_ns();
      std::lock_guard<std::mutex> l(nav_m);
      const auto before = assembler.incomplete();
      auto n = assembler.add(d);
      if (assembler.incomplete() != before) svc.counters().add("nav.incomplete");
      if (!n) return;
      auto s = to_msg(*n, frame);
      nav_writer->publish(s);
      const int64_t done = svc.wall_clock().now_ns();
      if (latency_us.size() < latency_us.capacity()) {
        latency_us.push_back(static_cast<double>(done - f.rx_time_ns) / 1e3);
        wakeup_us.push_back(static_cast<double>(got - f.rx_time_ns) / 1e3);
      }
      ++published;
      last_nav_mono = mono.now_ns();
    });
    svc.log().info("CAN {} (filters {}), navigation from CAN to {}, tracks/threats/command to CAN every 100 ms",
                   link.options().interface, link.options().filters.size(), svc.topic("state", "dsaa/nav/state"));
    svc.set_state(runtime::State::Degraded, "waiting for navigation from the FCC");

    // DDS -> CAN at the catalogue's 100 ms period.
    canlink::Sender tx(svc, link);
    can::CounterSource counters;
    const double period_s = can::find_frame(can::id::kDaaStatus)->period_ms / 1000.0;
    svc.run_at(1.0 / period_s, [&] {
      const bool nav_ok = last_nav_mono != 0 && core::ns_to_s(mono.now_ns() - last_nav_mono) < stale_s;
      if (nav_ok && svc.state() != runtime::State::Running) svc.set_state(runtime::State::Running);
      if (!nav_ok && svc.state() == runtime::State::Running)
        svc.set_state(runtime::State::Degraded, "no complete navigation from the FCC for " + std::to_string(stale_s) + " s");
      std::optional<msg::TrackList> tl;
      std::optional<msg::ThreatList> th;
      std::optional<msg::ManeuverCommand> cmd;
      {
        std::lock_guard<std::mutex> l(m);
        tl = tracks;
        th = threats;
        cmd = command;
      }
      can::StatusData st;
      st.track_count = tl ? static_cast<unsigned>(tl->tracks().size()) : 0;
      st.threat_count = th ? static_cast<unsigned>(th->threats().size()) : 0;
      st.max_alert = th ? std::min<unsigned>(th->max_alert_level(), 3) : 0;
      const can::ManeuverData md = cmd ? from_msg(*cmd) : can::ManeuverData{};
      st.avoid_mode = md.mode;
      st.cmd_active = md.active;
      st.nav_ok = nav_ok;
      can::Frame f;
      if (auto e = can::encode_status(st, counters.next(can::id::kDaaStatus), f); e.empty()) tx.send(f);
      else tx.encode_error(e);
      std::array<can::Frame, 2> pair;
      const uint8_t cc = counters.next(can::id::kManeuverCmd);
      counters.next(can::id::kManeuverInfo);
      if (auto e = can::encode_maneuver(md, cc, pair); e.empty()) {
        tx.send(pair[0]);
        tx.send(pair[1]);
      } else {
        tx.encode_error(e);
      }
      if (th) {
        // Most severe first, then the soonest violation.
        std::vector<const msg::Threat*> v;
        for (const auto& t : th->threats()) v.push_back(&t);
        std::stable_sort(v.begin(), v.end(), [](const msg::Threat* a, const msg::Threat* b) { return a->alert_level() > b->alert_level(); });
        for (unsigned i = 0; i < v.size() && i < can::kMaxThreatSlots; ++i) {
          if (auto e = can::encode_threat(from_msg(*v[i], i), counters.next(can::id::kThreat), counters.next(can::id::kThreatGeom), pair);
              e.empty()) {
            tx.send(pair[0]);
            tx.send(pair[1]);
          } else {
            tx.encode_error(e);
          }
        }
      }
      if (tl) {
        // Firm and coasting tracks first, nearest first; deleted tracks are not sent.
        std::vector<const msg::Track*> v;
        for (const auto& t : tl->tracks())
          if (t.status() != msg::TRACK_DELETED) v.push_back(&t);
        std::stable_sort(v.begin(), v.end(), [](const msg::Track* a, const msg::Track* b) {
          const bool fa = a->status() != msg::TRACK_TENTATIVE, fb = b->status() != msg::TRACK_TENTATIVE;
          return fa != fb ? fa : a->range_m() < b->range_m();
        });
        for (unsigned i = 0; i < v.size() && i < can::kMaxTrackSlots; ++i) {
          if (auto e = can::encode_track(from_msg(*v[i], i), counters.next(can::id::kTrack), counters.next(can::id::kTrackAngles), pair);
              e.empty()) {
            tx.send(pair[0]);
            tx.send(pair[1]);
          } else {
            tx.encode_error(e);
          }
        }
      }
    });
    rx.stop();
    std::lock_guard<std::mutex> l(nav_m);
    svc.log().info("summary: nav published {}, incomplete {}; rx {}; tx frames {}; latency CAN in -> DDS out over {}: p50 {:.0f} us, p99 {:.0f} us, max {:.0f} us (kernel to bridge p50 {:.0f} us, p99 {:.0f} us)",
                   published, assembler.incomplete(), rx.summary(), tx.sent(), latency_us.size(),
                   core::percentile(latency_us, 50), core::percentile(latency_us, 99),
                   latency_us.empty() ? 0.0 : *std::max_element(latency_us.begin(), latency_us.end()),
                   core::percentile(wakeup_us, 50), core::percentile(wakeup_us, 99));
  });
}
