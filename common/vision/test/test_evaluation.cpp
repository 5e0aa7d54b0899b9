// Outcome scoring, empty-sky cue placement and the label reader.
#include <gtest/gtest.h>

#include <cstdio>
#include <cmath>
#include <fstream>

#include "dsaa/vision/evaluation.hpp"

using namespace dsaa::vision;

TEST(Evaluation, ScoreFollowsTable61) {
  const Box box{100, 50, 20, 10};
  Detection d;
  d.status = DetectionStatus::Detected;
  d.centroid_px = {122.5, 55};  // 2.5 px right of the box: inside the 3 px growth
  EXPECT_EQ(score(d, box), Outcome::Correct);
  d.centroid_px = {123.5, 55};
  EXPECT_EQ(score(d, box), Outcome::FalseAlarm);
  EXPECT_EQ(score(d, std::nullopt), Outcome::FalseAlarm);
  d.status = DetectionStatus::ExtentTooLarge;
  EXPECT_EQ(score(d, box), Outcome::Missed);
  EXPECT_EQ(score(d, std::nullopt), Outcome::CorrectRejection);
}

TEST(Evaluation, EmptyCueWindowAvoidsTheBox) {
  std::mt19937_64 rng(3);
  const Box box{300, 250, 20, 16};
  for (int i = 0; i < 200; ++i) {
    const auto c = empty_sky_cue(box, 640, 512, 150, 100, 10, rng);
    ASSERT_TRUE(c);
    const bool clear = c->x() + 75 < 290 || c->x() - 75 > 330 || c->y() + 50 < 240 || c->y() - 50 > 276;
    EXPECT_TRUE(clear) << c->transpose();
    EXPECT_GE(c->x(), 75);
    EXPECT_LE(c->x(), 640 - 75);
  }
  // A box filling the image leaves no empty sky.
  EXPECT_FALSE(empty_sky_cue({0, 0, 640, 512}, 640, 512, 150, 100, 10, rng).has_value());
}

TEST(Evaluation, TallyStatistics) {
  Tally t;
  t.correct = 3;
  t.err_sum = 1 + 2 + 3;
  t.err_sq_sum = 1 + 4 + 9;
  EXPECT_DOUBLE_EQ(t.mean_err(), 2.0);
  EXPECT_DOUBLE_EQ(t.std_err(), 1.0);  // sample standard deviation of {1, 2, 3}
}

TEST(Evaluation, ReadsSharedLabels) {
  const auto boxes = read_box_csv(std::string(DSAA_SHARED_DATA) + "/real_aircraft/V_AIRPLANE_022.csv");
  ASSERT_EQ(boxes.size(), 311u);  // manifest.csv: 311 frames
  ASSERT_TRUE(boxes[0]);
  EXPECT_GT(boxes[0]->w, 0);
  const std::string bad = testing::TempDir() + "/bad_labels.csv";
  std::ofstream(bad) << "frame,x,y,w,h,present\n0,1,2,3,4,1\n1,abc,2,3,4,1\n";
  try {
    read_box_csv(bad);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
  std::remove(bad.c_str());
}

TEST(Evaluation, CueRegionIsSizedByTheSigma) {
  const CameraModel cam = CameraModel::from_fov(640, 512, 0.42, 0.34);
  DetectorParams p;
  p.region.mode = RegionMode::Covariance;
  const Eigen::Vector2d uv(320, 256);
  const Cue c15 = evaluation_cue(p, cam, uv, 15);
  const Cue c40 = evaluation_cue(p, cam, uv, 40);
  const Window expected = search_region(p.region, p.window, uv, Eigen::Matrix2d::Identity() * 225.0, std::nan(""),
                                        cam.intrinsics().fx, 640, 512);
  EXPECT_EQ(c15.region.x, expected.x);
  EXPECT_EQ(c15.region.width, expected.width);
  EXPECT_EQ(c15.region.height, expected.height);
  EXPECT_NEAR(c40.region.width - c15.region.width, 2 * 3 * 25, 1);  // 3 sigma per side
  EXPECT_TRUE(std::isnan(c15.range_m));
  EXPECT_DOUBLE_EQ(c15.cov_px(0, 0), 225.0);  // the Mahalanobis choice
  EXPECT_DOUBLE_EQ(c15.cov_px(0, 1), 0.0);
  EXPECT_EQ(c15.uv, uv);
  // The thesis window: 150 x 100 whatever the sigma, no covariance (largest / strongest edge).
  p.region.mode = RegionMode::ThesisWindow;
  const Cue t = evaluation_cue(p, cam, uv, 40);
  EXPECT_EQ(t.region.width, 150);
  EXPECT_EQ(t.region.height, 100);
  EXPECT_FALSE(t.cov_px.allFinite());
}

TEST(Evaluation, EmptyCueRegionStaysClearOfTheBox) {
  const CameraModel cam = CameraModel::from_fov(640, 512, 0.42, 0.34);
  DetectorParams p;
  p.region.mode = RegionMode::Covariance;
  const Box box{300, 250, 20, 16};
  std::mt19937_64 rng(3);
  for (double sigma : {15.0, 40.0}) {
    const Cue nominal = evaluation_cue(p, cam, {320, 256}, sigma);
    for (int i = 0; i < 200; ++i) {
      const auto c = empty_evaluation_cue(p, cam, box, sigma, 10, rng);
      ASSERT_TRUE(c);
      const Window& r = c->region;
      const bool clear = r.x + r.width - 0.5 < box.x - 10 || r.x - 0.5 > box.x + box.w + 10 ||
                         r.y + r.height - 0.5 < box.y - 10 || r.y - 0.5 > box.y + box.h + 10;
      EXPECT_TRUE(clear) << sigma << ": " << r.x << " " << r.y << " " << r.width << " " << r.height;
      EXPECT_DOUBLE_EQ(c->cov_px(1, 1), sigma * sigma);
      // Drawn where the whole region fits: the sigma's nominal size.
      EXPECT_EQ(r.width, nominal.region.width);
      EXPECT_EQ(r.height, nominal.region.height);
    }
  }
  // A box filling the image leaves no clear region.
  EXPECT_FALSE(empty_evaluation_cue(p, cam, {0, 0, 640, 512}, 15, 10, rng).has_value());
  // The thesis window follows empty_sky_cue's law.
  p.region.mode = RegionMode::ThesisWindow;
  const auto t = empty_evaluation_cue(p, cam, box, 15, 10, rng);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->region.width, 150);
}
