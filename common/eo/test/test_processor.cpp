// eo::Processor, the EO answer both runners share: request checks, camera choice and the IR
// hand-over, the search region from the cue's uncertainty and the Mahalanobis choice, the
// multi-frame integration with motion compensation and the line-of-sight rate, the horizon test
// by shape, and the statuses of every way an answer can fail.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "dsaa/core/frames.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/eo/processor.hpp"
#include "dsaa/vision/horizon.hpp"

using namespace dsaa;

namespace {

constexpr int64_t kT0 = 1'000'000'000'000LL;
constexpr int64_t kFrameNs = 100'000'000;
const double kDeg = core::deg_to_rad(1.0);

vision::CameraModel pan() { return vision::CameraModel::from_fov(1280, 960, 50 * kDeg, 37.5 * kDeg); }

eo::EoConfig eo_config() {
  eo::EoConfig c;
  c.max_frame_age_ns = 250'000'000;
  c.frame_history = 20;
  c.dark_window_mean = 25;
  c.horizon.band_px = 0;
  eo::CameraConfig cam;
  cam.id = "pan";
  cam.model = pan();
  cam.detector.region.mode = vision::RegionMode::Covariance;
  cam.detector.small_target.max_span_px = 20;
  cam.detector.small_target.max_frames = 16;
  cam.detector.small_target.integration_window_s = 1.6;
  cam.detector.small_target.detect_z = 6;
  c.cameras.push_back(cam);
  return c;
}

// A sky at `sky` DN with noise and Gaussian spots {pixel, flux}.
cv::Mat sky(int seed, double sky_dn, double noise_dn, const std::vector<std::pair<cv::Point2d, double>>& spots) {
  cv::Mat1f f(960, 1280, static_cast<float>(sky_dn));
  cv::Mat1f n(f.size());
  cv::RNG(seed).fill(n, cv::RNG::NORMAL, 0, noise_dn);
  f += n;
  for (const auto& [at, flux] : spots)
    for (int r = std::max(0, int(at.y) - 5); r <= std::min(959, int(at.y) + 5); ++r)
      for (int c = std::max(0, int(at.x) - 5); c <= std::min(1279, int(at.x) + 5); ++c) {
        const double d2 = (c - at.x) * (c - at.x) + (r - at.y) * (r - at.y);
        f(r, c) += static_cast<float>(flux * std::exp(-d2 / (2 * 0.81)) / (2 * M_PI * 0.81));
      }
  cv::Mat out;
  f.convertTo(out, CV_8U);
  return out;
}

eo::Request request_at(const vision::CameraModel& cam, const Eigen::Vector2d& uv, double sigma_deg, int64_t t = kT0,
                       double range = 2500) {
  const core::Rae rae = core::cartesian_to_rae(cam.pixel_to_brf_ray(uv));
  eo::Request q;
  q.request_id = 1;
  q.track_id = 7;
  q.t_ns = t;
  q.range_m = range;
  q.azimuth_rad = rae.azimuth_rad;
  q.elevation_rad = rae.elevation_rad;
  q.range_sigma_m = 20;
  q.azimuth_sigma_rad = q.elevation_sigma_rad = sigma_deg * kDeg;
  return q;
}

void push(eo::StoreFrameSource& src, std::size_t cam, const cv::Mat& img, int64_t t) {
  vision::Frame f;
  f.image = img;
  f.sample_time_ns = t;
  src.push(cam, f);
}

}  // namespace

TEST(EoProcessor, RequestsAreCheckedAndCamerasNamed) {
  eo::Processor p(eo_config());
  eo::StoreFrameSource src(1, 4);
  auto q = request_at(pan(), {640, 480}, 1);
  q.range_m = NAN;
  auto a = p.answer(q, src);
  EXPECT_EQ(a.status, eo::Status::BadRequest);
  EXPECT_NE(a.reason.find("range_m"), std::string::npos);
  q = request_at(pan(), {640, 480}, 1);
  q.camera_hint = "nope";
  a = p.answer(q, src);
  EXPECT_EQ(a.status, eo::Status::BadRequest);
  EXPECT_NE(a.reason.find("nope"), std::string::npos);
  q.camera_hint = "";
  q.azimuth_rad = 90 * kDeg;
  EXPECT_EQ(p.answer(q, src).status, eo::Status::OutOfFov);
  // In view but no frame: the camera is named with the last reason its frames were refused.
  src.set_error(0, "image 640x480 but camera is 1280x960");
  a = p.answer(request_at(pan(), {640, 480}, 1), src);
  EXPECT_EQ(a.status, eo::Status::NoFreshFrame);
  EXPECT_NE(a.reason.find("pan (image 640x480"), std::string::npos) << a.reason;
  // A frame too old for the request.
  push(src, 0, sky(1, 150, 1, {}), kT0 - 900'000'000);
  EXPECT_EQ(p.answer(request_at(pan(), {640, 480}, 1), src).status, eo::Status::NoFreshFrame);
}

TEST(EoProcessor, TheRegionFollowsTheCueAndHoldsAFarOffTarget) {
  // The cue is 2 sigma (1 deg sigma) off the target: the thesis window (150 x 100) misses it,
  // the covariance region finds it, and reports the angles of the target, not the cue.
  const auto cam = pan();
  const Eigen::Vector2d target(700, 430);
  const Eigen::Vector2d cue_px = target + Eigen::Vector2d(2 * 26.5, -2 * 26.5);  // ~26.5 px per deg here
  eo::StoreFrameSource src(1, 20);
  for (int k = 0; k < 16; ++k) push(src, 0, sky(10 + k, 150, 2, {{{target.x(), target.y()}, 60}}), kT0 - (15 - k) * kFrameNs);
  eo::Processor p(eo_config());
  const eo::Answer a = p.answer(request_at(cam, cue_px, 1.0), src);
  ASSERT_EQ(a.status, eo::Status::Detected) << a.reason;
  EXPECT_TRUE(a.detection.window.contains(target));
  EXPECT_GT(a.detection.window.width, 150);
  EXPECT_TRUE(a.small_target);
  EXPECT_EQ(a.frame_time_ns, kT0);
  EXPECT_NEAR(a.detection.centroid_px.x(), target.x(), 0.5);
  EXPECT_NEAR(a.detection.centroid_px.y(), target.y(), 0.5);
  const core::Rae truth = core::cartesian_to_rae(cam.pixel_to_brf_ray(target));
  EXPECT_NEAR(a.azimuth_rad, truth.azimuth_rad, 0.02 * kDeg);
  EXPECT_NEAR(a.elevation_rad, truth.elevation_rad, 0.02 * kDeg);
  EXPECT_GT(a.covariance_rad2(0, 0), 0);
  EXPECT_NEAR(a.detection.mahalanobis2, 8.0, 1.5);  // (2 sigma)^2 per axis

  auto thesis = eo_config();
  thesis.cameras[0].detector.region.mode = vision::RegionMode::ThesisWindow;
  eo::Processor pt(thesis);
  const eo::Answer b = pt.answer(request_at(cam, cue_px, 1.0), src);
  EXPECT_FALSE(b.detection.window.contains(target));
  EXPECT_EQ(b.detection.window.width, 150);
}

TEST(EoProcessor, TheNearestInMahalanobisIsChosen) {
  // Two equal spots, one 1 sigma from the cue, one 3 sigma: the near one.
  const auto cam = pan();
  const Eigen::Vector2d cue_px(640, 480), near = cue_px + Eigen::Vector2d(26, 0), far = cue_px - Eigen::Vector2d(0, 80);
  eo::StoreFrameSource src(1, 20);
  push(src, 0, sky(3, 150, 1, {{{near.x(), near.y()}, 80}, {{far.x(), far.y()}, 90}}), kT0);
  auto cfg = eo_config();
  cfg.cameras[0].detector.competitor_check = false;
  eo::Processor p(cfg);
  const eo::Answer a = p.answer(request_at(cam, cue_px, 1.0), src);
  ASSERT_EQ(a.status, eo::Status::Detected) << a.reason;
  EXPECT_NEAR(a.detection.centroid_px.x(), near.x(), 0.5);
  EXPECT_NEAR(a.detection.centroid_px.y(), near.y(), 0.5);
}

TEST(EoProcessor, FramesIntegrateAcrossTheOwnshipsTurn) {
  // The own-ship yaws at 3 deg/s: over 1.5 s the target walks ~120 px across the frames. The
  // navigation attitude puts each frame's region on it: integrated, the faint target (about 3
  // sigma in one frame) is found; without attitude the frames do not line up.
  const auto cam = pan();
  const core::Vec3 los_ned = core::los_unit(5 * kDeg, 1 * kDeg);  // fixed in NED (constant bearing)
  auto heading = [](int64_t t) { return core::deg_to_rad(3.0) * core::ns_to_s(t - kT0); };
  eo::StoreFrameSource src(1, 20);
  eo::Processor with(eo_config());
  auto no_mc = eo_config();
  no_mc.motion_compensation = false;
  eo::Processor without(no_mc);
  for (int64_t t = kT0 - 2'000'000'000; t <= kT0; t += 20'000'000) {
    with.add_attitude(t, heading(t), 0, 0);
    without.add_attitude(t, heading(t), 0, 0);
  }
  Eigen::Vector2d at_ref;
  for (int k = 0; k < 16; ++k) {
    const int64_t t = kT0 - (15 - k) * kFrameNs;
    const auto uv = cam.project_brf(core::m321(heading(t), 0, 0) * los_ned);
    ASSERT_TRUE(uv.has_value());
    if (k == 15) at_ref = *uv;
    push(src, 0, sky(40 + k, 150, 2, {{{uv->x(), uv->y()}, 18}}), t);
  }
  const eo::Request q = request_at(cam, at_ref, 0.3);
  const eo::Answer a = with.answer(q, src);
  ASSERT_EQ(a.status, eo::Status::Detected) << a.reason;
  EXPECT_TRUE(a.motion_compensated);
  EXPECT_EQ(a.detection.frames_used, 16);
  EXPECT_NEAR(a.detection.centroid_px.x(), at_ref.x(), 0.7);
  const eo::Answer b = without.answer(q, src);
  EXPECT_NE(b.status, eo::Status::Detected);
  EXPECT_EQ(with.counters().multi_frame, 1u);
}

TEST(EoProcessor, PreciseCuesGiveTheLineOfSightRate) {
  // The target crosses at 1 deg/s in NED (level own-ship, no turn): it smears over 1.5 s of
  // frames unless the shifts follow it. Precise cues of the track (sigma 0.05 deg) along its
  // path give the processor that rate: the integration then finds the faint target.
  const auto cam = pan();
  auto los_at = [](int64_t t) { return core::los_unit(core::deg_to_rad(2.0 + 1.0 * core::ns_to_s(t - kT0)), 0.5 * kDeg); };
  eo::StoreFrameSource src(1, 20);
  eo::Processor p(eo_config());
  for (int64_t t = kT0 - 2'000'000'000; t <= kT0; t += 20'000'000) p.add_attitude(t, 0, 0, 0);
  for (int k = 0; k < 16; ++k) {
    const int64_t t = kT0 - (15 - k) * kFrameNs;
    const auto uv = cam.project_brf(los_at(t));
    push(src, 0, sky(70 + k, 150, 2, {{{uv->x(), uv->y()}, 18}}), t);
  }
  auto cue = [&](int64_t t) {
    const core::Rae r = core::cartesian_to_rae(los_at(t));
    eo::Request q = request_at(cam, {640, 480}, 0.05, t);
    q.azimuth_rad = r.azimuth_rad;
    q.elevation_rad = r.elevation_rad;
    return q;
  };
  // Without a history of cues the integration assumes a constant bearing: smeared.
  eo::Processor fresh(eo_config());
  for (int64_t t = kT0 - 2'000'000'000; t <= kT0; t += 20'000'000) fresh.add_attitude(t, 0, 0, 0);
  const eo::Answer blind = fresh.answer(cue(kT0), src);
  EXPECT_FALSE(blind.status == eo::Status::Detected && blind.detection.frames_used == 16);
  // Cues every 0.2 s over the last second (the frames do not change: answers before kT0 use
  // older references), then the request at kT0.
  for (int64_t t = kT0 - 1'000'000'000; t < kT0; t += 200'000'000) p.answer(cue(t), src);
  const eo::Answer a = p.answer(cue(kT0), src);
  ASSERT_EQ(a.status, eo::Status::Detected) << a.reason;
  EXPECT_EQ(a.detection.frames_used, 16);
}

TEST(EoProcessor, TheRateBankFindsACrossingTargetForARadarOnlyCue) {
  // A radar-only cue (1 deg, no precise cues: rate taken as zero) on a faint target crossing at
  // 0.2 deg/s in NED (4.8 px/s here): smeared over 7.7 px in the integration. The processor gives
  // the detector the frames' times, so the rate bank sums them along its motions and finds it.
  const auto cam = pan();
  auto los_at = [](int64_t t) { return core::los_unit(core::deg_to_rad(2.0 + 0.2 * core::ns_to_s(t - kT0)), 0.5 * kDeg); };
  eo::StoreFrameSource src(1, 20);
  for (int k = 0; k < 16; ++k) {
    const int64_t t = kT0 - (15 - k) * kFrameNs;
    const auto uv = cam.project_brf(los_at(t));
    push(src, 0, sky(120 + k, 150, 2, {{{uv->x(), uv->y()}, 14}}), t);
  }
  const core::Rae r = core::cartesian_to_rae(los_at(kT0));
  eo::Request q = request_at(cam, {640, 480}, 1.0);
  q.azimuth_rad = r.azimuth_rad + 0.3 * kDeg;  // the cue's error
  q.elevation_rad = r.elevation_rad - 0.2 * kDeg;
  const auto truth = cam.project_brf(los_at(kT0));
  auto cfg = eo_config();
  cfg.cameras[0].detector.small_target.detect_z = 5.75;
  cfg.cameras[0].detector.small_target.noise_estimate = vision::NoiseEstimate::SideMedian;
  cfg.cameras[0].detector.small_target.fallback_extra_z = 10;  // no single-frame look either
  eo::Processor plain(cfg);
  const eo::Answer a0 = plain.answer(q, src);
  EXPECT_NE(a0.status, eo::Status::Detected) << "smeared: the integration at zero rate misses it";
  EXPECT_EQ(a0.detection.rate_hypotheses, 0);
  cfg.cameras[0].detector.small_target.rate_bank.max_px_s = 5;
  eo::Processor banked(cfg);
  const eo::Answer a = banked.answer(q, src);
  ASSERT_EQ(a.status, eo::Status::Detected) << a.reason;
  EXPECT_EQ(a.detection.rate_hypotheses, 12);
  EXPECT_EQ(a.detection.frames_used, 16);
  EXPECT_NEAR(a.detection.centroid_px.x(), truth->x(), 1.5);
  EXPECT_NEAR(a.detection.centroid_px.y(), truth->y(), 1.5);
  // The motion found: the target moves to +u (azimuth grows), about 4.8 px/s.
  EXPECT_GT(a.detection.rate_px_s.x(), 2.0);
  EXPECT_LE(std::abs(a.detection.rate_px_s.y()), 2.5);
}

TEST(EoProcessor, TheHorizonTestLooksAtTheShape) {
  // A compact aircraft on the true horizon is detected; a bar along the horizon is a fragment.
  const auto cam = pan();
  cv::Mat img = sky(5, 170, 1, {});
  cv::rectangle(img, {892, 299}, {908, 301}, cv::Scalar(60), cv::FILLED);  // aircraft: fuselage
  cv::rectangle(img, {898, 294}, {902, 306}, cv::Scalar(60), cv::FILLED);  // and wings
  cv::rectangle(img, {280, 600}, {320, 601}, cv::Scalar(110), cv::FILLED); // horizon fragment
  eo::StoreFrameSource src(1, 4);
  push(src, 0, img, kT0);
  auto cfg = eo_config();
  cfg.cameras[0].detector.region.mode = vision::RegionMode::ThesisWindow;
  cfg.cameras[0].detector.small_target.max_span_px = 0;  // the edge detector at 800 m
  cfg.horizon.band_px = 5;
  cfg.horizon.min_elongation = 2;
  eo::Processor p(cfg);
  auto pitch_through = [&](const Eigen::Vector2d& uv) { return vision::pitch_through(cam, 0, 1000, uv); };
  auto q = request_at(cam, {900, 300}, 0.01, kT0, 800);
  q.ownship_alt_m = 1000;
  q.ownship_roll_rad = 0;
  q.ownship_pitch_rad = pitch_through({900, 300});
  eo::Answer a = p.answer(q, src);
  EXPECT_EQ(a.status, eo::Status::Detected) << a.reason;
  q = request_at(cam, {300, 600.5}, 0.01, kT0, 800);
  q.ownship_alt_m = 1000;
  q.ownship_roll_rad = 0;
  q.ownship_pitch_rad = pitch_through({300, 600.5});
  a = p.answer(q, src);
  EXPECT_EQ(a.status, eo::Status::HorizonClutter);
  EXPECT_NE(a.reason.find("horizon fragment"), std::string::npos) << a.reason;
  EXPECT_GE(a.detection.horizon_fragments, 1);
  // The band test (min_elongation < 0) rejects the aircraft on the horizon too.
  cfg.horizon.min_elongation = -1;
  eo::Processor band(cfg);
  q = request_at(cam, {900, 300}, 0.01, kT0, 800);
  q.ownship_alt_m = 1000;
  q.ownship_roll_rad = 0;
  q.ownship_pitch_rad = pitch_through({900, 300});
  EXPECT_EQ(band.answer(q, src).status, eo::Status::HorizonClutter);
}

// The true horizon stands on the ground the navigation state carries: a fragment on the horizon
// of a flight 1000 m above a 3000 m plateau is clutter only once that ground is known; before,
// the horizon is placed over sea level (4000 m below: 26 px lower in the pan camera) and counted.
TEST(EoProcessor, TheHorizonStandsOnTheNavigationGround) {
  const auto cam = pan();
  cv::Mat img = sky(5, 170, 1, {});
  cv::rectangle(img, {280, 600}, {320, 601}, cv::Scalar(110), cv::FILLED);  // horizon fragment
  eo::StoreFrameSource src(1, 4);
  push(src, 0, img, kT0);
  auto cfg = eo_config();
  cfg.cameras[0].detector.region.mode = vision::RegionMode::ThesisWindow;
  cfg.cameras[0].detector.small_target.max_span_px = 0;
  cfg.horizon.band_px = 5;
  cfg.horizon.min_elongation = 2;
  eo::Processor p(cfg);
  auto q = request_at(cam, {300, 600.5}, 0.01, kT0, 800);
  q.ownship_alt_m = 4000;
  q.ownship_roll_rad = 0;
  q.ownship_pitch_rad = vision::pitch_through(cam, 0, 1000, {300, 600.5});
  const eo::Answer unknown = p.answer(q, src);
  EXPECT_TRUE(unknown.ground_unknown);
  EXPECT_NE(unknown.status, eo::Status::HorizonClutter) << unknown.reason;
  EXPECT_EQ(p.counters().ground_unknown, 1u);
  EXPECT_FALSE(p.set_ground_alt_m(9500));  // out of [-500, 9000]: refused
  EXPECT_TRUE(p.set_ground_alt_m(3000));
  const eo::Answer known = p.answer(q, src);
  EXPECT_FALSE(known.ground_unknown);
  EXPECT_EQ(known.status, eo::Status::HorizonClutter) << known.reason;
  EXPECT_EQ(p.counters().ground_unknown, 1u);
  EXPECT_TRUE(p.set_ground_alt_m(std::numeric_limits<double>::quiet_NaN()));  // a source without one
  EXPECT_TRUE(p.answer(q, src).ground_unknown);
}

TEST(EoProcessor, TheRetiredGroundKeyIsRefused) {
  const auto c = config::Config::from_string("eo_detection: {ground_elevation_m: 100}");
  try {
    eo::load_eo_config(c);
    FAIL() << "ground_elevation_m accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("NavState.ground_alt_m"), std::string::npos) << e.what();
  }
}

TEST(EoProcessor, ADarkVisibleWindowHandsOverToInfrared) {
  auto cfg = eo_config();
  eo::CameraConfig ir;
  ir.id = "ir";
  ir.modality = eo::Modality::ThermalIr;
  ir.model = vision::CameraModel::from_fov(320, 240, 24 * kDeg, 18 * kDeg);
  ir.detector.region.mode = vision::RegionMode::Covariance;
  ir.detector.small_target.max_span_px = 20;
  ir.detector.intensity_scale_16bit = 1.0 / 64;
  cfg.cameras.push_back(ir);
  eo::Processor p(cfg);
  eo::StoreFrameSource src(2, 4);
  push(src, 0, sky(1, 10, 1, {}), kT0);  // night: 10 DN
  cv::Mat thermal;
  sky(2, 120, 1, {{{160, 120}, 200}}).convertTo(thermal, CV_16U, 64);
  push(src, 1, thermal, kT0);
  const auto q = request_at(cfg.cameras[1].model, {160, 120}, 0.2);
  const eo::Answer a = p.answer(q, src);
  EXPECT_EQ(a.camera_id, "ir");
  EXPECT_EQ(a.status, eo::Status::Detected) << a.reason;
  // Without the IR frame the dark visible frame is used anyway.
  eo::StoreFrameSource only_pan(2, 4);
  push(only_pan, 0, sky(1, 10, 1, {}), kT0);
  EXPECT_EQ(p.answer(q, only_pan).camera_id, "pan");
}

TEST(EoProcessor, ConfigFromYaml) {
  const auto c = config::Config::from_string(
      "eo_detection: {max_frame_age_s: 0.5, frame_history: 18, horizon: {band_px: 12, min_elongation: 2.5, max_angle_deg: 15},"
      " cue_floor_sigma_deg: 0.05, rate_memory_s: 3}\n"
      "cameras:\n  - {id: pan, modality: panchromatic, model: {width_px: 1280, height_px: 960, fx_px: 1434, fy_px: 1436,"
      " cx_px: 640, cy_px: 480}}\n"
      "detector: {search_region: {mode: covariance, k_sigma: 3.5}, small_target: {max_span_px: 18, detect_z: 5.0}}\n",
      "test.yaml");
  const eo::EoConfig e = eo::load_eo_config(c);
  EXPECT_EQ(e.max_frame_age_ns, 500'000'000);
  EXPECT_EQ(e.frame_history, 18u);
  EXPECT_DOUBLE_EQ(e.horizon.band_px, 12);
  EXPECT_NEAR(e.horizon.max_angle_rad, 15 * kDeg, 1e-12);
  EXPECT_NEAR(e.cue_floor_sigma_rad, 0.05 * kDeg, 1e-12);
  ASSERT_EQ(e.cameras.size(), 1u);
  EXPECT_EQ(e.cameras[0].detector.region.mode, vision::RegionMode::Covariance);
  EXPECT_DOUBLE_EQ(e.cameras[0].detector.region.k_sigma, 3.5);
  EXPECT_DOUBLE_EQ(e.cameras[0].detector.small_target.detect_z, 5.0);
  // Unknown keys and bad values name the key.
  EXPECT_THROW(eo::load_eo_config(config::Config::from_string("eo_detection: {horizon_band_px: 3}\ncameras: []\n", "t.yaml")),
               config::ConfigError);
  EXPECT_THROW(eo::load_eo_config(config::Config::from_string("cameras: []\n", "t.yaml")), config::ConfigError);
}
