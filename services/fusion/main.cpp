// fusion — the multi-sensor tracker of the RTT computer (thesis 2.2.1, 3.3): radar plots,
// EO answers and navigation in; tracks at 10 Hz and EO requests for firm tracks out.
// The algorithm is dsaa_tracking; this file only converts messages. README.md in this folder.
#include <cmath>
#include <mutex>

#include "dsaa/core/request_watch.hpp"
#include "dsaa/core/frames.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/runtime/sensor_convert.hpp"
#include "dsaa/runtime/service.hpp"
#include "dsaa/tracking/tracker.hpp"
#include "dsaa_msgs/Eo.h"
#include "dsaa_msgs/EoPubSubTypes.h"
#include "dsaa_msgs/Navigation.h"
#include "dsaa_msgs/NavigationPubSubTypes.h"
#include "dsaa_msgs/Radar.h"
#include "dsaa_msgs/RadarPubSubTypes.h"
#include "dsaa_msgs/Tracks.h"
#include "dsaa_msgs/TracksPubSubTypes.h"

using namespace dsaa;

namespace {

tracking::Vec3 v3(const msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }

/// NavState -> NavSample (tracking::make_nav_sample). The own-ship velocity (and position) let
/// the tracker judge a new track's intruder velocity (the confirmation velocity gate); NaN when
/// the navigation has none.
bool to_nav_sample(const msg::NavState& n, tracking::NavSample& s) {
  if (!n.valid()) return false;
  s = tracking::make_nav_sample(n.header().sample_time_ns(),
                                {n.heading_rad(), n.pitch_rad(), n.roll_rad(), v3(n.attitude_sigma_rad())},
                                v3(n.accel_body_mps2()), v3(n.position_ned_m()), v3(n.velocity_ned_mps()));
  return true;
}

tracking::RadarScanInput to_scan(const msg::RadarScan& m) {
  tracking::RadarScanInput s;
  s.scan_id = m.scan_id();
  s.t_ns = m.header().sample_time_ns();
  s.plots.reserve(m.plots().size());
  for (const auto& p : m.plots()) {
    tracking::RadarPlotInput q;
    q.plot_id = p.plot_id();
    q.t_ns = p.sample_time_ns();
    q.range_m = p.range_m();
    q.azimuth_rad = p.azimuth_rad();
    q.elevation_rad = p.elevation_rad();
    q.range_sigma_m = p.range_sigma_m();
    q.azimuth_sigma_rad = p.azimuth_sigma_rad();
    q.elevation_sigma_rad = p.elevation_sigma_rad();
    q.range_rate_mps = p.range_rate_mps();  // NaN (the IDL's invalid value): not measured
    q.range_rate_sigma_mps = p.range_rate_sigma_mps();
    s.plots.push_back(q);
  }
  return s;
}



const char* eo_status_name(msg::EoStatus s) {
  switch (s) {
    case msg::EO_DETECTED: return "detected";
    case msg::EO_NO_DETECTION: return "no_detection";
    case msg::EO_OUT_OF_FOV: return "out_of_fov";
    case msg::EO_SUN_GLARE: return "sun_glare";
    case msg::EO_HORIZON_CLUTTER: return "horizon_clutter";
    case msg::EO_NO_FRESH_FRAME: return "no_fresh_frame";
    case msg::EO_BAD_REQUEST: return "bad_request";
  }
  return "unknown";
}

}  // namespace

int main(int argc, char** argv) {
  return runtime::run_service(argc, argv, "fusion", [](runtime::Service& svc) {
    const auto cfg = svc.config().child("fusion");
    cfg.check_keys({"report_rate_hz", "camera_hint", "max_nav_age_s", "eo_answer_timeout_s", "radar_timeout_s"});
    const double report_rate_hz = cfg.get_range("report_rate_hz", 1, 50, 10);
    const std::string camera_hint = cfg.get<std::string>("camera_hint", "");
    if (camera_hint.size() > 16) cfg.fail("camera_hint", "longer than 16 characters");
    const double max_nav_age_s = cfg.get_range("max_nav_age_s", 0.05, 10, 0.5);
    // Lost inputs are flagged (DEGRADED with the reason), never fatal: EO requests waiting this
    // long with no answer of any kind (eo_detection dead), no radar scan for this long.
    const double eo_answer_timeout_s = cfg.get_range("eo_answer_timeout_s", 0.1, 60, 2.0);
    const double radar_timeout_s = cfg.get_range("radar_timeout_s", 0.5, 60, 3.0);
    core::RequestWatch eo_watch(core::s_to_ns(eo_answer_timeout_s));
    int64_t last_scan_mono_ns = 0;
    std::string time_jump_reason;   // the last time base step (Tracker::add_nav), flagged 2 s
    int64_t time_jump_mono_ns = 0;
    tracking::TrackerConfig tcfg;
    if (auto t = svc.config().optional_child("tracker")) tcfg = tracking::load_tracker_config(*t);
    // Track ids unique across a restart: the first is the wall clock in ms (mod 2^32), so a
    // restarted fusion starts above every id its predecessor gave (it made far fewer than one
    // track per ms), and avoidance never ties a new track to a dead one's memory.
    tcfg.first_track_id = std::max<uint32_t>(1, static_cast<uint32_t>(svc.wall_clock().now_ns() / 1000000));

    std::mutex m;  // the tracker is fed from several DDS listener threads
    tracking::Tracker tracker(tcfg);
    msg::NavState last_nav;
    bool have_nav = false;
    core::MonotonicClock mono;
    int64_t last_nav_mono_ns = 0;

    auto tracks_writer = svc.writer<msg::TrackListPubSubType>(svc.topic("tracks", "dsaa/tracks"), "state_reliable");
    auto requests_writer = svc.writer<msg::EoRequestPubSubType>(svc.topic("eo_requests", "dsaa/eo/requests"), "event_reliable");

    auto nav_reader = svc.reader<msg::NavStatePubSubType>(
        svc.topic("nav_state", "dsaa/nav/state"), "sensor_fast", [&](const msg::NavState& n, const runtime::SampleMeta&) {
          tracking::NavSample s;
          if (!to_nav_sample(n, s)) {
            svc.counters().add("nav.invalid");
            return;
          }
          std::lock_guard<std::mutex> l(m);
          if (have_nav && s.t_ns == last_nav.header().sample_time_ns()) return;  // a repeated sample
          const tracking::Status st = tracker.add_nav(s);
          if (!st) {
            svc.counters().add("rejected.nav");
            svc.log().debug("nav sample rejected: {}", st.reason);
            return;
          }
          if (!st.reason.empty()) {  // the time base stepped: tracking starts again
            svc.counters().add("nav.time_jumps");
            svc.log().warn("{}", st.reason);
            time_jump_reason = st.reason;
            time_jump_mono_ns = mono.now_ns();
          }
          last_nav = n;
          have_nav = true;
          last_nav_mono_ns = mono.now_ns();
        });

    auto radar_reader = svc.reader<msg::RadarScanPubSubType>(
        svc.topic("radar_plots", "dsaa/radar/plots"), "scan", [&](const msg::RadarScan& scan, const runtime::SampleMeta&) {
          const tracking::RadarScanInput in = to_scan(scan);
          std::lock_guard<std::mutex> l(m);
          last_scan_mono_ns = mono.now_ns();
          const tracking::ScanResult r = tracker.process_scan(in);
          if (!r.status) {
            svc.counters().add("rejected.scan");
            svc.log().warn("radar scan {} rejected: {}", scan.scan_id(), r.status.reason);
            return;
          }
          svc.counters().add("plots.rejected", r.plots_rejected);
          svc.counters().add("plots.associated", r.associated);
          if (r.confirmed) svc.log().info("scan {}: {} track(s) confirmed", scan.scan_id(), r.confirmed);
        });

    auto eo_reader = svc.reader<msg::EoMeasurementPubSubType>(
        svc.topic("eo_measurements", "dsaa/eo/measurements"), "event_reliable",
        [&](const msg::EoMeasurement& e, const runtime::SampleMeta&) {
          {
            std::lock_guard<std::mutex> l(m);
            eo_watch.answered(e.request_id(), mono.now_ns());
          }
          if (e.status() != msg::EO_DETECTED) {
            svc.counters().add(std::string("eo.") + eo_status_name(e.status()));
            return;
          }
          tracking::EoAnswerInput a;
          a.request_id = e.request_id();
          a.track_id = e.track_id();
          a.t_ns = e.frame_time_ns() != 0 ? e.frame_time_ns() : e.header().sample_time_ns();
          a.azimuth_rad = e.azimuth_rad();
          a.elevation_rad = e.elevation_rad();
          const auto& c = e.covariance_rad2();
          a.covariance_rad2 << c[0], c[1], c[2], c[3];
          std::lock_guard<std::mutex> l(m);
          const tracking::Status st = tracker.process_eo(a);
          if (st) {
            svc.counters().add("eo.accepted");  // fused now, or held for corroboration (eo.held)
          } else {
            svc.counters().add("eo.rejected");
            svc.log().debug("eo answer {} rejected: {}", e.request_id(), st.reason);
          }
        });

    svc.set_state(runtime::State::Degraded, "waiting for navigation");
    svc.log().info("tracks at {} Hz, EO requests at {} Hz per firm track, motion model {}", report_rate_hz,
                   tcfg.eo_request_rate_hz, tcfg.motion_model);
    svc.run_at(report_rate_hz, [&] {
      std::lock_guard<std::mutex> l(m);
      if (!have_nav) return;
      const int64_t now_mono = mono.now_ns();
      const bool nav_fresh = core::ns_to_s(now_mono - last_nav_mono_ns) <= max_nav_age_s;
      if (const std::size_t n = eo_watch.expire(now_mono)) svc.counters().add("eo.unanswered", n);
      // What is missing, in one message; RUNNING when nothing is.
      std::string missing;
      auto add = [&](const std::string& why) { missing += (missing.empty() ? "" : "; ") + why; };
      // A producer whose process is gone is known within its liveliness lease (0.75 s,
      // deploy/qos), before any timeout here expires.
      if (time_jump_mono_ns != 0 && core::ns_to_s(now_mono - time_jump_mono_ns) < 2.0) add(time_jump_reason);
      if (nav_reader->writers_lost())
        add("navigation lost (no live writer)");
      else if (!nav_fresh)
        add("navigation older than " + fmt::format("{:g}", max_nav_age_s) + " s");
      if (radar_reader->writers_lost())
        add("radar lost (no live writer)");
      else if (last_scan_mono_ns == 0 || core::ns_to_s(now_mono - last_scan_mono_ns) > radar_timeout_s)
        add("no radar scan for " + fmt::format("{:g}", radar_timeout_s) + " s");
      if (eo_reader->writers_lost())
        add("EO lost (no live writer of answers)");
      else if (eo_watch.silent(now_mono))
        add("EO not answering: requests waiting " + fmt::format("{:g}", eo_answer_timeout_s) + " s with no answer");
      if (missing.empty() && svc.state() != runtime::State::Running) svc.set_state(runtime::State::Running);
      if (!missing.empty() && (svc.state() != runtime::State::Degraded || svc.state_message() != missing)) {
        if (svc.state() == runtime::State::Running) svc.log().warn("degraded: {}", missing);
        svc.set_state(runtime::State::Degraded, missing);
      }
      // The newest navigation sample time is "now" for the data: scenario time in
      // simulation, UNIX time in flight. Tracks and cues are predicted to it.
      const int64_t t = last_nav.header().sample_time_ns();
      msg::TrackList list;
      list.header().sample_time_ns(t);
      list.ownship_lat_rad(last_nav.lat_rad());
      list.ownship_lon_rad(last_nav.lon_rad());
      list.ownship_alt_m(last_nav.alt_m());
      const tracking::BiasEstimate b = tracker.radar_bias();
      list.radar_bias_azimuth_rad(b.valid ? b.azimuth_rad : core::kNaN);
      list.radar_bias_elevation_rad(b.valid ? b.elevation_rad : core::kNaN);
      for (const auto& r : tracker.report(t)) {
        if (list.tracks().size() >= 128) {
          svc.counters().add("tracks.truncated");
          break;
        }
        list.tracks().push_back(runtime::track_to_msg(r));
      }
      tracks_writer->publish(list);
      svc.counters().set("tracks", tracker.track_count());
      svc.counters().set("tracks.firm", tracker.firm_count());
      for (const tracking::EoCue& c : tracker.eo_cues(t)) {
        msg::EoRequest q;
        q.header().sample_time_ns(c.t_ns);
        q.request_id(c.request_id);
        q.track_id(c.track_id);
        q.range_m(c.range_m);
        q.azimuth_rad(c.azimuth_rad);
        q.elevation_rad(c.elevation_rad);
        q.range_sigma_m(std::min(c.range_sigma_m, 5000.0));
        q.azimuth_sigma_rad(std::min(c.azimuth_sigma_rad, 0.5));
        q.elevation_sigma_rad(std::min(c.elevation_sigma_rad, 0.5));
        q.camera_hint(camera_hint);
        q.ownship_alt_m(last_nav.alt_m());  // the cue time is the newest navigation sample's
        q.ownship_pitch_rad(last_nav.pitch_rad());
        q.ownship_roll_rad(last_nav.roll_rad());
        requests_writer->publish(q);
        eo_watch.requested(c.request_id, now_mono);
      }
      const auto& k = tracker.counters();
      svc.counters().set("tracks.initiated", k.tracks_initiated);
      svc.counters().set("tracks.confirmed", k.tracks_confirmed);
      svc.counters().set("tracks.deleted", k.tracks_deleted);
      svc.counters().set("eo.outside_gate", k.eo_outside_gate);
      svc.counters().set("eo.fused", k.eo_fused);
      svc.counters().set("eo.held", k.eo_held);
      svc.counters().set("eo.corroborated", k.eo_corroborated);
      svc.counters().set("eo.uncorroborated", k.eo_uncorroborated);
      svc.counters().set("eo.lock_dropped", k.eo_lock_dropped);
      svc.counters().set("tracks.confirm_deferred", k.confirm_deferred);
      svc.counters().set("tracks.confirm_implausible", k.confirm_implausible);
      svc.counters().set("tracks.plots_released", k.plots_released);
      for (const auto& [reason, n] : k.rejected) svc.counters().set("rejected." + reason, n);
    });
    (void)nav_reader;
    (void)radar_reader;
    (void)eo_reader;
  });
}
