// The small-target stage on the renderer's sky (docs/eo_detection.md, "Small-target stage"):
// target-free regions of the deploy environment (clear sky in haze, the horizon in half of them)
// give no blob at the deploy threshold with the deploy integration, and a P92 head-on is found
// at 2 km. Prints the measured figures (run with -V): the largest target-free |z| and the
// median z at the target's pixel by range, for 1 and 16 frames.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "dsaa/core/units.hpp"
#include "dsaa/pipeline/pipeline.hpp"
#include "dsaa/render/renderer.hpp"
#include "dsaa/vision/small_target.hpp"

using namespace dsaa;

namespace {
const std::string kConfig = std::string(DSAA_DEPLOY_DIR) + "/config/batch.yaml";

struct SkySetup {
  pipeline::PipelineConfig cfg = pipeline::load_pipeline_config(kConfig);
  const vision::CameraModel& cam = cfg.eo.cameras.at(0).model;  // panchromatic
  render::Renderer renderer{cam, cfg.sensors.at(0)};
  vision::SmallTargetParams params = cfg.eo.cameras.at(0).detector.small_target;
};

std::vector<vision::ShiftedFrame> frames_of(const render::Renderer& r, const render::Scene& s, uint64_t f0, int n,
                                            const cv::Rect& roi) {
  std::vector<vision::ShiftedFrame> out;
  for (int k = 0; k < n; ++k) {
    auto res = r.render_window(s, f0 + static_cast<uint64_t>(k), roi);
    out.push_back({res.image, res.roi.tl(), {0, 0}, -0.1 * k});  // 10 Hz frames, the reference first (the rate bank)
  }
  return out;
}
}  // namespace

TEST(EoRenderedSky, NoBlobWithoutTargetAndThePointTargetAtTwoKilometres) {
  SkySetup u;
  ASSERT_GT(u.params.max_span_px, 0) << "the deploy config uses the small-target stage";
  const int n = u.params.max_frames;
  double worst = 0, worst_bank = 0;
  int false_blobs = 0, regions = 0, banked = 0;
  // The locked cue's small region (33 x 33 px, the deploy floor) at its own seed threshold
  // (vision::region_detect_z): how many of the target-free regions' 33 x 33 tiles reach it.
  const int tile = 33;
  const double tile_z = vision::region_detect_z(u.params, tile * tile);
  int tiles = 0, tiles_over = 0;
  const double bank_z = u.params.rate_bank.detect_z > 0 ? u.params.rate_bank.detect_z
                                                        : vision::bank_detect_z(u.params.detect_z, vision::rate_hypotheses(u.params.rate_bank).size());
  int prior_blobs = 0;
  double prior_centre_z = 0;
  for (int k = 0; k < 20; ++k) {
    render::Scene s;
    s.environment = u.cfg.environment;
    s.pose.position_ned_m = core::Vec3(0, 0, -900);
    s.pose.heading_rad = 0.37 * k;
    s.pose.pitch_rad = 0.004;
    s.pose.height_agl_m = 900;
    for (int top : {380, 250}) {  // across the horizon (near row 497), and sky only
      const vision::Window w{540, top, 200, 200};
      const cv::Rect roi(w.x - 40, w.y - 40, w.width + 80, w.height + 80);
      const auto frames = frames_of(u.renderer, s, 100 + 20 * k, n, roi);
      const auto r = vision::detect_small_targets(frames, w, u.params, 1.0);
      if (u.params.cue_prior) {  // a radar-only cue at the region's centre (sigma 1.5 deg, 37.5 px): its lower threshold there
        const vision::CuePrior prior = vision::make_cue_prior(
            u.params, Eigen::Vector2d(w.width / 2.0, w.height / 2.0), Eigen::Matrix2d::Identity() * 37.5 * 37.5 + Eigen::Matrix2d::Identity(),
            vision::region_detect_z(u.params, w.width * w.height), bank_z, bank_z);
        prior_centre_z = prior.centre_z;
        prior_blobs += static_cast<int>(vision::detect_small_targets(frames, w, u.params, 1.0, std::nullopt, &prior).blobs.size());
      }
      double zmin = 0, zmax = 0;
      cv::minMaxLoc(r.z, &zmin, &zmax);
      worst = std::max({worst, zmax, -zmin});
      worst_bank = std::max(worst_bank, r.bank_max_z);
      banked += r.hypotheses > 0;
      false_blobs += static_cast<int>(r.blobs.size());
      ++regions;
      for (int y = 0; y + tile <= r.z.rows; y += tile)
        for (int x = 0; x + tile <= r.z.cols; x += tile) {
          double lo = 0, hi = 0;
          cv::minMaxLoc(r.z(cv::Rect(x, y, tile, tile)), &lo, &hi);
          ++tiles;
          tiles_over += std::max(hi, -lo) >= tile_z;
        }
    }
  }
  std::printf("target-free: %d regions of 200 x 200 px, %d frames: largest |z| %.2f, %d blobs at detect_z %.2f\n", regions, n,
              worst, false_blobs, u.params.detect_z);
  std::printf("target-free: the rate bank ran on %d regions (%d motions), largest |z| %.2f against its threshold %.2f\n", banked,
              static_cast<int>(vision::rate_hypotheses(u.params.rate_bank).size()), worst_bank,
              vision::bank_detect_z(u.params.detect_z, vision::rate_hypotheses(u.params.rate_bank).size()));
  EXPECT_EQ(false_blobs, 0);
  if (u.params.rate_bank.max_px_s > 0) EXPECT_EQ(banked, regions) << "no region had a blob at the given shifts, so the bank ran on each";
  std::printf("target-free: %d tiles of %d x %d px at their threshold %.2f: %d reach it\n", tiles, tile, tile, tile_z, tiles_over);
  EXPECT_LE(tiles_over, tiles / 100) << "a small region's lower threshold keeps its false alarms rare";
  if (u.params.cue_prior) {
    std::printf("target-free: the cue prior of a radar-only cue (37.5 px) at each region's centre, seed %.2f there: %d blobs\n",
                prior_centre_z, prior_blobs);
    EXPECT_EQ(prior_blobs, 0) << "the prior's lower threshold near the cue, higher away from it";
  }

  for (double range : {1500.0, 2000.0, 2500.0, 3000.0}) {
    std::vector<double> z1, zn;
    int found = 0, found_prior = 0;
    for (int k = 0; k < 8; ++k) {
      render::Scene s;
      s.environment = u.cfg.environment;
      s.pose.position_ned_m = core::Vec3(0, 0, -900);
      s.pose.heading_rad = 0.5 * k + 0.1;
      s.pose.height_agl_m = 900;
      render::Intruder in;
      in.id = 1;
      const core::Vec3 ahead(std::cos(s.pose.heading_rad), std::sin(s.pose.heading_rad), 0);
      in.position_ned_m = s.pose.position_ned_m + range * ahead + core::Vec3(0, 0, -60.0 * range / 3000);
      in.velocity_ned_mps = -40.0 * ahead;
      s.intruders = {in};
      const cv::Rect roi(540, 330, 200, 200);
      const vision::Window w{580, 370, 120, 120};
      const auto frames = frames_of(u.renderer, s, 300 + 20 * k, n, roi);
      const auto truth = u.renderer.render_window(s, 300 + 20 * k, roi).truth.at(0).projected_px;
      const int r = static_cast<int>(std::lround(truth.y())) - w.y;
      const int c = static_cast<int>(std::lround(truth.x())) - w.x;
      auto z_at = [&](const vision::SmallTargetResult& res) {
        double m = 0;
        for (int a = -1; a <= 1; ++a)
          for (int b = -1; b <= 1; ++b) m = std::max(m, static_cast<double>(std::abs(res.z(r + a, c + b))));
        return m;
      };
      const auto all = vision::detect_small_targets(frames, w, u.params, 1.0);
      z1.push_back(z_at(vision::detect_small_targets({frames.front()}, w, u.params, 1.0)));
      zn.push_back(z_at(all));
      for (const auto& b : all.blobs)
        if ((b.blob.centroid + Eigen::Vector2d(w.x, w.y) - truth).norm() < 2.0) ++found;
      if (u.params.cue_prior) {  // a radar-only cue 1 sigma (37.5 px) off the truth
        const vision::CuePrior prior = vision::make_cue_prior(
            u.params, truth - Eigen::Vector2d(w.x, w.y) + Eigen::Vector2d(26.5, 26.5),
            Eigen::Matrix2d::Identity() * (37.5 * 37.5 + 1), vision::region_detect_z(u.params, 200.0 * 200.0), bank_z, bank_z);
        for (const auto& b : vision::detect_small_targets(frames, w, u.params, 1.0, std::nullopt, &prior).blobs)
          if ((b.blob.centroid + Eigen::Vector2d(w.x, w.y) - truth).norm() < 2.0) ++found_prior;
      }
    }
    std::nth_element(z1.begin(), z1.begin() + 4, z1.end());
    std::nth_element(zn.begin(), zn.begin() + 4, zn.end());
    std::printf("P92 head-on at %4.0f m: median z at its pixel %.1f (1 frame), %.1f (%d frames); found %d of 8, %d with a cue prior 1 sigma off\n",
                range, z1[4], zn[4], n, found, found_prior);
    if (u.params.cue_prior) EXPECT_GE(found_prior, found) << "the prior's threshold 1 sigma from the cue is below the region's";
    if (range == 2000.0) EXPECT_GE(found, 7);
  }
}
