// One EO chain, two runners (issue 13 section 4): the eo_detection service answers from its frame
// store of whole frames, dsaa-batch from regions rendered on demand. Fed the same scenes, the
// same attitudes and the same requests, both give the same answer to the bit: status, camera,
// frame time, region, angles and covariance.
#include <gtest/gtest.h>

#include <cmath>

#include "dsaa/core/frames.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/eo/processor.hpp"
#include "dsaa/pipeline/pipeline.hpp"
#include "dsaa/pipeline/render_frame_source.hpp"
#include "dsaa/render/renderer.hpp"

using namespace dsaa;

namespace {
const std::string kConfig = std::string(DSAA_DEPLOY_DIR) + "/config/batch.yaml";
constexpr int64_t kFrameNs = 100'000'000;  // 10 Hz

render::Scene scene_at(int64_t t_ns) {
  const double t = core::ns_to_s(t_ns);
  render::Scene s;
  s.environment.seed = 5;
  s.environment.sun.azimuth_ned_rad = core::deg_to_rad(180);  // behind: nothing saturates
  s.pose.position_ned_m = core::Vec3(42.0 * t, 0, -1000);
  s.pose.heading_rad = core::deg_to_rad(1.5 * t);           // a slow turn
  s.pose.pitch_rad = core::deg_to_rad(0.5 + 0.2 * std::sin(t));
  s.pose.roll_rad = core::deg_to_rad(2.0);
  s.pose.height_agl_m = 1000;
  render::Intruder far;  // a VLA head-on at about 2.1 km, 60 m above: a constant bearing
  far.id = 1;
  far.position_ned_m = core::Vec3(2300 - 40.0 * t, 0, -1060);
  far.velocity_ned_mps = core::Vec3(-40, 0, 0);
  render::Intruder near;  // and one at 700 m, 50 m above, drifting across slowly
  near.id = 2;
  near.position_ned_m = core::Vec3(700 + 42.0 * t, -150 + 3.0 * t, -1050);
  near.velocity_ned_mps = core::Vec3(42, 3, 0);
  s.intruders = {far, near};
  return s;
}
}  // namespace

TEST(EoParity, FrameStoreAndRenderedRegionsGiveTheSameAnswer) {
  const pipeline::PipelineConfig cfg = pipeline::load_pipeline_config(kConfig);
  const eo::EoConfig& eo_cfg = cfg.eo;
  std::vector<std::unique_ptr<render::Renderer>> renderers;
  std::vector<pipeline::RenderFrameSource::Camera> cams;
  for (std::size_t i = 0; i < eo_cfg.cameras.size(); ++i) {
    renderers.push_back(std::make_unique<render::Renderer>(eo_cfg.cameras[i].model, cfg.sensors[i]));
    cams.push_back({renderers.back().get(), eo_cfg.cameras[i].thermal() ? eo_cfg.cameras[i].detector.saturation_level_16bit
                                                                          : eo_cfg.cameras[i].detector.saturation_level_8bit});
  }
  pipeline::RenderFrameSource rendered(cams, 10.0, 3.0);
  eo::StoreFrameSource store(eo_cfg.cameras.size(), eo_cfg.frame_history);
  eo::Processor batch(eo_cfg), service(eo_cfg);

  // 2 s of frames of the panchromatic camera (the only one these cues fall in) and attitudes.
  const int64_t t_end = 20 * kFrameNs;
  for (int64_t t = 0; t <= t_end; t += 20'000'000) {
    const render::Scene s = scene_at(t);
    batch.add_attitude(t, s.pose.heading_rad, s.pose.pitch_rad, s.pose.roll_rad);
    service.add_attitude(t, s.pose.heading_rad, s.pose.pitch_rad, s.pose.roll_rad);
    if (t % kFrameNs != 0) continue;
    rendered.add_scene(t, s);
    const auto full = renderers[0]->render(s, static_cast<uint64_t>(t / kFrameNs));
    vision::Frame f;
    f.sample_time_ns = t;
    f.image = full.image;
    f.saturated_fraction = vision::saturated_fraction(full.image, eo_cfg.cameras[0].detector.saturation_level_8bit);
    store.push(0, f);
  }

  // Cues on both intruders (radar-only and EO-aided sigmas, the truth offset by 1.5 sigma), one
  // on empty sky, one out of view.
  const render::Scene s = scene_at(t_end);
  const core::Mat3 r_nb = core::m321(s.pose.heading_rad, s.pose.pitch_rad, s.pose.roll_rad);
  std::vector<eo::Request> qs;
  for (const auto& in : s.intruders)
    for (double sigma_deg : {1.5, 0.05}) {
      const core::Rae rae = core::cartesian_to_rae(r_nb * (in.position_ned_m - s.pose.position_ned_m));
      eo::Request q;
      q.request_id = qs.size() + 1;
      q.track_id = static_cast<uint32_t>(in.id);
      q.t_ns = t_end;
      q.range_m = rae.range_m;
      q.azimuth_rad = rae.azimuth_rad + core::deg_to_rad(1.5 * sigma_deg);
      q.elevation_rad = rae.elevation_rad - core::deg_to_rad(1.5 * sigma_deg);
      q.range_sigma_m = 30;
      q.azimuth_sigma_rad = q.elevation_sigma_rad = core::deg_to_rad(sigma_deg);
      q.ownship_alt_m = 1000;
      q.ownship_pitch_rad = s.pose.pitch_rad;
      q.ownship_roll_rad = s.pose.roll_rad;
      qs.push_back(q);
    }
  eo::Request empty = qs.front();
  empty.request_id = 90;
  empty.azimuth_rad = core::deg_to_rad(-15);
  empty.elevation_rad = core::deg_to_rad(8);
  qs.push_back(empty);
  eo::Request away = qs.front();
  away.request_id = 91;
  away.azimuth_rad = core::deg_to_rad(120);
  qs.push_back(away);

  int detected = 0;
  for (const auto& q : qs) {
    SCOPED_TRACE("request " + std::to_string(q.request_id));
    const eo::Answer a = batch.answer(q, rendered);
    const eo::Answer b = service.answer(q, store);
    EXPECT_EQ(a.status, b.status) << a.reason << " | " << b.reason;
    EXPECT_EQ(a.reason, b.reason);
    EXPECT_EQ(a.camera_id, b.camera_id);
    EXPECT_EQ(a.frame_time_ns, b.frame_time_ns);
    EXPECT_EQ(a.small_target, b.small_target);
    EXPECT_EQ(a.detection.window.x, b.detection.window.x);
    EXPECT_EQ(a.detection.window.width, b.detection.window.width);
    EXPECT_EQ(a.detection.frames_used, b.detection.frames_used);
    if (a.status == eo::Status::Detected && b.status == eo::Status::Detected) {
      ++detected;
      EXPECT_DOUBLE_EQ(a.azimuth_rad, b.azimuth_rad);
      EXPECT_DOUBLE_EQ(a.elevation_rad, b.elevation_rad);
      EXPECT_DOUBLE_EQ(a.covariance_rad2(0, 0), b.covariance_rad2(0, 0));
    }
  }
  EXPECT_GE(detected, 3) << "the test should compare detections, not only refusals";
  EXPECT_EQ(batch.answer(qs.back(), rendered).status, eo::Status::OutOfFov);
}
