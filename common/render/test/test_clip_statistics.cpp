// Luminance statistics of real clips (thesis 5.1.4) and the renderer defaults derived from them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>
#include <opencv2/imgproc.hpp>

#include "dsaa/render/clip_statistics.hpp"
#include "dsaa/render/hash_noise.hpp"
#include "dsaa/render/scene.hpp"

using namespace dsaa::render;

namespace {

const std::string kDir = std::string(DSAA_SHARED_DATA) + "/real_aircraft";

/// A frame whose top `sky_rows` rows alternate sky_a / sky_b and whose rest alternates g_a / g_b
/// (checkerboard), so the mean and std of each part are known by hand.
cv::Mat two_part_frame(int rows, int cols, int sky_rows, int sky_a, int sky_b, int g_a, int g_b) {
  cv::Mat m(rows, cols, CV_8UC1);
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u) {
      const bool odd = (u + v) & 1;
      m.at<uint8_t>(v, u) = static_cast<uint8_t>(v < sky_rows ? (odd ? sky_a : sky_b) : (odd ? g_a : g_b));
    }
  return m;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

TEST(ClipStatistics, SkyAndGroundOfASyntheticFrame) {
  // Sky 180 +- 4 (values 176/184: mean 180, std 4), ground 60 +- 10 (50/70).
  cv::Mat f = two_part_frame(200, 300, 150, 176, 184, 50, 70);
  // A dark 6 x 4 "aircraft" at (100, 40) inside a 10 x 10 box.
  cv::rectangle(f, cv::Rect(100, 40, 6, 4), cv::Scalar(90), cv::FILLED);
  const FrameLuminance fl = measure_frame(f, cv::Rect2d(98, 37, 10, 10));
  EXPECT_NEAR(fl.sky.mean, 180.0, 0.05);
  EXPECT_NEAR(fl.sky.stdev, 4.0, 0.01);
  EXPECT_NEAR(fl.ground.mean, 60.0, 0.05);
  EXPECT_NEAR(fl.ground.stdev, 10.0, 0.01);
  // Rows within 4 of the detected boundary are left out; the rest of the 50 ground rows count.
  EXPECT_GE(fl.ground.pixels, 300.0 * 42.0);
  EXPECT_LE(fl.ground.pixels, 300.0 * 50.0);
  EXPECT_GE(fl.sky.pixels, 300.0 * 140.0 - 24 * 24);
  EXPECT_NEAR(fl.target.mean, 90.0, 1e-9);
  EXPECT_EQ(fl.target.pixels, 24.0);
  EXPECT_NEAR(fl.local_sky_mean, 180.0, 0.5);
}

TEST(ClipStatistics, SkyOnlyFrameHasNoGround) {
  // A smooth vertical gradient 150..200: one sky, no ground (the Otsu split is not separated).
  cv::Mat f(200, 300, CV_8UC1);
  for (int v = 0; v < f.rows; ++v) f.row(v).setTo(150 + v / 4);
  const FrameLuminance fl = measure_frame(f, cv::Rect2d(10, 10, 5, 5));
  EXPECT_EQ(fl.ground.pixels, 0.0);
  EXPECT_NEAR(fl.sky.mean, 174.5, 0.6);
}

TEST(ClipStatistics, BadInputIsRejected) {
  EXPECT_THROW(measure_frame(cv::Mat(), cv::Rect2d(0, 0, 1, 1)), std::invalid_argument);
  EXPECT_THROW(measure_frame(cv::Mat(10, 10, CV_16UC1, cv::Scalar(0)), cv::Rect2d(0, 0, 1, 1)), std::invalid_argument);
  EXPECT_THROW(measure_frame(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)), cv::Rect2d(50, 50, 1, 1)), std::invalid_argument);
  EXPECT_THROW(measure_clip(kDir, "NO_SUCH_CLIP", 10), std::runtime_error);
}

// Measures every clip of the developer subset (every 10th frame), prints the table that
// docs/renderer.md reports, and checks that the renderer defaults are the medians measured.
TEST(ClipStatistics, RealClipsAndRendererDefaults) {
  std::ifstream list(kDir + "/clips.txt");
  ASSERT_TRUE(list.good());
  std::vector<double> sky_m, sky_s, g_m, g_s, tgt, ir_sky_s, ir_contrast_sigma;
  std::string clip;
  int n = 0;
  std::printf("%-16s %6s %6s %8s %8s %6s %8s %8s %8s %9s\n", "clip", "frames", "ground", "sky_mean", "sky_std",
              "", "gnd_mean", "gnd_std", "target", "contrast");
  while (std::getline(list, clip) && n < 100) {
    ++n;
    if (clip.empty() || clip.find("AIRPLANE") == std::string::npos) continue;
    if (clip == "IR_AIRPLANE_065") continue;  // on-screen overlay burned into the image
    const ClipLuminance c = measure_clip(kDir, clip, 10);
    std::printf("%-16s %6d %6d %8.1f %8.2f %6s %8.1f %8.2f %8.1f %9.1f\n", c.clip.c_str(), c.frames_measured,
                c.frames_with_ground, c.sky.mean, c.sky.stdev, "", c.ground.mean, c.ground.stdev, c.target.mean,
                c.target_contrast);
    EXPECT_GT(c.frames_measured, 25);
    EXPECT_GE(c.sky.mean, 0.0);
    EXPECT_LE(c.sky.mean, 255.0);
    if (clip[0] == 'V') {
      sky_m.push_back(c.sky.mean);
      sky_s.push_back(c.sky.stdev);
      if (c.target.pixels > 0) tgt.push_back(std::abs(c.target_contrast));
      if (c.frames_with_ground * 2 > c.frames_measured) {
        g_m.push_back(c.ground.mean);
        g_s.push_back(c.ground.stdev);
      }
    } else {
      ir_sky_s.push_back(c.sky.stdev);
      if (c.target.pixels > 0 && c.sky.stdev > 0) ir_contrast_sigma.push_back(c.target_contrast / c.sky.stdev);
    }
  }
  ASSERT_GE(sky_m.size(), 8u);
  ASSERT_GE(g_m.size(), 1u);
  std::printf("visible medians: sky %.1f +- %.2f DN, ground %.1f +- %.2f DN (%zu clips), |target - sky| %.1f DN\n",
              median(sky_m), median(sky_s), median(g_m), median(g_s), g_m.size(), median(tgt));
  std::printf("thermal medians: sky std %.2f DN(8-bit AGC), target contrast %.1f sky std\n", median(ir_sky_s),
              median(ir_contrast_sigma));
  const Environment e;
  EXPECT_NEAR(e.sky_mean_dn, median(sky_m), 1.0);
  EXPECT_NEAR(e.sky_std_dn, median(sky_s), 0.5);
  EXPECT_NEAR(e.ground_mean_dn, median(g_m), 1.0);
  EXPECT_NEAR(e.ground_std_dn, median(g_s), 0.5);
  EXPECT_NEAR(e.target_contrast_dn, median(tgt), 1.0);
}
