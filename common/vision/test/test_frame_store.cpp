#include <gtest/gtest.h>

#include "dsaa/vision/frame_store.hpp"

using namespace dsaa::vision;

TEST(FrameStore, NearestWithinAge) {
  FrameStore s(3);
  for (int64_t t : {300, 100, 200, 400}) s.push({t * 1000000, cv::Mat(2, 2, CV_8UC1, cv::Scalar(double(t / 100))), 0.0});
  EXPECT_EQ(s.size(), 3u);  // 100 ms dropped: the oldest
  auto f = s.nearest(260000000, 100000000);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->sample_time_ns, 300000000);  // 40 ms away beats 200 ms at 60 ms
  EXPECT_EQ(f->image.at<uchar>(0, 0), 3);
  EXPECT_FALSE(s.nearest(100000000, 50000000).has_value());  // 100 ms is gone, 200 ms too far
  EXPECT_TRUE(s.nearest(100000000, 100000000).has_value());  // 200 ms at exactly the age
  EXPECT_FALSE(s.nearest(900000000, 100000000).has_value());
  EXPECT_FALSE(FrameStore().nearest(0, 1000).has_value());
}
