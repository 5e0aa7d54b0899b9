// The small-target stage (small_target.hpp): false blobs on noise, the gain of integrating
// shifted frames, the shifts themselves, signs, edges, borders, 16-bit frames, bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "dsaa/config/config.hpp"
#include "dsaa/vision/detector.hpp"
#include "dsaa/vision/small_target.hpp"

using namespace dsaa::vision;

namespace {

// A 400 x 300 sky at 120 DN with white noise, and a point target (a Gaussian of sigma 0.7 px,
// total `flux` DN) at `at` (full-frame pixel). 8-bit, rounded.
cv::Mat frame(int seed, double noise_dn, double flux, const cv::Point2d& at) {
  cv::Mat1f f(300, 400, 120.0f);
  cv::Mat1f n(f.size());
  cv::RNG(seed).fill(n, cv::RNG::NORMAL, 0, noise_dn);
  f += n;
  const double s2 = 0.7 * 0.7;
  for (int r = 0; r < f.rows; ++r)
    for (int c = 0; c < f.cols; ++c) {
      const double d2 = (c - at.x) * (c - at.x) + (r - at.y) * (r - at.y);
      if (d2 < 25) f(r, c) += static_cast<float>(flux * std::exp(-0.5 * d2 / s2) / (2 * M_PI * s2));
    }
  cv::Mat out;
  f.convertTo(out, CV_8U);
  return out;
}

double peak_at(const SmallTargetResult& r, const Window& w, const cv::Point2d& at) {
  double best = 0;
  for (const auto& b : r.blobs)
    if ((b.blob.centroid + Eigen::Vector2d(w.x, w.y) - Eigen::Vector2d(at.x, at.y)).norm() < 2.0)
      best = std::max(best, std::abs(b.peak_z));
  return best;
}

}  // namespace

TEST(SmallTarget, NoBlobOnNoiseAlone) {
  SmallTargetParams p;
  p.detect_z = 6;
  const Window w{50, 50, 300, 200};
  int blobs = 0;
  for (int seed = 1; seed <= 10; ++seed) {
    const auto r = detect_small_targets({{frame(seed, 2.0, 0, {0, 0}), {0, 0}, {0, 0}}}, w, p, 1.0);
    blobs += static_cast<int>(r.blobs.size());
    EXPECT_EQ(r.z.rows, w.height);
    EXPECT_EQ(r.z.cols, w.width);
    EXPECT_GT(r.noise_dn, 0);
  }
  EXPECT_LE(blobs, 1) << "60 000 pixels per region, 10 regions: Gaussian |z| >= 6 is a 2e-9 event per pixel";
}

TEST(SmallTarget, IntegrationRaisesTheTargetLikeTheRootOfTheFrames) {
  SmallTargetParams p;
  p.detect_z = 3.0;
  p.max_frames = 16;
  const Window w{100, 75, 200, 150};
  const cv::Point2d at(200.0, 150.0);
  std::vector<ShiftedFrame> frames;
  for (int k = 0; k < 16; ++k) frames.push_back({frame(100 + k, 2.0, 14.0, at), {0, 0}, {0, 0}});
  // The statistic at the target's pixel (not the largest value near it, which noise biases up):
  // one frame at a time, averaged, against the 16 frames integrated.
  const int r = static_cast<int>(at.y) - w.y, c = static_cast<int>(at.x) - w.x;
  double z1 = 0;
  for (int k = 0; k < 16; ++k) z1 += detect_small_targets({frames[k]}, w, p, 1.0).z(r, c) / 16.0;
  const auto r16 = detect_small_targets(frames, w, p, 1.0);
  const double z16 = r16.z(r, c);
  EXPECT_EQ(r16.frames_used, 16);
  EXPECT_GT(z1, 1.5);
  EXPECT_GT(z16, 8.0);
  EXPECT_NEAR(z16 / z1, 4.0, 1.0);  // sqrt(16): the noise is white, the target fixed
  ASSERT_FALSE(r16.blobs.empty());
  EXPECT_GT(r16.blobs.front().peak_z, 0);  // brighter than the sky
  EXPECT_NEAR(r16.blobs.front().blob.centroid.x() + w.x, at.x, 0.3);
  EXPECT_NEAR(r16.blobs.front().blob.centroid.y() + w.y, at.y, 0.3);
  EXPECT_EQ(r16.blobs.front().frames, 16);
}

TEST(SmallTarget, ShiftsAlignAMovingTarget) {
  // The target moves 1 px per frame to the right: frame k shows it at at + (k, 0), so the
  // reference pixel lies at shift (k, 0) in frame k. With the shifts the frames add up; without
  // them the target smears over 12 px.
  SmallTargetParams p;
  p.detect_z = 3.0;
  p.max_frames = 12;
  const Window w{100, 75, 200, 150};
  const cv::Point2d at(180.0, 150.0);
  std::vector<ShiftedFrame> aligned, unaligned;
  for (int k = 0; k < 12; ++k) {
    const cv::Mat f = frame(200 + k, 2.0, 14.0, at + cv::Point2d(k, 0));
    aligned.push_back({f, {0, 0}, {k, 0}});
    unaligned.push_back({f, {0, 0}, {0, 0}});
  }
  const double za = peak_at(detect_small_targets(aligned, w, p, 1.0), w, at);
  const double zu = peak_at(detect_small_targets(unaligned, w, p, 1.0), w, at);
  EXPECT_GT(za, 7.0);  // about 2.6 sqrt(12)
  EXPECT_LT(zu, 0.6 * za);
}

TEST(SmallTarget, DarkTargetsHaveANegativePeak) {
  SmallTargetParams p;
  const Window w{100, 75, 200, 150};
  const auto r = detect_small_targets({{frame(7, 1.0, -40.0, {170.0, 120.0}), {0, 0}, {0, 0}}}, w, p, 1.0);
  ASSERT_FALSE(r.blobs.empty());
  EXPECT_LT(r.blobs.front().peak_z, -p.detect_z);
}

TEST(SmallTarget, AStepEdgeGivesNoCompactBlob) {
  // A horizon-like step of 30 DN across the region: whatever passes the threshold lies along
  // the edge and is long (the horizon test drops it), never a compact blob.
  cv::Mat1f f(300, 400, 140.0f);
  f(cv::Rect(0, 151, 400, 149)) = 110.0f;
  cv::Mat1f n(f.size());
  cv::RNG(3).fill(n, cv::RNG::NORMAL, 0, 1.5);
  f += n;
  cv::Mat img;
  f.convertTo(img, CV_8U);
  SmallTargetParams p;
  const auto r = detect_small_targets({{img, {0, 0}, {0, 0}}}, {50, 50, 300, 200}, p, 1.0);
  for (const auto& b : r.blobs) {
    EXPECT_NEAR(b.blob.centroid.y() + 50, 150.5, 3.0);
    EXPECT_GT(b.elongation, 3.0) << "a compact blob on a straight edge";
    EXPECT_LT(std::abs(std::sin(b.axis_rad)), 0.3);  // along the rows
  }
}

TEST(SmallTarget, PartsOfFramesAndBordersAndSixteenBits) {
  SmallTargetParams p;
  const cv::Point2d at(12.0, 10.0);  // near the image corner: the border is replicated
  const cv::Mat full = frame(11, 1.0, 40.0, at);
  const Window w{0, 0, 60, 50};
  const auto a = detect_small_targets({{full, {0, 0}, {0, 0}}}, w, p, 1.0);
  EXPECT_GT(peak_at(a, w, at), p.detect_z);
  // The same pixels as a part of the frame (origin): the same statistic.
  const cv::Rect part(0, 0, 120, 100);
  const auto b = detect_small_targets({{full(part).clone(), part.tl(), {0, 0}}}, w, p, 1.0);
  EXPECT_NEAR(peak_at(b, w, at), peak_at(a, w, at), 1e-4);
  // 16-bit counts scaled to the 8-bit range: the statistic does not depend on the scale.
  cv::Mat wide;
  full.convertTo(wide, CV_16U, 64.0);
  const auto c = detect_small_targets({{wide, {0, 0}, {0, 0}}}, w, p, 1.0 / 64.0);
  EXPECT_NEAR(peak_at(c, w, at), peak_at(a, w, at), 0.05 * peak_at(a, w, at));
}

TEST(SmallTarget, BadInputIsRefused) {
  SmallTargetParams p;
  const cv::Mat f = frame(1, 1.0, 0, {0, 0});
  EXPECT_THROW(detect_small_targets({}, {0, 0, 10, 10}, p, 1.0), std::invalid_argument);
  EXPECT_THROW(detect_small_targets({{f, {0, 0}, {0, 0}}}, {0, 0, 0, 10}, p, 1.0), std::invalid_argument);
  cv::Mat wide;
  f.convertTo(wide, CV_16U);
  EXPECT_THROW(detect_small_targets({{f, {0, 0}, {0, 0}}, {wide, {0, 0}, {0, 0}}}, {0, 0, 10, 10}, p, 1.0),
               std::invalid_argument);
  EXPECT_THROW(detect_small_targets({{cv::Mat(10, 10, CV_32F), {0, 0}, {0, 0}}}, {0, 0, 5, 5}, p, 1.0),
               std::invalid_argument);
}

// The stage's fast paths (integer sum, filters on the needed part only, one integral image for
// both box sums, blobs grown from their seeds) against the definition written out plainly:
// float mean of the shifted frames (border replicated), Gaussians cut at 3 sigma, residual over
// the RMS of the ring between the guard and the noise square, 8-connected components of
// |z| >= extend_z holding a pixel >= detect_z.
TEST(SmallTarget, MatchesTheDefinitionWrittenOutPlainly) {
  for (const NoiseEstimate est : {NoiseEstimate::Ring, NoiseEstimate::SideMedian})
  for (int depth : {CV_8U, CV_16U}) {
    cv::RNG rng(depth + 3);
    std::vector<ShiftedFrame> frames;
    for (int k = 0; k < 6; ++k) {
      cv::Mat1f f(120, 160);
      rng.fill(f, cv::RNG::NORMAL, 100, 3);
      for (int r = 0; r < f.rows; ++r) f.row(r) += 0.2f * r;  // a gradient
      f(cv::Rect(70 + k, 55, 2, 2)) += 14.0f;                // a target moving 1 px per frame
      f(cv::Rect(20, 90, 3, 1)) -= 16.0f;                    // a dark one
      cv::Mat img;
      f.convertTo(img, depth, depth == CV_16U ? 20.0 : 1.0);
      // The region's pad leaves the first frame's image at the left: its border is replicated.
      frames.push_back({img, {k == 0 ? 4 : 0, 0}, {k, 0}});
    }
    const double scale = depth == CV_16U ? 1.0 / 20 : 1.0;
    SmallTargetParams p;
    p.max_frames = 6;
    p.detect_z = 5;
    p.noise_estimate = est;
    const Window region{10, 20, 120, 80};
    const SmallTargetResult got = detect_small_targets(frames, region, p, scale);

    const int n = p.noise_half_px, g = p.guard_half_px, pad = n + 7;
    const cv::Rect padded(region.x - pad, region.y - pad, region.width + 2 * pad, region.height + 2 * pad);
    cv::Mat1f acc(padded.size(), 0.0f);
    for (const auto& f : frames) {
      cv::Mat1f full;
      f.image.convertTo(full, CV_32F, scale);
      cv::Mat1f big;
      const int m = 200;
      cv::copyMakeBorder(full, big, m, m, m, m, cv::BORDER_REPLICATE);
      acc += big(padded + f.shift - f.origin + cv::Point(m, m));
    }
    acc /= static_cast<float>(frames.size());
    cv::Mat1f s1, s2;
    cv::GaussianBlur(acc, s1, cv::Size(7, 7), 1.0, 1.0, cv::BORDER_REPLICATE);
    cv::GaussianBlur(acc, s2, cv::Size(13, 13), 2.0, 2.0, cv::BORDER_REPLICATE);
    const cv::Mat1f e = s1 - s2;
    cv::Mat1f zref(region.height, region.width);
    for (int r = 0; r < region.height; ++r)
      for (int c = 0; c < region.width; ++c) {
        // The annulus, and its four sides: above the guard, below it (full width), left and
        // right of it (the guard's rows).
        double ring = 0, side[4] = {0, 0, 0, 0};
        int count = 0, side_count[4] = {0, 0, 0, 0};
        for (int dy = -n; dy <= n; ++dy)
          for (int dx = -n; dx <= n; ++dx) {
            if (std::abs(dy) <= g && std::abs(dx) <= g) continue;
            const float v = e(pad + r + dy, pad + c + dx);
            ring += double(v) * v;
            ++count;
            const int k = dy < -g ? 0 : dy > g ? 1 : dx < 0 ? 2 : 3;
            side[k] += double(v) * v;
            ++side_count[k];
          }
        double var = ring / count;
        if (est == NoiseEstimate::SideMedian) {
          std::vector<double> v;
          for (int k = 0; k < 4; ++k) v.push_back(side[k] / side_count[k]);
          std::sort(v.begin(), v.end());
          var = 0.5 * (v[1] + v[2]);
        }
        zref(r, c) = static_cast<float>(e(pad + r, pad + c) / std::sqrt(std::max(var, p.min_noise * p.min_noise)));
      }
    double diff = 0;
    cv::minMaxLoc(cv::abs(got.z - zref), nullptr, &diff);
    EXPECT_LT(diff, 1e-3) << "depth " << depth << " estimate " << int(est);

    // The blobs: components of |z| >= extend_z with a seed, per sign.
    int want = 0;
    for (int sign : {1, -1}) {
      cv::Mat1b mask = sign * zref >= p.extend_z, seeds = sign * zref >= p.detect_z;
      cv::Mat1i labels;
      const int count = cv::connectedComponents(mask, labels, 8, CV_32S);
      std::vector<char> seeded(static_cast<size_t>(count), 0);
      for (int r = 0; r < labels.rows; ++r)
        for (int c = 0; c < labels.cols; ++c)
          if (seeds(r, c)) seeded[static_cast<size_t>(labels(r, c))] = 1;
      for (int l = 1; l < count; ++l) want += seeded[static_cast<size_t>(l)];
    }
    ASSERT_EQ(static_cast<int>(got.blobs.size()), want) << "depth " << depth << " estimate " << int(est);
    ASSERT_GE(want, 2);  // the bright and the dark target at least
    EXPECT_GT(got.blobs.front().peak_z, 0);
    EXPECT_NEAR(got.blobs.front().blob.centroid.x() + region.x, 70.5, 1.0);
    EXPECT_NEAR(got.blobs.front().blob.centroid.y() + region.y, 55.5, 1.0);
  }
}

TEST(SmallTarget, TheSideMedianKeepsAStepEdgeOutOfANearbyTargetsNoise) {
  // A horizon-like step of 30 DN and a point target 10 px below it: the whole annulus takes the
  // step's residual into the target's noise, the median of its sides leaves it to the one side
  // that holds it. 16 frames of 2 DN noise, as the deployed integration.
  const cv::Point2d at(200.0, 160.0);
  std::vector<ShiftedFrame> frames;
  for (int k = 0; k < 16; ++k) {
    cv::Mat1f f(300, 400, 140.0f);
    f(cv::Rect(0, 0, 400, 150)) = 110.0f;  // the sky above row 150, darker
    cv::Mat1f n(f.size());
    cv::RNG(40 + k).fill(n, cv::RNG::NORMAL, 0, 2.0);
    f += n;
    const double s2 = 0.7 * 0.7;
    for (int r = 150; r < 170; ++r)
      for (int c = 190; c < 210; ++c) {
        const double d2 = (c - at.x) * (c - at.x) + (r - at.y) * (r - at.y);
        f(r, c) += static_cast<float>(14.0 * std::exp(-0.5 * d2 / s2) / (2 * M_PI * s2));
      }
    cv::Mat img;
    f.convertTo(img, CV_8U);
    frames.push_back({img, {0, 0}, {0, 0}});
  }
  const Window w{100, 100, 200, 150};
  SmallTargetParams p;
  p.max_frames = 16;
  p.detect_z = 5.5;
  const int r = static_cast<int>(at.y) - w.y, c = static_cast<int>(at.x) - w.x;
  const SmallTargetResult ring = detect_small_targets(frames, w, p, 1.0);
  p.noise_estimate = NoiseEstimate::SideMedian;
  const SmallTargetResult sides = detect_small_targets(frames, w, p, 1.0);
  EXPECT_LT(ring.z(r, c), 5.5) << "the step inflates the annulus's noise; sides " << sides.z(r, c);
  EXPECT_GT(sides.z(r, c), 8.0);
  EXPECT_GT(peak_at(sides, w, at), 8.0);
  // Far from the step both see the same noise (within the sides' sampling spread).
  const int far_r = 140, far_c = 100;  // full-frame row 240
  EXPECT_NEAR(sides.z(far_r, far_c), ring.z(far_r, far_c), 0.15 * std::abs(ring.z(far_r, far_c)) + 0.2);
}

TEST(SmallTarget, TheSideMedianLeavesNoBlobOnNoiseAlone) {
  SmallTargetParams p;
  p.detect_z = 6;
  p.noise_estimate = NoiseEstimate::SideMedian;
  const Window w{50, 50, 300, 200};
  int blobs = 0;
  double sum2 = 0;
  int pixels = 0;
  for (int seed = 1; seed <= 10; ++seed) {
    const auto r = detect_small_targets({{frame(seed, 2.0, 0, {0, 0}), {0, 0}, {0, 0}}}, w, p, 1.0);
    blobs += static_cast<int>(r.blobs.size());
    for (int y = 0; y < r.z.rows; y += 3)
      for (int x = 0; x < r.z.cols; x += 3, ++pixels) sum2 += double(r.z(y, x)) * r.z(y, x);
  }
  EXPECT_LE(blobs, 1);
  EXPECT_NEAR(std::sqrt(sum2 / pixels), 1.0, 0.08) << "z keeps unit spread on white noise";
}

TEST(SmallTarget, TheSeedThresholdFollowsTheRegionArea) {
  SmallTargetParams p;
  p.detect_z = 5.5;
  p.extend_z = 3;
  EXPECT_DOUBLE_EQ(region_detect_z(p, 1100), 5.5) << "off without a reference area";
  p.reference_area_px = 62500;
  // By hand: sqrt(5.5^2 + 2 ln(1100 / 62500)) = sqrt(30.25 - 8.0799) = 4.7085.
  EXPECT_NEAR(region_detect_z(p, 1100), 4.7085, 1e-4);
  EXPECT_DOUBLE_EQ(region_detect_z(p, 62500), 5.5);
  EXPECT_DOUBLE_EQ(region_detect_z(p, 1.2e6), 5.5) << "never above detect_z";
  EXPECT_LT(region_detect_z(p, 10000), 5.5);
  EXPECT_GT(region_detect_z(p, 10000), region_detect_z(p, 1100));
  p.min_detect_z = 5.0;
  EXPECT_DOUBLE_EQ(region_detect_z(p, 1100), 5.0);
  p.min_detect_z = 0;
  EXPECT_DOUBLE_EQ(region_detect_z(p, 1), 3.0) << "not below extend_z";
}

TEST(SmallTarget, ConfigKeysOfTheNoiseEstimateAndTheAreaThreshold) {
  const auto c = dsaa::config::Config::from_string(
      "small_target: {max_span_px: 20, noise_estimate: side_median, reference_area_px: 40000, min_detect_z: 4.5,\n"
      "               detect_z: 5.5}\n",
      "eo.yaml");
  const DetectorParams p = detector_params_from_config(c);
  EXPECT_EQ(p.small_target.noise_estimate, NoiseEstimate::SideMedian);
  EXPECT_DOUBLE_EQ(p.small_target.reference_area_px, 40000);
  EXPECT_DOUBLE_EQ(p.small_target.min_detect_z, 4.5);
  EXPECT_EQ(detector_params_from_config(dsaa::config::Config::from_string("small_target: {max_span_px: 20}\n", "eo.yaml"))
                .small_target.noise_estimate,
            NoiseEstimate::Ring);
  auto expect_error = [](const std::string& yaml, const std::string& key) {
    try {
      detector_params_from_config(dsaa::config::Config::from_string(yaml, "eo.yaml"));
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const dsaa::config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_error("small_target: {noise_estimate: sides}\n", "noise_estimate");
  expect_error("small_target: {detect_z: 5, min_detect_z: 6}\n", "min_detect_z");
  expect_error("small_target: {reference_area_px: -1}\n", "reference_area_px");
}

TEST(SmallTarget, TheRateBankGridAndItsThreshold) {
  RateBankParams b;
  EXPECT_TRUE(rate_hypotheses(b).empty()) << "off by default";
  b.max_px_s = 5;
  b.step_px_s = 2.5;
  const auto v = rate_hypotheses(b);
  // (i, j) in {-2..2}^2, 0 < |(i, j)| <= 2: the 8 neighbours and the 4 at two steps along an axis.
  ASSERT_EQ(v.size(), 12u);
  for (const auto& r : v) {
    EXPECT_GT(r.norm(), 0);
    EXPECT_LE(r.norm(), 5 + 1e-9);
    EXPECT_NEAR(std::fmod(std::abs(r.x()), 2.5), 0, 1e-12);
  }
  EXPECT_NE(std::find(v.begin(), v.end(), Eigen::Vector2d(-5, 0)), v.end());
  EXPECT_EQ(std::find(v.begin(), v.end(), Eigen::Vector2d(5, 5)), v.end()) << "7.1 px/s is beyond the grid";
  // By hand: sqrt(5.5^2 + 2 ln 13) = sqrt(30.25 + 5.1299) = 5.9481.
  EXPECT_NEAR(bank_detect_z(5.5, 12), 5.9481, 1e-4);
  EXPECT_DOUBLE_EQ(bank_detect_z(5.5, 0), 5.5);
  SmallTargetParams p;
  EXPECT_EQ(rate_bank_margin_px(p), 0);
  p.rate_bank = b;
  p.integration_window_s = 1.6;
  EXPECT_EQ(rate_bank_margin_px(p), 9);  // ceil(5 x 1.6) + 1
}

namespace {
// 16 frames 0.1 s apart (reference first), the target moving at `rate` px/s: at `at` in the
// reference, at at + rate * dt in a frame dt earlier.
std::vector<ShiftedFrame> moving_frames(const cv::Point2d& at, const cv::Point2d& rate, double flux, int seed0) {
  std::vector<ShiftedFrame> f;
  for (int k = 0; k < 16; ++k) {
    const double dt = -0.1 * k;
    f.push_back({frame(seed0 + k, 2.0, flux, at + rate * dt), {0, 0}, {0, 0}, dt});
  }
  return f;
}
}  // namespace

TEST(SmallTarget, TheRateBankFindsATargetTheIntegrationSmears) {
  // 5 px/s to the right (a motion of the grid): 7.5 px of smear over the 1.6 s at zero rate; a
  // target of 13 DN in 2 DN noise (z about 2 per frame, 8 integrated when aligned). The side
  // median keeps the smeared track (one side of the annulus) out of the target's noise.
  SmallTargetParams p;
  p.detect_z = 5.5;
  p.max_frames = 16;
  p.integration_window_s = 1.6;
  p.noise_estimate = NoiseEstimate::SideMedian;
  const Window w{100, 75, 200, 150};
  const cv::Point2d at(190.0, 140.0), rate(5.0, 0.0);
  int found_zero = 0, found_bank = 0, placed = 0, rate_ok = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const auto frames = moving_frames(at, rate, 13.0, 300 + 20 * trial);
    SmallTargetParams off = p;
    const auto r0 = detect_small_targets(frames, w, off, 1.0);
    found_zero += peak_at(r0, w, at) > 0 || !r0.blobs.empty();
    EXPECT_EQ(r0.hypotheses, 0) << "the bank is off";
    SmallTargetParams on = p;
    on.rate_bank.max_px_s = 5;
    on.rate_bank.step_px_s = 2.5;
    const auto rb = detect_small_targets(frames, w, on, 1.0);
    EXPECT_EQ(rb.hypotheses, 12);
    if (rb.blobs.empty()) continue;
    ++found_bank;
    const SmallBlob& b = rb.blobs.front();
    // The centroid is the target at the reference frame's time, not the middle of its track.
    placed += (b.blob.centroid + Eigen::Vector2d(w.x, w.y) - Eigen::Vector2d(at.x, at.y)).norm() < 1.5;
    rate_ok += (b.rate_px_s - Eigen::Vector2d(rate.x, rate.y)).norm() <= 2.5 * std::sqrt(0.5) + 1e-9;
    EXPECT_GE(std::abs(b.peak_z), bank_detect_z(p.detect_z, 12));
  }
  EXPECT_LE(found_zero, 1) << "smeared over 6 px the integration misses it";
  EXPECT_GE(found_bank, 5);
  EXPECT_EQ(placed, found_bank);
  EXPECT_EQ(rate_ok, found_bank) << "the nearest motion of the grid (or a neighbour of it)";
}

TEST(SmallTarget, TheRateBankStaysQuietOnNoiseAndAStepAndNeedsFrameTimes) {
  SmallTargetParams p;
  p.detect_z = 5.5;
  p.max_frames = 16;
  p.integration_window_s = 1.6;
  p.noise_estimate = NoiseEstimate::SideMedian;
  p.rate_bank.max_px_s = 5;
  const Window w{50, 50, 300, 200};
  int blobs = 0, ran = 0;
  for (int trial = 0; trial < 4; ++trial) {
    std::vector<ShiftedFrame> frames = moving_frames({0, 0}, {0, 0}, 0, 500 + 20 * trial);
    // A 30 DN horizon-like step across the region, fixed in the frames (rounding jitter of
    // +-1 px in alternate frames, as the own-ship's compensation leaves it).
    for (int k = 0; k < 16; ++k) {
      cv::Mat1f f;
      frames[k].image.convertTo(f, CV_32F);
      const int edge = 160 + (k % 2);
      f(cv::Rect(0, edge, f.cols, f.rows - edge)) -= 30.0f;
      f.convertTo(frames[k].image, CV_8U);
    }
    const auto r = detect_small_targets(frames, w, p, 1.0);
    ran += r.hypotheses > 0;
    for (const auto& b : r.blobs) blobs += b.elongation < 4;  // compact: a candidate the horizon test would keep
  }
  EXPECT_EQ(ran, 4);
  EXPECT_EQ(blobs, 0) << "the step's residual is not moved onto the clean sky's noise";
  // Without frame times no motion can be placed: the bank does not run.
  std::vector<ShiftedFrame> untimed = moving_frames({0, 0}, {0, 0}, 0, 900);
  for (auto& f : untimed) f.dt_s = 0;
  EXPECT_EQ(detect_small_targets(untimed, w, p, 1.0).hypotheses, 0);
  // A motion larger than the pixels the stage reads is refused.
  SmallTargetParams big = p;
  big.rate_bank.max_px_s = 12;  // 12 x 1.6 + 1 > 16
  EXPECT_THROW(detect_small_targets(moving_frames({0, 0}, {0, 0}, 0, 950), w, big, 1.0), std::invalid_argument);
}

TEST(SmallTarget, TheRateBankOverItsWindowOnlyAndItsConfigKeys) {
  SmallTargetParams p;
  p.detect_z = 5.5;
  p.max_frames = 16;
  p.integration_window_s = 1.6;
  p.noise_estimate = NoiseEstimate::SideMedian;
  p.rate_bank.max_px_s = 5;
  const Window w{100, 75, 200, 150};
  const cv::Point2d at(190.0, 140.0), rate(5.0, 0.0);
  const auto frames = moving_frames(at, rate, 13.0, 300);
  ASSERT_FALSE(detect_small_targets(frames, w, p, 1.0).blobs.empty());
  const auto inside = detect_small_targets(frames, w, p, 1.0, Window{170, 120, 40, 40});
  ASSERT_FALSE(inside.blobs.empty());
  EXPECT_NEAR(inside.blobs.front().blob.centroid.x() + w.x, at.x, 1.5) << "region coordinates";
  EXPECT_NEAR(inside.blobs.front().peak_at.y() + w.y, at.y, 1.5);
  EXPECT_TRUE(detect_small_targets(frames, w, p, 1.0, Window{100, 75, 40, 40}).blobs.empty()) << "the target is outside";

  const auto d = detector_params_from_config(dsaa::config::Config::from_string(
      "small_target: {max_span_px: 20, integration_window_s: 1.6, rate_bank: {max_px_s: 5, step_px_s: 2.5, groups: 4, k_sigma: 2}}\n",
      "eo.yaml"));
  EXPECT_DOUBLE_EQ(d.small_target.rate_bank.max_px_s, 5);
  EXPECT_DOUBLE_EQ(d.small_target.rate_bank.step_px_s, 2.5);
  EXPECT_EQ(d.small_target.rate_bank.groups, 4);
  EXPECT_DOUBLE_EQ(d.small_target.rate_bank.k_sigma, 2);
  auto expect_error = [](const std::string& yaml, const std::string& key) {
    try {
      detector_params_from_config(dsaa::config::Config::from_string(yaml, "eo.yaml"));
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const dsaa::config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_error("small_target: {integration_window_s: 1.6, rate_bank: {max_px_s: 12}}\n", "max_px_s");  // beyond noise_half_px
  expect_error("small_target: {rate_bank: {max_px_s: 50, step_px_s: 0.5}}\n", "max_px_s");            // too many motions
  expect_error("small_target: {rate_bank: {groups: 1}}\n", "groups");
  expect_error("small_target: {rate_bank: {speed: 1}}\n", "speed");
  EXPECT_DOUBLE_EQ(detector_params_from_config(dsaa::config::Config::from_string("small_target: {fallback_max_range_m: 2000}\n", "eo.yaml"))
                       .small_target.fallback_max_range_m,
                   2000);
  expect_error("small_target: {fallback_max_range_m: -1}\n", "fallback_max_range_m");
}

// The cue prior (small_target.cue_prior): the threshold by hand, a faint target near the cue found
// that the region's threshold misses, the same target far from the cue not, and no more blobs
// than the region's own threshold gives on noise alone (the false-alarm chance per region).
TEST(SmallTarget, TheCuePriorsThresholdByHand) {
  SmallTargetParams p;
  p.detect_z = 5.75;
  p.extend_z = 3;
  p.reference_area_px = 40000;
  const Eigen::Matrix2d cov = Eigen::Vector2d(30.0 * 30.0, 20.0 * 20.0).asDiagonal();
  // 2 pi sqrt(det) = 2 pi 600 = 3769.9 px^2; sqrt(5.75^2 + 2 ln(3769.9 / 40000)) = sqrt(33.0625 - 4.7238) = 5.3234.
  EXPECT_NEAR(prior_area_px(cov), 3769.91, 0.01);
  const CuePrior c = make_cue_prior(p, {100, 80}, cov, 5.75, 5.95, 5.95);
  EXPECT_NEAR(c.centre_z, 5.3234, 1e-4);
  EXPECT_NEAR(c.bank_centre_z, std::sqrt(5.95 * 5.95 - 4.7238), 1e-4);
  SmallBlob b;
  b.peak_at = Eigen::Vector2d(130, 80);  // 1 sigma along u: sqrt(5.3234^2 + 1) = 5.4165
  b.peak_z = 5.41;
  EXPECT_FALSE(prior_admits(c, b, false));
  b.peak_z = -5.42;  // dark blobs alike
  EXPECT_TRUE(prior_admits(c, b, false));
  b.peak_at = Eigen::Vector2d(100, 80);
  b.peak_z = 5.33;
  EXPECT_TRUE(prior_admits(c, b, false));
  EXPECT_FALSE(prior_admits(c, b, true)) << "the bank's own, higher threshold";
  // Never above the region's threshold at the cue: a prior wider than the region.
  const CuePrior wide = make_cue_prior(p, {0, 0}, Eigen::Matrix2d::Identity() * 1e6, 5.0, 5.95, 5.2);
  EXPECT_DOUBLE_EQ(wide.centre_z, 5.0);
  EXPECT_DOUBLE_EQ(wide.bank_centre_z, 5.2);
  EXPECT_THROW(make_cue_prior(p, {0, 0}, Eigen::Matrix2d::Zero(), 5.75, 5.95, 5.95), std::invalid_argument);
}

TEST(SmallTarget, TheCuePriorFindsAFaintTargetNearTheCueAndNothingMoreOnNoise) {
  SmallTargetParams p;
  p.detect_z = 5.75;
  p.extend_z = 3;
  p.reference_area_px = 40000;
  const Window w{0, 0, 400, 300};
  // A target of z about 5.4 in one frame, below the region's 5.75 (24 noise draws).
  const cv::Point2d at(200.0, 150.0);
  const Eigen::Matrix2d cov = Eigen::Matrix2d::Identity() * 15.0 * 15.0;
  int near_found = 0, near_without = 0, far_found = 0, trials = 0;
  double mean_z = 0;
  for (int seed = 1; seed <= 24; ++seed) {
    const std::vector<ShiftedFrame> frames{{frame(200 + seed, 2.0, 29.0, at), {0, 0}, {0, 0}}};
    const auto plain = detect_small_targets(frames, w, p, 1.0);
    mean_z += plain.z(static_cast<int>(at.y), static_cast<int>(at.x)) / 24.0;
    const CuePrior near = make_cue_prior(p, Eigen::Vector2d(at.x + 5, at.y - 5), cov, 5.75, 5.95, 5.95);
    const CuePrior far = make_cue_prior(p, Eigen::Vector2d(at.x + 60, at.y + 45), cov, 5.75, 5.95, 5.95);
    near_found += peak_at(detect_small_targets(frames, w, p, 1.0, std::nullopt, &near), w, at) > 0;
    far_found += peak_at(detect_small_targets(frames, w, p, 1.0, std::nullopt, &far), w, at) > 0;
    near_without += peak_at(plain, w, at) > 0;
    ++trials;
  }
  EXPECT_GT(mean_z, 4.9) << mean_z;
  EXPECT_LT(mean_z, 5.75) << mean_z << " the test's target must sit below the region's threshold";
  EXPECT_GE(near_found, near_without + 5) << "found near the cue: " << near_found << " of " << trials << ", without the prior "
                                          << near_without;
  EXPECT_EQ(far_found, 0) << "5 sigma from the cue the threshold is sqrt(5.26^2 + 25) = 7.3";
  // Noise alone: at the low centre threshold the prior admits no more blobs than the region's
  // threshold gives (200 regions of 120 000 pixels; the prior's effective area is 1414 px^2).
  int with_prior = 0, low_seed = 0;
  SmallTargetParams low = p;
  const CuePrior c = make_cue_prior(p, Eigen::Vector2d(200, 150), cov, 5.75, 5.95, 5.95);
  low.detect_z = c.centre_z;
  for (int seed = 1; seed <= 200; ++seed) {
    const std::vector<ShiftedFrame> frames{{frame(5000 + seed, 2.0, 0, {0, 0}), {0, 0}, {0, 0}}};
    with_prior += static_cast<int>(detect_small_targets(frames, w, p, 1.0, std::nullopt, &c).blobs.size());
    low_seed += static_cast<int>(detect_small_targets(frames, w, low, 1.0).blobs.size());
  }
  EXPECT_LE(with_prior, 2) << "Q(4.97) 1414 px = 5e-4 per region";
  EXPECT_GE(low_seed, 3 * std::max(with_prior, 1)) << "the centre threshold over the whole region would be many blobs: " << low_seed;
}

TEST(SmallTarget, TheCuePriorKeyNeedsAReferenceArea) {
  const auto p = detector_params_from_config(dsaa::config::Config::from_string(
      "small_target: {max_span_px: 20, reference_area_px: 40000, cue_prior: true}\n", "eo.yaml"));
  EXPECT_TRUE(p.small_target.cue_prior);
  EXPECT_THROW(detector_params_from_config(dsaa::config::Config::from_string("small_target: {cue_prior: true}\n", "eo.yaml")),
               dsaa::config::ConfigError);
}
