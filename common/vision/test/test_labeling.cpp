// 8-connected labeling, weighted centroids and the merge of nearby fragments.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <set>
#include <tuple>

#include "dsaa/vision/labeling.hpp"

using namespace dsaa::vision;

TEST(Labeling, EightConnectedDiagonalIsOneBlob) {
  cv::Mat1b m(10, 10, uchar(0));
  m(0, 0) = m(1, 1) = m(2, 2) = 255;  // diagonal chain: one 8-connected component
  m(7, 7) = m(7, 8) = 255;
  const auto blobs = label_blobs(m, cv::Mat1f(), 1);
  ASSERT_EQ(blobs.size(), 2u);
  EXPECT_EQ(blobs[0].pixels, 3);
  EXPECT_EQ(blobs[1].pixels, 2);
  EXPECT_DOUBLE_EQ(blobs[0].centroid.x(), 1.0);
  EXPECT_DOUBLE_EQ(blobs[1].centroid.x(), 7.5);
  EXPECT_DOUBLE_EQ(blobs[0].extent_px(), 3);
  EXPECT_EQ(label_blobs(m, cv::Mat1f(), 3).size(), 1u);  // min_pixels drops the pair
}

TEST(Labeling, ResponseWeightedCentroid) {
  // Pixels (row 4, cols 2 and 3) with weights 1 and 3: u = (2*1 + 3*3) / 4 = 2.75.
  cv::Mat1b m(6, 6, uchar(0));
  cv::Mat1f r(6, 6, 0.f);
  m(4, 2) = m(4, 3) = 255;
  r(4, 2) = 1.f;
  r(4, 3) = 3.f;
  const auto blobs = label_blobs(m, r, 1);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_DOUBLE_EQ(blobs[0].centroid.x(), 2.75);
  EXPECT_DOUBLE_EQ(blobs[0].centroid.y(), 4.0);
  EXPECT_DOUBLE_EQ(blobs[0].weight, 4.0);
}

TEST(Labeling, GapAndGather) {
  EXPECT_EQ(box_gap({0, 0, 2, 2}, {4, 0, 1, 1}), 2);
  EXPECT_EQ(box_gap({0, 0, 2, 2}, {2, 2, 1, 1}), 0);   // diagonal neighbours touch
  EXPECT_EQ(box_gap({0, 0, 2, 2}, {1, 1, 5, 5}), 0);   // overlap
  std::vector<Blob> blobs(4);
  blobs[0] = {10, {0, 0, 4, 4}, {1.5, 1.5}, 10};
  blobs[1] = {5, {6, 0, 2, 2}, {6.5, 0.5}, 5};   // 2 px right of blob 0
  blobs[2] = {4, {10, 0, 2, 2}, {10.5, 0.5}, 4}; // 2 px right of blob 1: merged transitively
  blobs[3] = {8, {40, 40, 3, 3}, {41, 41}, 8};   // far away
  std::vector<Blob> others;
  const Blob c = gather_largest(blobs, 3, others);
  EXPECT_EQ(c.pixels, 19);
  EXPECT_EQ(c.bbox, cv::Rect(0, 0, 12, 4));
  EXPECT_NEAR(c.centroid.x(), (1.5 * 10 + 6.5 * 5 + 10.5 * 4) / 19, 1e-12);
  ASSERT_EQ(others.size(), 1u);
  EXPECT_EQ(others[0].pixels, 8);
}

TEST(Labeling, MatchesOpenCvOnRandomMasks) {
  // The run-based labeling against cv::connectedComponentsWithStats (8-connected) on random
  // masks of several densities: same blob count, sizes and boxes.
  cv::RNG rng(99);
  for (int trial = 0; trial < 30; ++trial) {
    cv::Mat1f u(60, 90);
    rng.fill(u, cv::RNG::UNIFORM, 0.0, 1.0);
    const double density = 0.05 + 0.02 * trial;
    cv::Mat1b m = u < density;
    const auto blobs = label_blobs(m, cv::Mat1f(), 1);
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(m, labels, stats, centroids, 8, CV_32S);
    ASSERT_EQ(static_cast<int>(blobs.size()), n - 1) << "density " << density;
    std::multiset<std::tuple<int, int, int, int, int>> a, b;
    for (const Blob& bl : blobs) a.insert({bl.pixels, bl.bbox.x, bl.bbox.y, bl.bbox.width, bl.bbox.height});
    for (int i = 1; i < n; ++i)
      b.insert({stats.at<int>(i, cv::CC_STAT_AREA), stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT)});
    EXPECT_EQ(a, b) << "density " << density;
  }
}

TEST(Labeling, LabelMapHoldsEachBlobsIndex) {
  // Blobs of 3 and 2 pixels and a single pixel dropped by min_pixels = 2: the map holds the
  // 1-based index in the result (largest first), 0 elsewhere; without it the result is the same.
  cv::Mat1b m(10, 10, uchar(0));
  m(8, 0) = m(8, 1) = 255;
  m(0, 0) = m(1, 1) = m(2, 2) = 255;
  m(5, 7) = 255;
  cv::Mat1i labels;
  const auto blobs = label_blobs(m, cv::Mat1f(), 2, &labels);
  ASSERT_EQ(blobs.size(), 2u);
  ASSERT_EQ(labels.size(), m.size());
  EXPECT_EQ(labels(1, 1), 1);
  EXPECT_EQ(labels(8, 1), 2);
  EXPECT_EQ(labels(5, 7), 0);
  EXPECT_EQ(cv::countNonZero(labels), 5);
  const auto plain = label_blobs(m, cv::Mat1f(), 2);
  ASSERT_EQ(plain.size(), blobs.size());
  for (std::size_t i = 0; i < blobs.size(); ++i) EXPECT_EQ(plain[i].bbox, blobs[i].bbox);
  // On random masks every blob's pixels carry its index.
  cv::RNG rng(5);
  cv::Mat1f u(40, 50);
  rng.fill(u, cv::RNG::UNIFORM, 0.0, 1.0);
  const cv::Mat1b r = u < 0.3;
  const auto many = label_blobs(r, cv::Mat1f(), 3, &labels);
  for (std::size_t i = 0; i < many.size(); ++i)
    EXPECT_EQ(cv::countNonZero(labels == static_cast<int>(i) + 1), many[i].pixels) << i;
}
