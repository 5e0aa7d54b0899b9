// The small-target stage (small_target.hpp): false blobs on noise, the gain of integrating
// shifted frames, the shifts themselves, signs, edges, borders, 16-bit frames, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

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
        double ring = 0;
        int count = 0;
        for (int dy = -n; dy <= n; ++dy)
          for (int dx = -n; dx <= n; ++dx) {
            if (std::abs(dy) <= g && std::abs(dx) <= g) continue;
            const float v = e(pad + r + dy, pad + c + dx);
            ring += double(v) * v;
            ++count;
          }
        zref(r, c) = static_cast<float>(e(pad + r, pad + c) / std::sqrt(std::max(ring / count, p.min_noise * p.min_noise)));
      }
    double diff = 0;
    cv::minMaxLoc(cv::abs(got.z - zref), nullptr, &diff);
    EXPECT_LT(diff, 1e-3) << "depth " << depth;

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
    ASSERT_EQ(static_cast<int>(got.blobs.size()), want) << "depth " << depth;
    ASSERT_GE(want, 2);  // the bright and the dark target at least
    EXPECT_GT(got.blobs.front().peak_z, 0);
    EXPECT_NEAR(got.blobs.front().blob.centroid.x() + region.x, 70.5, 1.0);
    EXPECT_NEAR(got.blobs.front().blob.centroid.y() + region.y, 55.5, 1.0);
  }
}
