// Candidate objects and their clutter tests (candidates.hpp), on hand-made masks, response maps
// and images whose answers are known.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "dsaa/vision/candidates.hpp"

using namespace dsaa::vision;

namespace {

// The pixels of the filled rectangle [x0, x1] x [y0, y1].
std::vector<cv::Point> rect_pixels(int x0, int y0, int x1, int y1) {
  std::vector<cv::Point> p;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) p.emplace_back(x, y);
  return p;
}

}  // namespace

TEST(Candidates, GroupBlobsJoinsWithinTheGapAndRewritesTheLabels) {
  // A: cols 0-2 (9 px), B: cols 5-6 (6 px) of rows 4-6; A's last column and B's first are 3 apart
  // (Chebyshev). C far away (4 px).
  cv::Mat1b m(20, 30, uchar(0));
  m(cv::Rect(0, 4, 3, 3)) = 255;
  m(cv::Rect(5, 4, 2, 3)) = 255;
  m(cv::Rect(20, 15, 2, 2)) = 255;
  for (int gap : {2, 3}) {
    cv::Mat1i labels;
    const auto blobs = label_blobs(m, cv::Mat1f(), 1, &labels);
    ASSERT_EQ(blobs.size(), 3u);
    const auto objects = group_blobs(blobs, labels, gap);
    if (gap == 2) {
      ASSERT_EQ(objects.size(), 3u);
      EXPECT_EQ(labels(5, 5), 2);
      continue;
    }
    ASSERT_EQ(objects.size(), 2u);
    EXPECT_EQ(objects[0].pixels, 15);
    EXPECT_EQ(objects[0].bbox, cv::Rect(0, 4, 7, 3));
    EXPECT_NEAR(objects[0].centroid.x(), (9 * 1.0 + 6 * 5.5) / 15, 1e-12);
    EXPECT_EQ(objects[1].pixels, 4);
    // Every pixel of A and B now holds object 1, C's object 2, the rest 0.
    EXPECT_EQ(labels(5, 1), 1);
    EXPECT_EQ(labels(5, 6), 1);
    EXPECT_EQ(labels(16, 21), 2);
    EXPECT_EQ(labels(5, 4), 0);
    EXPECT_EQ(cv::countNonZero(labels == 1), 15);
    EXPECT_EQ(cv::countNonZero(labels == 2), 4);
  }
}

TEST(Candidates, GrowStructureJoinsACutOffFragmentAndStopsAtMaxPixels) {
  // Response: an object above the threshold (label 1, cols 10-12 of row 10), a weak link (20) along
  // row 10 to col 19, and a fragment cut off at the threshold (cols 20-40, 50: above 40 but not
  // labelled, as if the detector dropped it).
  cv::Mat1f resp(30, 50, 0.f);
  cv::Mat1i labels(30, 50, 0);
  resp(cv::Rect(10, 10, 3, 1)) = 100.f;
  labels(cv::Rect(10, 10, 3, 1)) = 1;
  resp(cv::Rect(13, 10, 7, 1)) = 20.f;
  resp(cv::Rect(20, 10, 21, 1)) = 50.f;
  const cv::Rect box(10, 10, 3, 1);
  const Structure joined = grow_structure(resp, labels, 1, box, 15, 1000);
  EXPECT_EQ(joined.pixels.size(), 31u);
  EXPECT_EQ(joined.bbox, cv::Rect(10, 10, 31, 1));
  EXPECT_FLOAT_EQ(joined.peak, 100.f);
  EXPECT_FALSE(joined.truncated);
  EXPECT_EQ(joined.pixels.front(), cv::Point(10, 10));  // the object's own pixels first
  // Above the link's level the object stays alone.
  const Structure alone = grow_structure(resp, labels, 1, box, 25, 1000);
  EXPECT_EQ(alone.pixels.size(), 3u);
  EXPECT_EQ(alone.bbox, box);
  // max_pixels: the growth stops, the box covers what was found.
  const Structure cut = grow_structure(resp, labels, 1, box, 15, 8);
  EXPECT_TRUE(cut.truncated);
  EXPECT_LT(cut.pixels.size(), 31u);
  EXPECT_GE(cut.pixels.size(), 8u);
  EXPECT_LT(cut.bbox.width, 31);
  // Another label, or a box missing the object: nothing.
  EXPECT_TRUE(grow_structure(resp, labels, 2, box, 15, 1000).pixels.empty());
  EXPECT_FLOAT_EQ(peak_response(resp, labels, 1, box), 100.f);
  EXPECT_FLOAT_EQ(peak_response(resp, labels, 2, box), 0.f);
}

TEST(Candidates, TouchesBorder) {
  EXPECT_TRUE(touches_border({0, 5, 3, 3}, 20, 20));
  EXPECT_TRUE(touches_border({5, 0, 3, 3}, 20, 20));
  EXPECT_TRUE(touches_border({17, 5, 3, 3}, 20, 20));  // last column 19
  EXPECT_TRUE(touches_border({5, 17, 3, 3}, 20, 20));
  EXPECT_FALSE(touches_border({1, 1, 18, 18}, 20, 20));
}

TEST(Candidates, RingFraction) {
  // Box 3 x 3 at (5, 5), ring 1: the 5 x 5 square less the box = 16 px; row 4 (5 of them) is edge.
  EXPECT_DOUBLE_EQ(ring_fraction({5, 5, 3, 3}, 1, 20, 20, [](int r, int) { return r == 4; }), 5.0 / 16.0);
  // The box's own pixels never count.
  EXPECT_DOUBLE_EQ(ring_fraction({5, 5, 3, 3}, 1, 20, 20, [](int r, int c) { return r >= 5 && r <= 7 && c >= 5 && c <= 7; }), 0.0);
  // Clipped at the region corner: 4 x 4 - 3 x 3 = 7 px.
  int calls = 0;
  EXPECT_DOUBLE_EQ(ring_fraction({0, 0, 3, 3}, 1, 20, 20, [&](int, int) { return ++calls, true; }), 1.0);
  EXPECT_EQ(calls, 7);
  // A box covering the region: no ring.
  EXPECT_DOUBLE_EQ(ring_fraction({0, 0, 20, 20}, 2, 20, 20, [](int, int) { return true; }), 0.0);
}

TEST(Candidates, LineFreeEndOfAContrail) {
  // A trail 3 px thick along row 20 from the region's left border (x = 0) to x = 40, in a 60 x 40
  // region: its tip is the mean of the pixels within end_px = 3 of x = 40, i.e. x = 38.5 ... the
  // columns 37-40 at s >= hi - 3 (hi = 40 - mean): (37 + 38 + 39 + 40) / 4 = 38.5.
  const cv::Mat1f resp(40, 60, 1.f);
  LineParams lp;
  const auto trail = rect_pixels(0, 19, 40, 21);
  const auto t = line_free_end(trail, resp, 60, 40, lp);
  ASSERT_TRUE(t);
  EXPECT_NEAR(t->tip.x(), 38.5, 1e-9);
  EXPECT_NEAR(t->tip.y(), 20, 1e-9);
  EXPECT_NEAR(t->axis.x(), 1, 1e-9);  // from the border end to the tip
  EXPECT_FALSE(t->island);
  EXPECT_NEAR(t->length_px, std::sqrt(12.0 * (41.0 * 41.0 - 1) / 12.0), 1e-6);  // 41 columns
  EXPECT_NEAR(t->from, -20, 1e-9);
  EXPECT_NEAR(t->to, 20, 1e-9);
  // The same trail from the right border: tip at its left end.
  const auto mirrored = line_free_end(rect_pixels(19, 19, 59, 21), resp, 60, 40, lp);
  ASSERT_TRUE(mirrored);
  EXPECT_NEAR(mirrored->tip.x(), 20.5, 1e-9);
  EXPECT_NEAR(mirrored->axis.x(), -1, 1e-9);
  // A line through the region (both ends on the border): none.
  EXPECT_FALSE(line_free_end(rect_pixels(0, 19, 59, 21), resp, 60, 40, lp));
  // A compact blob: not a line.
  EXPECT_FALSE(line_free_end(rect_pixels(20, 15, 26, 21), resp, 60, 40, lp));
  // Too wide for max_width_px.
  LineParams narrow = lp;
  narrow.max_width_px = 1.5;
  EXPECT_FALSE(line_free_end(trail, resp, 60, 40, narrow));
  // Both ends free: the end with the stronger response leads.
  cv::Mat1f fading(40, 60, 1.f);
  fading(cv::Rect(8, 19, 5, 3)) = 5.f;  // the left end is sharper
  const auto island = line_free_end(rect_pixels(10, 19, 40, 21), fading, 60, 40, lp);
  ASSERT_TRUE(island);
  EXPECT_TRUE(island->island);
  EXPECT_NEAR(island->tip.x(), 11.5, 1e-9);
  EXPECT_NEAR(island->axis.x(), -1, 1e-9);
}

TEST(Candidates, LineContinuesAheadOfTheTip) {
  LineTip t;
  t.centre = {20, 20};
  t.axis = {1, 0};
  t.from = -20;
  t.to = 20;
  t.width_px = 2;
  EXPECT_TRUE(line_continues(t, {{50, 20}}, 3));
  EXPECT_TRUE(line_continues(t, {{50, 23.9}}, 3));   // within 1 + 3 px of the axis
  EXPECT_FALSE(line_continues(t, {{50, 24.5}}, 3));  // beside it
  EXPECT_FALSE(line_continues(t, {{5, 20}}, 3));     // behind the tip, on the trail
  EXPECT_FALSE(line_continues(t, {}, 3));
}

TEST(Candidates, RidgeContrastOfBrightAndDarkLines) {
  // A line along row 20 of width 2 (band: |q| <= 2, rows 18-22); sides 4-7 px away (rows 13-16,
  // 24-27). The band holds the 3 line rows (value L) and 2 sky rows (100).
  LineTip t;
  t.centre = {30, 20};
  t.axis = {1, 0};
  t.from = -20;
  t.to = 20;
  t.width_px = 2;
  for (double line : {130.0, 70.0}) {
    cv::Mat1b img(40, 60, uchar(100));
    img(cv::Rect(0, 19, 60, 3)) = static_cast<uchar>(line);
    const double expected = (3 * line + 2 * 100) / 5 - 100;
    EXPECT_NEAR(ridge_contrast(img, 1.0, t), expected, 1e-9) << line;  // +18 bright, -18 dark
    // 16-bit counts: the same times the scale.
    cv::Mat img16;
    img.convertTo(img16, CV_16U, 10.0);
    EXPECT_NEAR(ridge_contrast(img16, 0.1, t), expected, 1e-9);
    cv::Mat img32;
    img.convertTo(img32, CV_32F);
    EXPECT_NEAR(ridge_contrast(img32, 1.0, t), expected, 1e-9);
  }
  // Only one side differs: the smaller difference counts.
  cv::Mat1b one(40, 60, uchar(100));
  one(cv::Rect(0, 19, 60, 3)) = 130;
  one(cv::Rect(0, 23, 60, 10)) = 125;
  EXPECT_LT(ridge_contrast(one, 1.0, t), 0);
  // A line at the top of the image: one side has no pixel.
  t.centre = {30, 1};
  EXPECT_TRUE(std::isnan(ridge_contrast(one, 1.0, t)));
}
