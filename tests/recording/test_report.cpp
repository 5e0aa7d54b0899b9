// dsaa-report on a synthetic recording whose answers are known by construction: a head-on
// encounter (own-ship north at 50 m/s, intruder south at 50 m/s, 100 m east, 30 m above,
// CPA 100 m at t = 50 s); radar plots with +-1 deg azimuth and +0.5 deg elevation errors;
// EO answers 70 correct (0.05 deg off), 10 missed, 10 false alarms (2 deg off), 10 out of
// field of view; a fused track 2 m off with covariance 4 m^2 (NEES 1); threats with DCPA 10 m
// long; frame ages 0-90 ms; served camera frames with one repeated render and one skipped id.
// Then a recording without EO, tracks or threats: "no data", not a crash.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "dsaa/core/frames.hpp"
#include "dsaa/recorder/bus_types.hpp"
#include "dsaa/recording/recording.hpp"
#include "dsaa/runtime/process.hpp"
#include "dsaa/testing/harness.hpp"

using namespace dsaa;
using namespace std::chrono_literals;

namespace {
constexpr double kDeg = M_PI / 180.0;
constexpr int64_t kWall0 = 1'700'000'000'000'000'000;  // wall clock of t = 0

core::Vec3 own_pos(double t) { return {50.0 * t, 0, 0}; }
core::Vec3 intr_pos(double t) { return {5000.0 - 50.0 * t, 100.0, -30.0}; }
core::Rae truth_rae(double t) { return core::cartesian_to_rae(intr_pos(t) - own_pos(t)); }  // heading 0, level
int64_t ns(double t) { return static_cast<int64_t>(std::llround(t * 1e9)); }

class Rec {
 public:
  explicit Rec(const std::string& path) : w_(path) {}
  template <typename PST>
  void put(const std::string& topic, const typename PST::type& m, int64_t pub_ns, int64_t rx_ns) {
    PST type;
    w_.add_topic(topic, type.getName(), "x");
    recording::Sample s;
    s.topic = topic;
    const auto h = bus::header_fields(m.header());
    s.seq = h.seq;
    s.sample_time_ns = h.sample_time_ns;
    s.publish_time_ns = pub_ns;
    s.receive_time_ns = rx_ns;
    s.payload = bus::serialize(type, m);
    ASSERT_TRUE(w_.write(std::move(s)));
  }
  void close() { w_.close(); }

 private:
  recording::Writer w_;
};

void set_v(msg::Vector3& v, const core::Vec3& x) {
  v.x(x.x());
  v.y(x.y());
  v.z(x.z());
}

void write_truth(Rec& r, double t_end) {
  for (int i = 0; i <= static_cast<int>(t_end * 50); ++i) {
    const double t = i * 0.02;
    msg::SimTruth m;
    m.header().sample_time_ns(ns(t));
    m.sim_time_s(t);
    set_v(m.ownship().position_ned_m(), own_pos(t));
    set_v(m.ownship().velocity_ned_mps(), {50, 0, 0});
    m.intruders().resize(1);
    m.intruders()[0].id(1);
    set_v(m.intruders()[0].position_ned_m(), intr_pos(t));
    set_v(m.intruders()[0].velocity_ned_mps(), {-50, 0, 0});
    r.put<msg::SimTruthPubSubType>("dsaa/sim/truth", m, kWall0 + ns(t), kWall0 + ns(t) + 100000);
  }
}

YAML::Node run_report(const std::string& db, const std::string& out, const std::string& dir) {
  auto p = runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/dsaa-report", "--recording", db, "--out", out}, dir + "/report.log");
  const auto code = p.wait_for(90s);
  EXPECT_TRUE(code.has_value());
  EXPECT_EQ(code.value_or(-1), 0) << itest::tail(dir + "/report.log");
  return YAML::LoadFile(out + "/summary.json");
}
std::string slurp(const std::string& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
}  // namespace

TEST(Report, SyntheticEncounterGivesTheConstructedFigures) {
  const std::string dir = itest::scratch_dir("report_synthetic");
  const std::string db = dir + "/run.db";
  {
    Rec r(db);
    write_truth(r, 60.0);
    // Radar: one scan per second from t = 1 s, one true plot (+-1 deg az, +0.5 deg el) and one clutter plot.
    for (int k = 1; k <= 40; ++k) {
      const double t = k;
      const auto rae = truth_rae(t);
      msg::RadarScan s;
      s.header().sample_time_ns(ns(t));
      s.header().seq(k);
      s.plots().resize(2);
      s.plots()[0].sample_time_ns(ns(t));
      s.plots()[0].range_m(rae.range_m + 10);
      s.plots()[0].azimuth_rad(rae.azimuth_rad + (k % 2 ? 1.0 : -1.0) * kDeg);
      s.plots()[0].elevation_rad(rae.elevation_rad + 0.5 * kDeg);
      s.plots()[1].sample_time_ns(ns(t));
      s.plots()[1].range_m(9000);
      s.plots()[1].azimuth_rad(-0.5);
      s.plots()[1].elevation_rad(0.0);
      r.put<msg::RadarScanPubSubType>("dsaa/radar/plots", s, kWall0 + ns(t), kWall0 + ns(t) + 200000);
    }
    // EO: 100 requests at 5 Hz from t = 10 s; latency: measurement published 1 ms, received 1.5 ms after the request.
    for (int id = 0; id < 100; ++id) {
      const double t = 10.0 + id * 0.2;
      const auto rae = truth_rae(t);
      msg::EoRequest q;
      q.header().sample_time_ns(ns(t));
      q.request_id(id);
      q.track_id(5);
      q.azimuth_rad(rae.azimuth_rad + 1.0 * kDeg);
      q.elevation_rad(rae.elevation_rad);
      const int64_t pub = kWall0 + ns(t) + 3'000'000;
      r.put<msg::EoRequestPubSubType>("dsaa/eo/requests", q, pub, pub + 300000);
      msg::EoMeasurement m;
      m.header().sample_time_ns(ns(t));
      m.header().publish_time_ns(pub + 1'000'000);
      m.request_id(id);
      m.track_id(5);
      m.request_received_ns(pub + 250000);  // eo_detection's own stamp: 0.25 ms after the publish
      const int c = id % 10;
      if (c != 2) m.frame_time_ns(ns(t) - c * 10'000'000);  // frame age 10 c ms; out of view: no frame
      m.status(c == 0 ? msg::EO_NO_DETECTION : c == 2 ? msg::EO_OUT_OF_FOV : msg::EO_DETECTED);
      m.azimuth_rad(c == 0 || c == 2 ? NAN : rae.azimuth_rad + (c == 1 ? 2.0 : 0.05) * kDeg);
      m.elevation_rad(c == 0 || c == 2 ? NAN : rae.elevation_rad);
      r.put<msg::EoMeasurementPubSubType>("dsaa/eo/measurements", m, pub + 1'000'000, pub + 1'500'000);
    }
    // Served camera frames at 10 Hz, id 20 never served on either camera: pan with frame 7
    // repeating the render of frame 6, ir_left with a fresh render in every frame.
    for (uint32_t id = 1; id <= 600; ++id) {
      if (id == 20) continue;
      msg::CameraFrameTruth f;
      f.header().sample_time_ns(ns(id * 0.1));
      f.camera_id("pan");
      f.frame_id(id);
      f.render_index(id == 7 ? 6 : id);
      r.put<msg::CameraFrameTruthPubSubType>("dsaa/sim/camera/pan/truth", f, kWall0 + ns(id * 0.1), kWall0 + ns(id * 0.1) + 100000);
      f.camera_id("ir_left");
      f.render_index(1000 + id);
      r.put<msg::CameraFrameTruthPubSubType>("dsaa/sim/camera/ir_left/truth", f, kWall0 + ns(id * 0.1), kWall0 + ns(id * 0.1) + 100000);
    }
    // Fused track at 10 Hz from t = 5 s, 2 m north of truth, covariance 4 I; threats with DCPA 10 m long.
    for (int k = 0; k < 350; ++k) {
      const double t = 5.0 + k * 0.1;
      const core::Vec3 rel = intr_pos(t) - own_pos(t);
      const auto rae = truth_rae(t);
      msg::TrackList tl;
      tl.header().sample_time_ns(ns(t));
      tl.tracks().resize(1);
      auto& tr = tl.tracks()[0];
      tr.track_id(5);
      tr.status(msg::TRACK_FIRM);
      tr.state_ned()[0] = rel.x() + 2.0;
      tr.state_ned()[1] = rel.y();
      tr.state_ned()[2] = rel.z();
      tr.state_ned()[3] = -100;
      for (int i = 0; i < 9; ++i) tr.covariance_ned()[i * 10] = 4.0;
      tr.range_m(rae.range_m);
      tr.azimuth_rad(rae.azimuth_rad + 0.1 * kDeg);
      tr.elevation_rad(rae.elevation_rad - 0.1 * kDeg);
      // EO updates every 0.2 s from t = 10 s to 29.8 s (the requests above): EO-aided 10..30.8 s.
      if (t >= 10.0 - 1e-9) tr.last_eo_update_ns(ns(std::min(29.8, 10.0 + 0.2 * std::floor((t - 10.0) / 0.2 + 1e-9))));
      r.put<msg::TrackListPubSubType>("dsaa/tracks", tl, kWall0 + ns(t), kWall0 + ns(t) + 100000);
      msg::ThreatList th;
      th.header().sample_time_ns(ns(t));
      th.max_alert_level(t < 20.0 ? 0 : 2);
      th.threats().resize(1);
      th.threats()[0].track_id(5);
      th.threats()[0].alert_level(th.max_alert_level());
      th.threats()[0].tcpa_s(50.0 - t);
      th.threats()[0].dcpa_m(110.0);
      r.put<msg::ThreatListPubSubType>("dsaa/avoid/threats", th, kWall0 + ns(t), kWall0 + ns(t) + 100000);
    }
    r.close();
  }
  const std::string out = dir + "/report";
  const auto s = run_report(db, out, dir);

  EXPECT_EQ(s["eo"]["requests"].as<int>(), 100);
  EXPECT_EQ(s["eo"]["correct"].as<int>(), 70);
  EXPECT_EQ(s["eo"]["missed"].as<int>(), 10);
  EXPECT_EQ(s["eo"]["false_alarms"].as<int>(), 10);
  EXPECT_EQ(s["eo"]["not_scored"].as<int>(), 10);
  EXPECT_NEAR(s["eo"]["correct_pct"].as<double>(), 700.0 / 9.0, 1e-6);
  // First correct answer: request 3, t = 10.6 s.
  EXPECT_NEAR(s["eo"]["first_detection_range_m"].as<double>(), truth_rae(10.6).range_m, 1e-3);

  const auto ae = s["angle_errors_deg"];
  EXPECT_EQ(ae["radar"]["azimuth"]["n"].as<int>(), 40);
  EXPECT_NEAR(ae["radar"]["azimuth"]["mean"].as<double>(), 0.0, 1e-6);
  EXPECT_NEAR(ae["radar"]["azimuth"]["std"].as<double>(), std::sqrt(40.0 / 39.0), 1e-6);
  EXPECT_NEAR(ae["radar"]["elevation"]["mean"].as<double>(), 0.5, 1e-6);
  EXPECT_NEAR(ae["eo"]["azimuth"]["mean"].as<double>(), 0.05, 1e-6);
  EXPECT_EQ(ae["eo"]["azimuth"]["n"].as<int>(), 70);
  EXPECT_NEAR(ae["fused"]["azimuth"]["mean"].as<double>(), 0.1, 1e-6);
  EXPECT_NEAR(ae["fused"]["elevation"]["mean"].as<double>(), -0.1, 1e-6);
  // 350 fused samples from 5 s to 39.9 s; EO-aided from 10 s to 30.8 s (1 s after the last EO).
  EXPECT_EQ(ae["fused"]["azimuth"]["n"].as<int>(), 350);
  EXPECT_EQ(ae["fused_eo_aided"]["azimuth"]["n"].as<int>(), 209);
  EXPECT_NEAR(ae["fused_eo_aided"]["azimuth"]["mean"].as<double>(), 0.1, 1e-6);

  const auto lat = s["eo_latency"]["request_to_measurement_received"];
  EXPECT_EQ(lat["n"].as<int>(), 100);
  EXPECT_NEAR(lat["p50_ms"].as<double>(), 1.5, 1e-3);
  EXPECT_NEAR(lat["p99_ms"].as<double>(), 1.5, 1e-3);
  EXPECT_NEAR(s["eo_latency"]["request_to_measurement_published"]["max_ms"].as<double>(), 1.0, 1e-3);
  EXPECT_NEAR(s["eo_latency"]["request_hop"]["p50_ms"].as<double>(), 0.3, 1e-3);
  EXPECT_NEAR(s["eo_latency"]["request_hop_at_eo_detection"]["p50_ms"].as<double>(), 0.25, 1e-3);
  EXPECT_EQ(s["eo_latency"]["request_hop_at_eo_detection"]["n"].as<int>(), 100);
  EXPECT_EQ(s["eo_latency"]["ip_rtt_messages_over_5ms"].as<int>(), 0);

  EXPECT_EQ(s["eo_frame_age"]["n"].as<int>(), 90);
  EXPECT_NEAR(s["eo_frame_age"]["p50_ms"].as<double>(), 50.0, 1e-3);
  EXPECT_NEAR(s["eo_frame_age"]["max_ms"].as<double>(), 90.0, 1e-3);
  EXPECT_EQ(s["served_frames"]["pan"]["frames"].as<int>(), 599);
  EXPECT_EQ(s["served_frames"]["pan"]["repeated"].as<int>(), 1);
  EXPECT_EQ(s["served_frames"]["pan"]["skipped"].as<int>(), 1);
  EXPECT_EQ(s["served_frames"]["ir_left"]["frames"].as<int>(), 599);
  EXPECT_EQ(s["served_frames"]["ir_left"]["repeated"].as<int>(), 0);

  EXPECT_EQ(s["rates"]["radar_useful_plots"].as<int>(), 40);
  EXPECT_EQ(s["rates"]["radar_plots"].as<int>(), 80);
  EXPECT_NEAR(s["rates"]["radar_useful_plots_per_s"].as<double>(), 40.0 / 60.0, 1e-6);
  EXPECT_NEAR(s["rates"]["eo_detections_per_s"].as<double>(), 80.0 / 60.0, 1e-6);

  EXPECT_NEAR(s["tracks"]["position_error_m"]["mean"].as<double>(), 2.0, 1e-6);
  EXPECT_NEAR(s["tracks"]["nees"]["mean"].as<double>(), 1.0 + 0.0, 1e-6);  // e = (2,0,0, 0,0,0) over 4 I
  EXPECT_NEAR(s["cpa"]["intruder_1"]["t_s"].as<double>(), 50.0, 1e-6);
  EXPECT_NEAR(s["cpa"]["intruder_1"]["hmd_m"].as<double>(), 100.0, 1e-6);
  EXPECT_NEAR(s["cpa"]["dcpa_error_m"]["mean"].as<double>(), 10.0, 1e-6);
  EXPECT_NEAR(s["cpa"]["tcpa_error_s"]["mean"].as<double>(), 0.0, 1e-6);
  ASSERT_EQ(s["alert_timeline"].size(), 2u);
  EXPECT_NEAR(s["alert_timeline"][1]["t_s"].as<double>(), 20.0, 1e-6);
  EXPECT_EQ(s["alert_timeline"][1]["level"].as<int>(), 2);

  const auto html = slurp(out + "/index.html");
  for (const char* png : {"range.png", "azimuth.png", "elevation.png", "latency_hist.png", "alerts.png"}) {
    EXPECT_NE(html.find(png), std::string::npos) << png;
    std::ifstream f(out + "/" + png, std::ios::binary);
    char sig[8] = {};
    f.read(sig, 8);
    EXPECT_EQ(std::string(sig + 1, 3), "PNG") << png << ": " << itest::tail(out + "/plots.log");
  }
  // Every section has data except service health (no dsaa/health in this recording).
  EXPECT_GT(html.find("no data"), html.find("Service health")) << "a section without data";
}

TEST(Report, MissingTopicsSayNoDataAndCorruptRecordingFails) {
  const std::string dir = itest::scratch_dir("report_missing");
  const std::string db = dir + "/truth_only.db";
  {
    Rec r(db);
    write_truth(r, 10.0);
    r.close();
  }
  const auto s = run_report(db, dir + "/report", dir);
  EXPECT_EQ(s["eo"]["requests"].as<int>(), 0);
  EXPECT_TRUE(s["eo"]["correct_pct"].IsNull());
  EXPECT_EQ(s["angle_errors_deg"]["radar"]["azimuth"]["n"].as<int>(), 0);
  const auto html = slurp(dir + "/report/index.html");
  EXPECT_NE(html.find("EO detection (thesis table 6.2)</h2><p class=nodata>no data"), std::string::npos);
  EXPECT_NE(html.find("Alert timeline</h2><p class=nodata>no data"), std::string::npos);

  const std::string bad = dir + "/bad.db";
  std::ofstream(bad) << "this is not a database at all, just text that goes on for a while ..........";
  auto p = runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/dsaa-report", "--recording", bad, "--out", dir + "/bad"},
                                        dir + "/bad.log");
  const auto code = p.wait_for(30s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 2);
  EXPECT_NE(itest::tail(dir + "/bad.log").find("bad.db"), std::string::npos) << itest::tail(dir + "/bad.log");
}

TEST(Report, AGapInAStreamIsFlagged) {
  // Truth for 30 s; the track list (10 Hz) silent from 10 s to 20 s and again from 25 s to the
  // end: both gaps listed in summary.json and index.html, the truth itself none.
  const std::string dir = itest::scratch_dir("report_gaps");
  const std::string db = dir + "/gaps.db";
  {
    Rec r(db);
    write_truth(r, 30.0);
    for (int i = 0; i <= 300; ++i) {
      const double t = i * 0.1;
      if ((t > 10.0 && t < 20.0) || t > 25.0) continue;
      msg::TrackList tl;
      tl.header().sample_time_ns(ns(t));
      r.put<msg::TrackListPubSubType>("dsaa/tracks", tl, kWall0 + ns(t), kWall0 + ns(t) + 200000);
    }
    r.close();
  }
  const auto s = run_report(db, dir + "/report", dir);
  ASSERT_TRUE(s["gaps"].IsSequence());
  ASSERT_EQ(s["gaps"].size(), 2u) << slurp(dir + "/report/summary.json");
  EXPECT_EQ(s["gaps"][0]["topic"].as<std::string>(), "dsaa/tracks");
  EXPECT_NEAR(s["gaps"][0]["from_s"].as<double>(), 10.0, 0.05);
  EXPECT_NEAR(s["gaps"][0]["to_s"].as<double>(), 20.0, 0.05);
  EXPECT_FALSE(s["gaps"][0]["until_end"].as<bool>());
  EXPECT_TRUE(s["gaps"][1]["until_end"].as<bool>());
  EXPECT_NE(slurp(dir + "/report/index.html").find("2 gap(s)"), std::string::npos);
  EXPECT_NE(itest::tail(dir + "/report.log").find("GAP in dsaa/tracks"), std::string::npos);
}
