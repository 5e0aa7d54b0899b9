// Per-core parity (issue 16): truth -> scene (aircraft type -> render type, pose, sun, ground)
// -> rendered frame, through the scene_projector service (dsaa/sim/truth in, runtime::
// truth_from_msg, render::scene_from_truth, Renderer, the GigE Vision device and
// dsaa/sim/camera/pan/truth out) and through the batch chain's path (render::scene_from_truth
// with the environment of pipeline::load_pipeline_config on a batch.yaml whose scene_projector
// source is the service's file, the same Renderer), fed the same truth samples of a VLA, an
// airliner and a helicopter ahead. For every served frame the service's image truth (per
// intruder: type-dependent silhouette area and box, projection, contrast, visibility; the
// horizon dip) equals the batch render of the truth the frame says it shows, with the frame's
// render index, to the bit; so do the image's pixels as a GigE client receives them.
//
// Each truth sample is held (published again every 50 ms) until a frame showing it is heard,
// so every sample is rendered at least once whatever the machine's load.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>

#include "dsaa/camera/camera_settings.hpp"
#include "dsaa/config/config.hpp"
#include "dsaa/core/clock.hpp"
#include "dsaa/core/frames.hpp"
#include "dsaa/gige/capture_client.hpp"
#include "dsaa/pipeline/pipeline.hpp"
#include "dsaa/render/renderer.hpp"
#include "dsaa/render/truth_scene.hpp"
#include "dsaa/runtime/participant.hpp"
#include "dsaa/runtime/truth_convert.hpp"
#include "dsaa/sim/engine.hpp"
#include "dsaa/sim/truth.hpp"
#include "dsaa/testing/harness.hpp"
#include "dsaa_msgs/Camera.h"
#include "dsaa_msgs/CameraPubSubTypes.h"
#include "dsaa_msgs/Sim.h"
#include "dsaa_msgs/SimPubSubTypes.h"

using namespace dsaa;
using namespace std::chrono_literals;

namespace {

struct Served {
  msg::CameraFrameTruth truth;
  std::vector<uint8_t> pixels;  // as the GigE client received them (empty: the frame did not come)
};

}  // namespace

TEST(SceneProjectorParity, ServedFramesAreTheBatchRendersOfTheSameTruth) {
  const std::string dir = itest::scratch_dir("scene_projector_parity");
  const int domain = itest::unique_domain(64);
  const std::string deploy_cfg = std::string(DSAA_DEPLOY_DIR) + "/config/";
  const std::string cam_cfg = deploy_cfg + "camera_pan.yaml";
  // The panchromatic camera only (the projector serves it on its loopback address).
  const auto sp = itest::patched_config(
      "scene_projector", dir,
      {{"projector.cameras", "[{camera_config: " + cam_cfg + ", serial: DSAA-PAN, packet_loss: 0.0, sensor: {modality: panchromatic}}]"}});
  const pipeline::PipelineConfig cfg = pipeline::load_pipeline_config(itest::batch_config(dir, {{"scene_projector", sp}}));
  const camera::CameraSettings cam = camera::load_camera_settings(config::Config::load_file(cam_cfg).child("camera"));
  render::SensorModel sensor;
  sensor.modality = render::Modality::kPanchromatic;
  render::Renderer batch_renderer(cam.model, sensor);

  // A VLA, an airliner and a helicopter ahead of the own-ship (in the pan camera's view), over
  // ground 150 m up, the sun to the south-west.
  const std::string enc_path = dir + "/three.yaml";
  std::ofstream(enc_path) << "encounter:\n  name: three\n  duration_s: 20\n"
                             "  origin: {lat_deg: 41.03, lon_deg: 13.94, alt_m: 0}\n  ground_alt_m: 150\n"
                             "  sun: {azimuth_deg: 220, elevation_deg: 35}\n"
                             "  ownship:\n    name: FLARE\n    type: vla\n"
                             "    initial: {north_m: 0, east_m: 0, alt_m: 1000, speed_mps: 40, heading_deg: 90, climb_rate_mps: 0}\n"
                             "  intruders:\n"
                             "    - {name: VLA, type: vla, initial: {north_m: 15, east_m: 400, alt_m: 1015, speed_mps: 41, heading_deg: 90}}\n"
                             "    - {name: AIRLINER, type: airliner, initial: {north_m: -300, east_m: 4000, alt_m: 1150, speed_mps: 110, heading_deg: 270}}\n"
                             "    - {name: HELI, type: helicopter, initial: {north_m: 120, east_m: 900, alt_m: 980, speed_mps: 35, heading_deg: 80}}\n";
  const sim::Encounter enc = sim::load_encounter(enc_path);
  sim::ScenarioEngine engine(enc);
  const core::LocalNed frame(enc.origin);

  runtime::Participant probe("probe", domain, std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml", "dsaa_participant", {},
                             runtime::security_from_env("harness"));
  std::mutex m;
  std::map<uint32_t, Served> served;  // by frame id
  auto tr = probe.reader<msg::CameraFrameTruthPubSubType>("dsaa/sim/camera/" + cam.id + "/truth", "event_reliable",
                                                          [&](const msg::CameraFrameTruth& t, const runtime::SampleMeta&) {
                                                            std::lock_guard<std::mutex> l(m);
                                                            served[t.frame_id()].truth = t;
                                                          });
  auto truth_w = probe.writer<msg::SimTruthPubSubType>("dsaa/sim/truth", "truth");
  auto svc = itest::start_service("scene_projector", sp, domain, dir);

  // The frames as the camera service would take them off the wire.
  core::SystemClock wall;
  gige::CaptureClient client(cam.capture, wall);
  client.start([&](const gige::Frame& f) {
    std::lock_guard<std::mutex> l(m);
    auto& s = served[static_cast<uint32_t>(f.frame_id)];
    s.pixels.assign(f.data, f.data + f.size);
  });

  // 20 truth samples, 1 s apart; each held until a frame shows it.
  std::map<double, sim::TruthSample> sent;  // by scenario time
  for (int k = 0; k < 20; ++k) {
    SCOPED_TRACE("truth " + std::to_string(k));
    sim::TruthSample t = sim::truth_sample(enc, engine.step(1.0), frame);
    msg::SimTruth msg_t = runtime::truth_to_msg(t);
    sent[t.sim_time_s] = t;
    auto shown = [&] {
      std::lock_guard<std::mutex> l(m);
      for (const auto& [id, s] : served)
        if (s.truth.sim_time_s() == t.sim_time_s) return true;
      return false;
    };
    ASSERT_TRUE(itest::wait_until([&] {
      if (shown() || !svc.running()) return true;
      truth_w->publish(msg_t);
      std::this_thread::sleep_for(50ms);
      return shown();
    }, k == 0 ? 90s : 30s)) << "no frame showed the truth at " << t.sim_time_s << " s\n" << itest::tail(dir + "/scene_projector.log");
    ASSERT_TRUE(svc.running()) << itest::tail(dir + "/scene_projector.log");
  }
  client.stop();

  std::map<uint32_t, Served> got;
  {
    std::lock_guard<std::mutex> l(m);
    got = served;
  }
  std::size_t frames = 0, images = 0, visible = 0;
  std::map<int, int> visible_by_type;
  for (const auto& [id, s] : got) {
    const msg::CameraFrameTruth& t = s.truth;
    if (t.camera_id().to_string().empty() || std::isnan(t.sim_time_s())) continue;  // no truth message, or the default scene
    const auto it = sent.find(t.sim_time_s());
    ASSERT_NE(it, sent.end()) << "a frame shows truth at " << t.sim_time_s() << " s, which was never sent";
    SCOPED_TRACE("frame " + std::to_string(id) + " at " + std::to_string(t.sim_time_s()) + " s");
    EXPECT_EQ(t.device_timestamp_ns(), it->second.t_ns);  // device_clock scenario: the stamp of the truth shown
    const render::RenderResult r = batch_renderer.render(render::scene_from_truth(it->second, cfg.environment), t.render_index());
    EXPECT_EQ(t.horizon_dip_rad(), r.horizon_dip_rad);
    ASSERT_EQ(t.intruders().size(), r.truth.size());
    for (std::size_t i = 0; i < r.truth.size(); ++i) {
      const msg::IntruderImageTruth& a = t.intruders()[i];
      const render::IntruderTruth& b = r.truth[i];
      EXPECT_EQ(a.id(), static_cast<uint32_t>(b.id));
      EXPECT_EQ(a.in_fov(), b.in_fov);
      EXPECT_EQ(a.visible(), b.visible);
      EXPECT_EQ(a.range_m(), b.range_m);
      EXPECT_EQ(a.azimuth_brf_rad(), b.azimuth_brf_rad);
      EXPECT_EQ(a.elevation_brf_rad(), b.elevation_brf_rad);
      if (b.in_fov) {
        EXPECT_EQ(a.projected_u_px(), b.projected_px.x());
        EXPECT_EQ(a.projected_v_px(), b.projected_px.y());
      }
      if (b.visible) {
        EXPECT_EQ(a.centroid_u_px(), b.centroid_px.x());
        EXPECT_EQ(a.centroid_v_px(), b.centroid_px.y());
        ++visible;
        ++visible_by_type[static_cast<int>(b.type)];
      }
      EXPECT_EQ(a.bbox_x_px(), b.bbox.x);
      EXPECT_EQ(a.bbox_y_px(), b.bbox.y);
      EXPECT_EQ(a.bbox_width_px(), b.bbox.width);
      EXPECT_EQ(a.bbox_height_px(), b.bbox.height);
      EXPECT_EQ(a.area_px(), b.area_px);
      EXPECT_EQ(a.contrast_transmittance(), b.contrast_transmittance);
    }
    ++frames;
    if (!s.pixels.empty()) {
      const std::size_t bytes = r.image.total() * r.image.elemSize();
      ASSERT_EQ(s.pixels.size(), bytes);
      ASSERT_TRUE(r.image.isContinuous());
      EXPECT_EQ(std::memcmp(s.pixels.data(), r.image.data, bytes), 0) << "the served pixels differ from the batch render";
      ++images;
    }
  }
  std::printf("scene_projector parity: %zu frames' image truth equal (%zu visible intruder images, %zu aircraft types), "
              "%zu frames' pixels equal\n", frames, visible, visible_by_type.size(), images);
  EXPECT_GE(frames, 20u);
  EXPECT_GE(images, 10u) << "the GigE client should have received most frames";
  EXPECT_EQ(visible_by_type.size(), 3u) << "the VLA, the airliner and the helicopter should each be seen";
  EXPECT_TRUE(svc.running()) << itest::tail(dir + "/scene_projector.log");
}
