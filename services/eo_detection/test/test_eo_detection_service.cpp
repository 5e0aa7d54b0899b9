// Multi-process test of the eo_detection service: this process publishes a synthetic frame (a
// small aircraft-like blob drawn with OpenCV at a known pixel), the camera's info and a set of
// requests, and checks that every request gets exactly one answer with the right status and, for
// the detection, the right BRF angles.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "dsaa/core/units.hpp"
#include "dsaa/runtime/process.hpp"
#include "dsaa/runtime/service.hpp"
#include "dsaa/vision/camera_model.hpp"
#include "dsaa/vision/horizon.hpp"
#include "dsaa/core/frames.hpp"
#include "dsaa_msgs/Camera.h"
#include "dsaa_msgs/CameraPubSubTypes.h"
#include "dsaa_msgs/Eo.h"
#include "dsaa_msgs/Health.h"
#include "dsaa_msgs/HealthPubSubTypes.h"
#include "dsaa_msgs/EoPubSubTypes.h"
#include "dsaa_msgs/Navigation.h"
#include "dsaa_msgs/NavigationPubSubTypes.h"

using namespace dsaa;
using namespace std::chrono_literals;

namespace {

int test_domain() { return 150 + static_cast<int>(getpid() % 80); }

std::string write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

/// The dds section; `identity` for the test's own peer (it stands in for fusion and the cameras).
std::string dds_block(const std::string& identity = "") {
  return "dds: {domain_id: " + std::to_string(test_domain()) + ", qos_file: " + DSAA_DEPLOY_DIR + "/qos/dsaa_qos.xml" +
         (identity.empty() ? "" : ", identity: " + identity) + "}\n";
}

constexpr int64_t kFrameTime = 1700000000000000000LL;

// The model the service learns from the camera info: thesis table 3.4 but a principal point
// different from the service's YAML, so the test sees that the info wins.
vision::CameraModel info_model() {
  return vision::CameraModel(1280, 960, {1434.115, 1436.389, 650.0, 470.0, 0.0}, {-0.240, 0.201, 0.001, 0.002, 0.0},
                             core::Mat3::Identity());
}

}  // namespace

TEST(EoDetectionService, OneAnswerPerRequestWithCorrectAngles) {
  const std::string cfg = write("eo_detection_test.yaml",
      "service: {name: eo_detection_test}\n" + dds_block() +
      "eo_detection: {max_frame_age_s: 0.25, frame_history: 4, publish_windows: true, dark_window_mean: 25,"
      " target_altitude_m: 1000}\n"
      "cameras:\n"
      "  - id: pan\n    modality: panchromatic\n"
      "    model: {width_px: 1280, height_px: 960, fx_px: 1434.115, fy_px: 1436.389, cx_px: 643.563,"
      " cy_px: 473.611, k1: -0.240, k2: 0.201, p1: 0.001, p2: 0.002}\n"
      "  - id: ir_left\n    modality: thermal_ir\n"
      "    model: {width_px: 320, height_px: 240, fx_px: 752.741, fy_px: 757.557, cx_px: 159.5, cy_px: 119.5,"
      " alignment: {yaw_deg: -30}}\n"
      "detector: {technique: edge_labeling}\n");
  const std::string log = ::testing::TempDir() + "/eo_detection_test.log";
  auto child = runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/eo_detection", "--config", cfg}, log);

  runtime::Options o;
  o.config_path = write("eo_test_peer.yaml", "service: {name: eo_test_peer}\n" + dds_block("harness"));
  runtime::Service peer("eo_test_peer", o);
  std::mutex m;
  std::map<uint64_t, std::vector<msg::EoMeasurement>> answers;
  std::map<uint64_t, msg::EoWindow> windows;
  auto meas = peer.reader<msg::EoMeasurementPubSubType>("dsaa/eo/measurements", "event_reliable",
                                                        [&](const msg::EoMeasurement& x, const runtime::SampleMeta&) {
                                                          std::lock_guard<std::mutex> l(m);
                                                          answers[x.request_id()].push_back(x);
                                                        });
  auto wins = peer.reader<msg::EoWindowPubSubType>("dsaa/eo/windows", "image",
                                                   [&](const msg::EoWindow& x, const runtime::SampleMeta&) {
                                                     std::lock_guard<std::mutex> l(m);
                                                     windows[x.request_id()] = x;
                                                   });
  auto images = peer.writer<msg::ImageVisiblePubSubType>("dsaa/camera/pan/image", "image");
  auto info = peer.writer<msg::CameraInfoPubSubType>("dsaa/camera/pan/info", "latched");
  auto requests = peer.writer<msg::EoRequestPubSubType>("dsaa/eo/requests", "event_reliable");
  for (int i = 0; i < 1000 && (requests->matched_readers() == 0 || images->matched_readers() == 0 ||
                               info->matched_readers() == 0 || meas->matched_writers() == 0);
       ++i) {
    ASSERT_TRUE(child.running()) << "eo_detection exited; see " << log;
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_GT(requests->matched_readers(), 0) << "eo_detection never subscribed; see " << log;
  ASSERT_GT(meas->matched_writers(), 0);

  const vision::CameraModel cam = info_model();
  msg::CameraInfo ci;
  ci.header().sample_time_ns(kFrameTime);
  ci.camera_id("pan");
  ci.width(1280);
  ci.height(960);
  ci.fx(cam.intrinsics().fx);
  ci.fy(cam.intrinsics().fy);
  ci.cx(cam.intrinsics().cx);
  ci.cy(cam.intrinsics().cy);
  ci.k1(-0.240);
  ci.k2(0.201);
  ci.p1(0.001);
  ci.p2(0.002);
  ci.alignment_brf_to_crf({1, 0, 0, 0, 1, 0, 0, 0, 1});
  info->publish(ci);
  std::this_thread::sleep_for(300ms);  // reliable + transient local: the info arrives before frames

  // The frame: sky at 170 with an aircraft-like blob (fuselage 17 x 3, wings 5 x 13) at (900, 300).
  cv::Mat img(960, 1280, CV_8UC1, cv::Scalar(170));
  cv::rectangle(img, {892, 299}, {908, 301}, cv::Scalar(60), cv::FILLED);
  cv::rectangle(img, {898, 294}, {902, 306}, cv::Scalar(60), cv::FILLED);
  // A fragment of a horizon: a 41 x 2 px dark bar at (300, 600), long along the image rows.
  cv::rectangle(img, {280, 600}, {320, 601}, cv::Scalar(110), cv::FILLED);
  auto frame = std::make_unique<msg::ImageVisible>();
  frame->header().sample_time_ns(kFrameTime);
  std::strncpy(frame->camera_id().data(), "pan", 16);
  frame->width(1280);
  frame->height(960);
  frame->step(1280);
  frame->pixel_format(msg::PIXEL_MONO8);
  frame->exposure_s(0.001);
  std::memcpy(frame->data().data(), img.data, img.total());
  std::strncpy(frame->header().source().data(), "eo_test_peer", 32);
  // Best effort: copies (plain type: raw write, as the camera does) until the service's heartbeat
  // counts one received. Secured (DDS Security), the first samples after matching can be lost
  // while the writer's key reaches the reader.
  std::atomic<uint64_t> frames_in{0};
  auto hr = peer.reader<msg::HealthPubSubType>("dsaa/health", "health", [&](const msg::Health& h, const runtime::SampleMeta&) {
    if (h.service().to_string() != "eo_detection_test") return;
    for (const auto& c : h.counters())
      if (c.name().to_string() == "in.camera.pan.image") frames_in = c.value();
  });
  for (int i = 0; i < 200 && frames_in == 0; ++i) {  // at most 10 s
    frame->header().seq(i + 1);
    ASSERT_EQ(images->raw()->write(frame.get()), true);
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_GT(frames_in.load(), 0u) << "no frame reached eo_detection; see " << log;
  std::this_thread::sleep_for(200ms);

  // Own-ship geometry (alt, pitch, roll): NaN skips the horizon filter.
  struct Geo {
    double alt_m = core::kNaN, pitch_rad = core::kNaN, roll_rad = core::kNaN;
  };
  auto request = [&](uint64_t id, double az, double el, double range, int64_t t, const std::string& hint = "",
                     Geo geo = {}) {
    msg::EoRequest q;
    q.header().sample_time_ns(t);
    q.request_id(id);
    q.track_id(static_cast<uint32_t>(id + 100));
    q.range_m(range);
    q.azimuth_rad(az);
    q.elevation_rad(el);
    q.range_sigma_m(20);
    q.azimuth_sigma_rad(0.01);
    q.elevation_sigma_rad(0.01);
    q.camera_hint(hint);
    q.ownship_alt_m(geo.alt_m);
    q.ownship_pitch_rad(geo.pitch_rad);
    q.ownship_roll_rad(geo.roll_rad);
    requests->publish(q);
  };
  const core::Rae cue = core::cartesian_to_rae(cam.pixel_to_brf_ray({915, 290}));
  const core::Rae truth = core::cartesian_to_rae(cam.pixel_to_brf_ray({900, 300}));
  const core::Rae empty = core::cartesian_to_rae(cam.pixel_to_brf_ray({300, 700}));
  request(1, cue.azimuth_rad, cue.elevation_rad, 800, kFrameTime + 40000000);  // 40 ms after the frame
  request(2, cue.azimuth_rad, cue.elevation_rad, core::kNaN, kFrameTime);
  request(3, core::deg_to_rad(90), 0, 800, kFrameTime);
  request(4, cue.azimuth_rad, cue.elevation_rad, 800, kFrameTime + 5000000000LL);
  request(5, cue.azimuth_rad, cue.elevation_rad, 800, kFrameTime, "nope");
  request(6, empty.azimuth_rad, empty.elevation_rad, 2000, kFrameTime);
  request(7, cue.azimuth_rad, core::deg_to_rad(95), 800, kFrameTime);
  // The pitch (1000 m above the ground, wings level) that puts the true horizon through a pixel.
  auto pitch_through = [&](const Eigen::Vector2d& uv) { return vision::pitch_through(cam, 0, 1000, uv); };
  // The same cue with the true horizon through the aircraft: a compact segment on the horizon is
  // an aircraft, detected (the horizon test looks at the shape, issue 13). And pitched 5 deg away.
  request(8, cue.azimuth_rad, cue.elevation_rad, 800, kFrameTime, "", {1000, pitch_through({900, 300}), 0});
  request(9, cue.azimuth_rad, cue.elevation_rad, 800, kFrameTime, "", {1000, pitch_through({900, 300}) + core::deg_to_rad(5), 0});
  // The bar with the true horizon along it: a horizon fragment, horizon clutter.
  const core::Rae bar = core::cartesian_to_rae(cam.pixel_to_brf_ray({300, 600}));
  request(11, bar.azimuth_rad, bar.elevation_rad, 800, kFrameTime, "", {1000, pitch_through({300, 600.5}), 0});

  for (int i = 0; i < 1000; ++i) {
    {
      std::lock_guard<std::mutex> l(m);
      if (answers.size() == 10) break;
    }
    std::this_thread::sleep_for(10ms);
  }
  std::this_thread::sleep_for(300ms);  // would catch a duplicate answer
  std::lock_guard<std::mutex> l(m);
  ASSERT_EQ(answers.size(), 10u) << "see " << log;
  for (const auto& [id, v] : answers) EXPECT_EQ(v.size(), 1u) << "request " << id << " answered " << v.size() << " times";

  const msg::EoMeasurement& d = answers[1].front();
  ASSERT_EQ(d.status(), msg::EO_DETECTED) << d.reason().to_string();
  EXPECT_EQ(d.camera_id().to_string(), "pan");
  EXPECT_EQ(d.track_id(), 101u);
  EXPECT_EQ(d.frame_time_ns(), kFrameTime);
  EXPECT_NEAR(d.azimuth_rad(), truth.azimuth_rad, 0.5 / 1434.0);
  EXPECT_NEAR(d.elevation_rad(), truth.elevation_rad, 0.5 / 1436.0);
  EXPECT_NEAR(d.centroid_u_px(), 900, 0.5);
  EXPECT_NEAR(d.centroid_v_px(), 300, 0.5);
  EXPECT_GT(d.covariance_rad2()[0], 0);
  EXPECT_EQ(d.window_width(), 150);
  EXPECT_EQ(d.technique(), msg::EO_TECH_EDGE_LABELING);
  EXPECT_GT(d.request_received_ns(), 0);
  EXPECT_GT(d.processing_time_ns(), 0);

  EXPECT_EQ(answers[2].front().status(), msg::EO_BAD_REQUEST);
  EXPECT_NE(answers[2].front().reason().to_string().find("range_m"), std::string::npos);
  EXPECT_EQ(answers[3].front().status(), msg::EO_OUT_OF_FOV);
  EXPECT_EQ(answers[4].front().status(), msg::EO_NO_FRESH_FRAME);
  EXPECT_EQ(answers[5].front().status(), msg::EO_BAD_REQUEST);
  EXPECT_NE(answers[5].front().reason().to_string().find("nope"), std::string::npos);
  EXPECT_EQ(answers[6].front().status(), msg::EO_NO_DETECTION) << answers[6].front().reason().to_string();
  EXPECT_EQ(answers[7].front().status(), msg::EO_BAD_REQUEST);
  EXPECT_TRUE(std::isnan(answers[2].front().azimuth_rad()));
  EXPECT_EQ(answers[8].front().status(), msg::EO_DETECTED) << answers[8].front().reason().to_string();
  EXPECT_NEAR(answers[8].front().centroid_v_px(), 300, 0.5);
  EXPECT_EQ(answers[9].front().status(), msg::EO_DETECTED) << answers[9].front().reason().to_string();
  EXPECT_EQ(answers[11].front().status(), msg::EO_HORIZON_CLUTTER) << answers[11].front().reason().to_string();
  EXPECT_NE(answers[11].front().reason().to_string().find("horizon fragment"), std::string::npos);
  EXPECT_TRUE(std::isnan(answers[11].front().azimuth_rad()));
  EXPECT_NEAR(answers[11].front().centroid_v_px(), 600.5, 1.0);

  // Motion compensation: the own-ship yaws right at 20 deg/s; a request 200 ms after the frame
  // carries the cue where the target lies at the request time, 4 deg (~100 px) left of where
  // the frame shows it: a window placed on that cue (150 px wide) would miss the blob. With
  // the navigation attitude the service rotates the cue into the frame's BRF and finds it.
  auto nav = peer.writer<msg::NavStatePubSubType>("dsaa/nav/state", "sensor_fast");
  for (int i = 0; i < 500 && nav->matched_readers() == 0; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_GT(nav->matched_readers(), 0) << "eo_detection does not read the navigation; see " << log;
  auto heading_at = [](int64_t t) { return core::deg_to_rad(10.0 + 20.0 * (t - kFrameTime) * 1e-9); };
  const int64_t t10 = kFrameTime + 200000000;
  const core::Rae moved = core::cartesian_to_rae(
      core::rebase_brf(cam.pixel_to_brf_ray({900, 300}), core::m321(heading_at(kFrameTime), 0, 0), core::m321(heading_at(t10), 0, 0)));
  const auto uncompensated_uv = cam.project_brf(core::los_unit(moved.azimuth_rad, moved.elevation_rad));
  ASSERT_TRUE(uncompensated_uv.has_value());
  EXPECT_GT(900 - uncompensated_uv->x(), 90);  // outside a 150 px window centred there
  m.unlock();
  // Navigation is best effort (sensor_fast): on a loaded machine a burst may lose samples, and
  // without the attitudes at both times the cue cannot be rotated. Publish the attitude series,
  // then ask; ask again (a new request id, the series published again) up to 5 times.
  uint64_t asked = 0;
  for (int attempt = 0; attempt < 5; ++attempt) {
    for (int64_t t = kFrameTime - 100000000; t <= kFrameTime + 300000000; t += 10000000) {
      msg::NavState n;
      n.header().sample_time_ns(t);
      n.valid(true);
      n.heading_rad(heading_at(t));
      n.pitch_rad(0);
      n.roll_rad(0);
      nav->publish(n);
      std::this_thread::sleep_for(1ms);  // publishing pace, not a wait for a condition
    }
    asked = attempt == 0 ? 10 : 100 + static_cast<uint64_t>(attempt);
    request(asked, moved.azimuth_rad, moved.elevation_rad, 800, t10);
    bool detected = false;
    for (int i = 0; i < 300; ++i) {
      {
        std::lock_guard<std::mutex> l2(m);
        if (answers.count(asked)) {
          detected = answers[asked].front().status() == msg::EO_DETECTED;
          break;
        }
      }
      std::this_thread::sleep_for(10ms);
    }
    if (detected) break;
  }
  m.lock();
  ASSERT_TRUE(answers.count(asked)) << "see " << log;
  const msg::EoMeasurement& mc = answers[asked].front();
  ASSERT_EQ(mc.status(), msg::EO_DETECTED) << mc.reason().to_string();
  EXPECT_EQ(mc.frame_time_ns(), kFrameTime);
  EXPECT_NEAR(mc.centroid_u_px(), 900, 0.5);
  EXPECT_NEAR(mc.azimuth_rad(), truth.azimuth_rad, 0.5 / 1434.0);  // in the frame's BRF, stamped at the frame

  // The window crop of the detection (best effort, so only checked when it arrived).
  if (windows.count(1)) {
    EXPECT_EQ(windows[1].width(), 150);
    EXPECT_EQ(windows[1].pixels().size(), 150u * 100u);
    EXPECT_NEAR(windows[1].centroid_u_px() + windows[1].window_x(), 900, 0.5);
  }
  EXPECT_EQ(child.stop(), 0) << "eo_detection did not stop cleanly; see " << log;
}
