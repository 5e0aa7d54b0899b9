// Search window law of thesis 6.1.1, hand-computed placements.
#include <gtest/gtest.h>

#include <cmath>

#include "dsaa/vision/search_window.hpp"

using namespace dsaa::vision;

TEST(SearchWindow, FarRangeIsFixedPixels) {
  // Cue (640, 480): left = 640 - 74.5 = 565.5 -> 566, top = 480 - 49.5 = 430.5 -> 431.
  const Window w = search_window({}, {640, 480}, 1000.0, 1280, 960);
  EXPECT_EQ(w.x, 566);
  EXPECT_EQ(w.y, 431);
  EXPECT_EQ(w.width, 150);
  EXPECT_EQ(w.height, 100);
  EXPECT_EQ(search_window({}, {640, 480}, 5000.0, 1280, 960).width, 150);
  EXPECT_EQ(search_window({}, {640, 480}, std::nan(""), 1280, 960).height, 100);  // unknown range
}

TEST(SearchWindow, NearRangeKeepsLinearSize) {
  // Below 350 m the pixel size goes as 1/range: 175 m doubles it, 70 m is 5x (750 x 500).
  EXPECT_EQ(window_size({}, 175.0, 1280, 960), Eigen::Vector2i(300, 200));
  EXPECT_EQ(window_size({}, 70.0, 1280, 960), Eigen::Vector2i(750, 500));
  EXPECT_EQ(window_size({}, 10.0, 1280, 960), Eigen::Vector2i(1280, 960));  // capped at the image
  // Linear size at the image plane: w_px * R is constant below 350 m.
  EXPECT_NEAR(window_size({}, 175.0, 5000, 5000).x() * 175.0, 150 * 350.0, 1e-9);
}

TEST(SearchWindow, ClippedAtTheImageBorder) {
  // Cue (10, 10): left = -64.5 -> -65, so columns 0..84 (85 px); top = -39.5 -> -40, rows 0..59.
  const Window w = search_window({}, {10, 10}, 1000.0, 1280, 960);
  EXPECT_EQ(w.x, 0);
  EXPECT_EQ(w.y, 0);
  EXPECT_EQ(w.width, 85);
  EXPECT_EQ(w.height, 60);
  const Window e = search_window({}, {1275, 955}, 1000.0, 1280, 960);
  EXPECT_EQ(e.x + e.width, 1280);
  EXPECT_EQ(e.y + e.height, 960);
}

TEST(SearchWindow, OutsideOrInvalidIsEmpty) {
  EXPECT_TRUE(search_window({}, {-200, 10}, 1000.0, 1280, 960).empty());
  EXPECT_TRUE(search_window({}, {640, 1200}, 1000.0, 1280, 960).empty());
  EXPECT_TRUE(search_window({}, {std::nan(""), 10}, 1000.0, 1280, 960).empty());
  EXPECT_TRUE(search_window({}, {640, 480}, 1000.0, 0, 960).empty());
}

// The region that follows the cue's uncertainty (issue 13): k sigma of the pixel covariance
// plus half the largest intruder at the cue range, per axis; a floor; clipped to the image.
TEST(SearchRegion, FollowsTheCueCovariance) {
  RegionParams rp;
  rp.mode = RegionMode::Covariance;
  rp.k_sigma = 3;
  rp.min_half_width_px = rp.min_half_height_px = 16;
  rp.target_span_m = 34.3;
  Eigen::Matrix2d cov = Eigen::Vector2d(40.0 * 40.0, 20.0 * 20.0).asDiagonal();
  // Target half at 3430 m and f = 1000 px: 0.5 * 1000 * 34.3 / 3430 = 5 px.
  const Window w = search_region(rp, {}, {640, 480}, cov, 3430, 1000, 1280, 960);
  // Half-sizes 3 * 40 + 5 = 125 and 3 * 20 + 5 = 65: columns 515..765, rows 415..545.
  EXPECT_EQ(w.x, 515);
  EXPECT_EQ(w.width, 251);
  EXPECT_EQ(w.y, 415);
  EXPECT_EQ(w.height, 131);
  EXPECT_TRUE(w.contains({640 + 2 * 40, 480 - 2 * 20}));  // a 2-sigma cue error is inside
  // Tiny covariance: the floor.
  const Window f = search_region(rp, {}, {640, 480}, Eigen::Matrix2d::Identity() * 0.01, 3430, 1000, 1280, 960);
  EXPECT_EQ(f.width, 2 * 16 + 1);
  EXPECT_EQ(f.height, 2 * 16 + 1);
  // Larger than the image: the whole image.
  const Window big = search_region(rp, {}, {640, 480}, Eigen::Matrix2d::Identity() * 1e6, 3430, 1000, 1280, 960);
  EXPECT_EQ(big.x, 0);
  EXPECT_EQ(big.y, 0);
  EXPECT_EQ(big.width, 1280);
  EXPECT_EQ(big.height, 960);
  // Not finite, or outside the image: empty.
  EXPECT_TRUE(search_region(rp, {}, {640, 480}, Eigen::Matrix2d::Constant(NAN), 3430, 1000, 1280, 960).empty());
  EXPECT_TRUE(search_region(rp, {}, {-500, 480}, cov, 3430, 1000, 1280, 960).empty());
}

TEST(SearchRegion, ThesisModeIsTheWindowLaw) {
  RegionParams rp;  // ThesisWindow by default
  const Eigen::Matrix2d cov = Eigen::Matrix2d::Identity() * 1e4;
  const Window a = search_region(rp, {}, {640, 480}, cov, 1000, 1000, 1280, 960);
  const Window b = search_window({}, {640, 480}, 1000, 1280, 960);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
}

TEST(SearchRegion, MahalanobisDistance) {
  const Eigen::Matrix2d cov = Eigen::Vector2d(4.0, 16.0).asDiagonal();
  EXPECT_NEAR(mahalanobis2({12, 10}, {10, 10}, cov), 1.0, 1e-12);   // 2 px / 2 px sigma
  EXPECT_NEAR(mahalanobis2({10, 18}, {10, 10}, cov), 4.0, 1e-12);   // 8 px / 4 px sigma
  EXPECT_TRUE(std::isnan(mahalanobis2({0, 0}, {1, 1}, Eigen::Matrix2d::Zero())));
}
