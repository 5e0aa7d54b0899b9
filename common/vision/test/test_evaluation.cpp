// Outcome scoring, empty-sky cue placement and the label reader.
#include <gtest/gtest.h>

#include <cstdio>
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
