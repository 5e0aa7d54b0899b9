// Test driver for the gcs_gateway integration tests (not part of the product): publishes a
// realistic stream of the topics the gateway listens to — own-ship navigation, a head-on and a
// crossing intruder as firm tracks plus a tentative one, the threats with CPA figures computed
// from the relative states, the escape command, service health, EO answers with search-window
// crops, camera info and the scenario status — and records every dsaa/gcs/commands sample as a
// JSON line, so a test can check what a GCS command turned into on DDS.
//
//   gcs_test_driver --domain N --qos deploy/qos/dsaa_qos.xml --commands-out FILE [--duration S]
//                   [--start-s S]   (join the 70 s encounter cycle S seconds in)
#include <csignal>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <random>
#include <string>
#include <thread>

#include "dsaa/core/clock.hpp"
#include "dsaa/core/frames.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/runtime/msg_convert.hpp"
#include "dsaa/runtime/participant.hpp"
#include "dsaa_msgs/AvoidPubSubTypes.h"
#include "dsaa_msgs/CameraPubSubTypes.h"
#include "dsaa_msgs/EoPubSubTypes.h"
#include "dsaa_msgs/GcsPubSubTypes.h"
#include "dsaa_msgs/HealthPubSubTypes.h"
#include "dsaa_msgs/NavigationPubSubTypes.h"
#include "dsaa_msgs/SimPubSubTypes.h"
#include "dsaa_msgs/TracksPubSubTypes.h"

using namespace dsaa;

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

struct Intruder {
  uint32_t id;
  core::Vec3 p0;  // [m] NED relative to own-ship at t = 0
  core::Vec3 v;   // [m/s] absolute NED velocity
  msg::TrackStatus status;
};

const char* gcs_name(msg::GcsCommandType c) {
  switch (c) {
    case msg::GCS_START_TEST: return "START_TEST";
    case msg::GCS_TERMINATE_TEST: return "TERMINATE_TEST";
    case msg::GCS_PAUSE_TEST: return "PAUSE_TEST";
    case msg::GCS_SET_AVOID_MODE: return "SET_AVOID_MODE";
  }
  return "?";
}
}  // namespace

int main(int argc, char** argv) {
  int domain = 0;
  std::string qos, out_path;
  double duration_s = 600, start_s = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--domain") domain = std::stoi(v);
    else if (a == "--qos") qos = v;
    else if (a == "--commands-out") out_path = v;
    else if (a == "--duration") duration_s = std::stod(v);
    else if (a == "--start-s") start_s = std::stod(v);
    else {
      std::cerr << "gcs_test_driver: error: unknown option " << a << "\n";
      return 2;
    }
  }
  if (qos.empty() || out_path.empty()) {
    std::cerr << "gcs_test_driver: error: --qos and --commands-out are required\n";
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    runtime::Participant p("gcs_test_driver", domain, qos, "", {}, runtime::security_from_env("harness"));
    auto nav_w = p.writer<msg::NavStatePubSubType>("dsaa/nav/state", "sensor_fast");
    auto trk_w = p.writer<msg::TrackListPubSubType>("dsaa/tracks", "state_reliable");
    auto thr_w = p.writer<msg::ThreatListPubSubType>("dsaa/avoid/threats", "state_reliable");
    auto cmd_w = p.writer<msg::ManeuverCommandPubSubType>("dsaa/avoid/command", "latched");
    auto hlt_w = p.writer<msg::HealthPubSubType>("dsaa/health", "health");
    auto eo_w = p.writer<msg::EoMeasurementPubSubType>("dsaa/eo/measurements", "event_reliable");
    auto win_w = p.writer<msg::EoWindowPubSubType>("dsaa/eo/windows", "image");
    auto sim_w = p.writer<msg::SimStatusPubSubType>("dsaa/sim/status", "latched");
    std::vector<std::shared_ptr<runtime::Writer<msg::CameraInfo>>> cam_w;

    std::mutex out_m;
    std::ofstream out(out_path, std::ios::app);
    auto cmd_r = p.reader<msg::GcsCommandPubSubType>(
        "dsaa/gcs/commands", "event_reliable", [&](const msg::GcsCommand& c, const runtime::SampleMeta&) {
          std::lock_guard<std::mutex> l(out_m);
          out << "{\"command\":\"" << gcs_name(c.command()) << "\",\"command_id\":" << c.command_id()
              << ",\"int_param\":" << c.int_param() << ",\"origin\":\"" << std::string(c.origin()) << "\"}\n";
          out.flush();
        });

    // Cameras (thesis: pan and colour look ahead, the two IR cameras left and right of the nose).
    struct Cam { const char* id; double yaw_deg, hfov_deg, vfov_deg; };
    for (const Cam& c : {Cam{"pan", 0, 30, 22.5}, Cam{"color", 0, 40, 30}, Cam{"ir_left", -25, 24, 18},
                         Cam{"ir_right", 25, 24, 18}}) {
      auto w = p.writer<msg::CameraInfoPubSubType>(std::string("dsaa/camera/") + c.id + "/info", "latched");
      msg::CameraInfo info;
      info.camera_id(c.id);
      info.width(640);
      info.height(480);
      info.frame_rate_hz(10);
      info.fov_horizontal_rad(core::deg_to_rad(c.hfov_deg));
      info.fov_vertical_rad(core::deg_to_rad(c.vfov_deg));
      info.fx(320 / std::tan(core::deg_to_rad(c.hfov_deg) / 2));
      info.fy(info.fx());
      info.cx(320);
      info.cy(240);
      const core::Mat3 r = core::camera_alignment(core::deg_to_rad(c.yaw_deg), 0, 0);
      std::array<double, 9> a{};
      for (int i = 0; i < 9; ++i) a[i] = r(i / 3, i % 3);
      info.alignment_brf_to_crf(a);
      w->publish(info);
      cam_w.push_back(w);
    }

    const core::Geodetic origin{core::deg_to_rad(41.40), core::deg_to_rad(2.15), 1200.0};
    const core::LocalNed ned(origin);
    const core::Vec3 own_v(50.0, 0.0, 0.0);  // north at 50 m/s
    // Head-on intruder 6 km ahead, 30 m above, southbound: closure 95 m/s, CPA 60 s in, 150 m abeam.
    // Crossing intruder from the east. A tentative track far to the west.
    std::vector<Intruder> intruders{
        {3, core::Vec3(6000.0, 150.0, -30.0), core::Vec3(-45.0, 0.0, 0.0), msg::TRACK_FIRM},
        {7, core::Vec3(3500.0, 3000.0, 20.0), core::Vec3(0.0, -45.0, 0.0), msg::TRACK_FIRM},
        {11, core::Vec3(1500.0, -7000.0, -200.0), core::Vec3(10.0, 20.0, 0.0), msg::TRACK_TENTATIVE}};
    const double cycle_s = 70.0;  // the encounter repeats so a test can join at any time

    std::mt19937 rng(42);
    std::normal_distribution<double> n01(0.0, 1.0);
    core::SystemClock wall;
    const int64_t t0 = wall.now_ns();
    const double dt = 0.1;
    uint64_t req = 0;
    const int steps = static_cast<int>(duration_s / dt);
    for (int k = 0; k < steps && !g_stop; ++k) {
      const double t = std::fmod(start_s + k * dt, cycle_s);
      const int64_t now = wall.now_ns();
      const core::Vec3 own_p = own_v * t;
      const core::Geodetic own_g = ned.to_geodetic(own_p);
      const double heading = 0.0, pitch = 0.02, roll = 0.0;

      msg::NavState nav;
      nav.header().sample_time_ns(now);
      nav.nav_source(msg::NAV_SOURCE_SIMULATOR);
      nav.valid(true);
      nav.lat_rad(own_g.lat_rad);
      nav.lon_rad(own_g.lon_rad);
      nav.alt_m(own_g.alt_m);
      nav.position_ned_m(runtime::to_msg(own_p));
      nav.velocity_ned_mps(runtime::to_msg(own_v));
      nav.heading_rad(heading);
      nav.pitch_rad(pitch);
      nav.roll_rad(roll);
      nav.magnetic_declination_rad(0.0);
      nav.body_rates_radps(runtime::to_msg(0, 0, 0));
      nav.accel_body_mps2(runtime::to_msg(0, 0, -9.81));
      nav.position_sigma_ned_m(runtime::to_msg(2, 2, 4));
      nav.velocity_sigma_ned_mps(runtime::to_msg(0.1, 0.1, 0.2));
      nav.attitude_sigma_rad(runtime::to_msg(0.005, 0.002, 0.002));
      nav_w->publish(nav);

      msg::TrackList tl;
      tl.header().sample_time_ns(now);
      tl.ownship_lat_rad(own_g.lat_rad);
      tl.ownship_lon_rad(own_g.lon_rad);
      tl.ownship_alt_m(own_g.alt_m);
      tl.radar_bias_azimuth_rad(core::deg_to_rad(0.3));
      tl.radar_bias_elevation_rad(core::deg_to_rad(-0.1));
      msg::ThreatList threats;
      threats.header().sample_time_ns(now);
      uint8_t max_alert = 0;
      const core::Mat3 nb = core::m321(heading, pitch, roll);
      msg::ManeuverCommand mc;
      mc.header().sample_time_ns(now);
      mc.mode(msg::AVOID_AUTO);
      for (const auto& in : intruders) {
        const core::Vec3 rel_v = in.v - own_v;
        const core::Vec3 rel_p = in.p0 + rel_v * t;
        msg::Track tr;
        tr.track_id(in.id);
        tr.status(in.status);
        tr.sensors(in.status == msg::TRACK_FIRM ? (msg::SENSOR_RADAR | msg::SENSOR_EO) : msg::SENSOR_RADAR);
        std::array<double, 9> s{rel_p.x(), rel_p.y(), rel_p.z(), rel_v.x(), rel_v.y(), rel_v.z(), 0, 0, 0};
        tr.state_ned(s);
        std::array<double, 81> cov{};
        for (int i = 0; i < 9; ++i) cov[i * 10] = i < 3 ? 900.0 : i < 6 ? 25.0 : 1.0;
        tr.covariance_ned(cov);
        const core::Rae rae = core::cartesian_to_rae(nb * rel_p);
        tr.range_m(rae.range_m);
        tr.azimuth_rad(rae.azimuth_rad);
        tr.elevation_rad(rae.elevation_rad);
        tr.range_rate_mps(rel_p.dot(rel_v) / rel_p.norm());
        tr.range_sigma_m(30);
        tr.azimuth_sigma_rad(core::deg_to_rad(in.status == msg::TRACK_FIRM ? 0.1 : 1.5));
        tr.elevation_sigma_rad(core::deg_to_rad(in.status == msg::TRACK_FIRM ? 0.1 : 1.5));
        tr.last_radar_update_ns(now - 200000000);
        tr.last_eo_update_ns(in.status == msg::TRACK_FIRM ? now - 300000000 : 0);
        tr.radar_updates(static_cast<uint32_t>(10 + t));
        tr.eo_updates(in.status == msg::TRACK_FIRM ? static_cast<uint32_t>(t / 0.5) : 0);
        tr.created_ns(t0);
        tl.tracks().push_back(tr);
        if (in.status != msg::TRACK_FIRM) continue;

        // Horizontal CPA of the straight-line relative motion.
        const double vx = rel_v.x(), vy = rel_v.y(), px = rel_p.x(), py = rel_p.y();
        const double vv = vx * vx + vy * vy;
        const double tcpa = vv > 0 ? std::max(0.0, -(px * vx + py * vy) / vv) : 0.0;
        const double dcpa = std::hypot(px + vx * tcpa, py + vy * tcpa);
        const double vcpa = -(rel_p.z() + rel_v.z() * tcpa);
        const double hsep = std::hypot(px, py);
        const double closure = hsep > 0 ? -(px * vx + py * vy) / hsep : 0.0;
        uint8_t level = 0;
        if (closure > 0 && dcpa < 1200) level = tcpa < 25 ? 3 : tcpa < 40 ? 2 : tcpa < 55 ? 1 : 0;
        max_alert = std::max(max_alert, level);
        msg::Threat th;
        th.track_id(in.id);
        th.alert_level(level);
        th.alerter("DO_365_Phase_I_non_coop");
        th.bubble_threat(dcpa < 152.4);
        th.time_to_violation_s(level > 0 ? std::max(0.0, tcpa - 10.0) : core::kNaN);
        th.hsep_m(hsep);
        th.vsep_m(-rel_p.z());
        th.hclosure_mps(closure);
        th.vclosure_mps(0.0);
        th.hmd_m(dcpa);
        th.vmd_m(std::abs(vcpa));
        th.tcpa_s(tcpa);
        th.dcpa_m(dcpa);
        th.vcpa_m(vcpa);
        th.taumod_s(closure > 0 ? (hsep * hsep - 1219.0 * 1219.0) / std::max(1e-3, hsep * closure) : core::kNaN);
        th.dcpa_sigma_m(40.0);
        threats.threats().push_back(th);
        if (level >= 3 && !mc.active()) {
          mc.active(true);
          mc.track_id(in.id);
          mc.alert_level(level);
          mc.demanded_speed_mps(50.0);
          mc.demanded_flight_path_rad(core::deg_to_rad(-5.0));  // intruder above: descend
          mc.demanded_track_rad(0.0);
          mc.predicted_miss_m(420.0);
          mc.reason("warning alert: descend 5 deg, predicted miss 420 m");
        }
        // EO answer every 0.5 s, with a 48x32 crop of a dark target on a sky gradient.
        if (k % 5 == 0) {
          msg::EoMeasurement m;
          m.header().sample_time_ns(now);
          m.request_id(++req);
          m.track_id(in.id);
          const bool in_fov = std::abs(rae.azimuth_rad) < core::deg_to_rad(37);
          const std::string cam = std::abs(rae.azimuth_rad) < core::deg_to_rad(15) ? "pan"
                                  : rae.azimuth_rad > 0                              ? "ir_right"
                                                                                     : "ir_left";
          m.camera_id(in_fov ? cam : "");
          m.status(in_fov ? msg::EO_DETECTED : msg::EO_OUT_OF_FOV);
          m.technique(msg::EO_TECH_EDGE_LABELING);
          m.azimuth_rad(in_fov ? rae.azimuth_rad + core::deg_to_rad(0.02) * n01(rng) : core::kNaN);
          m.elevation_rad(in_fov ? rae.elevation_rad + core::deg_to_rad(0.02) * n01(rng) : core::kNaN);
          m.covariance_rad2({1.2e-7, 0, 0, 1.2e-7});
          m.window_x(300);
          m.window_y(220);
          m.window_width(48);
          m.window_height(32);
          m.centroid_u_px(324.0);
          m.centroid_v_px(236.0);
          m.blob_pixels(14);
          m.blob_extent_px(6);
          m.blob_count(1);
          m.threshold(40);
          m.frame_time_ns(now - 30000000);
          m.request_received_ns(now - 20000000);
          m.processing_time_ns(1200000);
          m.reason(in_fov ? "" : "no camera field of view holds the cue");
          eo_w->publish(m);
          if (in_fov) {
            msg::EoWindow w;
            w.header().sample_time_ns(now);
            w.request_id(req);
            w.track_id(in.id);
            w.camera_id(cam);
            w.status(msg::EO_DETECTED);
            w.window_x(300);
            w.window_y(220);
            w.width(48);
            w.height(32);
            w.centroid_u_px(24.0);
            w.centroid_v_px(16.0);
            std::vector<uint8_t> px(48 * 32);
            const double size = 1.5 + 6000.0 / std::max(300.0, rae.range_m);  // grows as it closes
            for (int y = 0; y < 32; ++y) {
              for (int x = 0; x < 48; ++x) {
                const double sky = 170.0 + 40.0 * y / 32.0;
                const double r2 = ((x - 24.0) * (x - 24.0) + (y - 16.0) * (y - 16.0) * 4.0) / (size * size);
                px[y * 48 + x] = static_cast<uint8_t>(std::clamp(sky - 130.0 * std::exp(-r2) + 3.0 * n01(rng), 0.0, 255.0));
              }
            }
            w.pixels(px);
            win_w->publish(w);
          }
        }
      }
      threats.max_alert_level(max_alert);
      trk_w->publish(tl);
      thr_w->publish(threats);
      if (k % 5 == 0) cmd_w->publish(mc);

      if (k % 10 == 0) {  // 1 Hz health and scenario status
        struct Svc { const char* name; msg::ServiceState st; const char* text; double cpu; };
        const bool radar_degraded = t > 20 && t < 30;
        for (const Svc& s : {Svc{"navigation", msg::SERVICE_RUNNING, "", 3.0},
                             Svc{"radar", radar_degraded ? msg::SERVICE_DEGRADED : msg::SERVICE_RUNNING,
                                 radar_degraded ? "radar link down, reconnecting" : "", 8.5},
                             Svc{"fusion", msg::SERVICE_RUNNING, "", 12.0},
                             Svc{"eo_detection", msg::SERVICE_RUNNING, "", 35.0},
                             Svc{"camera.pan", msg::SERVICE_RUNNING, "", 9.0},
                             Svc{"avoidance", msg::SERVICE_RUNNING, "", 6.0}}) {
          msg::Health h;
          h.header().sample_time_ns(now);
          h.header().source(s.name);
          h.service(s.name);
          h.state(s.st);
          h.message(s.text);
          h.cpu_percent(s.cpu);
          h.rss_bytes(60ull << 20);
          h.uptime_s(static_cast<double>(now - t0) * 1e-9);
          h.pid(0);
          msg::Counter c;
          c.name("out.main");
          c.value(static_cast<uint64_t>(k));
          c.rate_hz(10.0);
          h.counters().push_back(c);
          hlt_w->publish(h);
        }
        msg::SimStatus ss;
        ss.header().sample_time_ns(now);
        ss.state(msg::SIM_STATE_RUNNING);
        ss.scenario("gcs_head_on");
        ss.sim_time_s(t);
        ss.duration_s(cycle_s);
        ss.rate(1.0);
        ss.avoid_mode(msg::AVOID_AUTO);
        sim_w->publish(ss);
      }
      std::this_thread::sleep_until(std::chrono::system_clock::time_point(std::chrono::nanoseconds(t0)) +
                                    std::chrono::nanoseconds(static_cast<int64_t>((k + 1) * dt * 1e9)));
    }
  } catch (const std::exception& e) {
    std::cerr << "gcs_test_driver: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
