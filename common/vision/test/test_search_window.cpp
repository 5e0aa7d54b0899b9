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
