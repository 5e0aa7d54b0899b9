#include <gtest/gtest.h>

#include "dsaa/vision/frame_store.hpp"

using namespace dsaa::vision;

namespace {
Frame frame(int64_t t_ms) { return {t_ms * 1000000, cv::Mat(2, 2, CV_8UC1, cv::Scalar(double(t_ms / 100 % 256))), 0.0}; }
}  // namespace

TEST(FrameStore, NearestWithinAge) {
  FrameStore s(3);
  for (int64_t t : {100, 300, 200, 400}) s.push(frame(t));
  EXPECT_EQ(s.size(), 3u);  // 100 ms dropped: the earliest received
  auto f = s.nearest(260000000, 100000000);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->sample_time_ns, 300000000);  // 40 ms away beats 200 ms at 60 ms
  EXPECT_EQ(f->image.at<uchar>(0, 0), 3);
  EXPECT_FALSE(s.nearest(100000000, 50000000).has_value());  // 100 ms is gone, 200 ms too far
  EXPECT_TRUE(s.nearest(100000000, 100000000).has_value());  // 200 ms at exactly the age
  EXPECT_FALSE(s.nearest(900000000, 100000000).has_value());
  EXPECT_FALSE(FrameStore().nearest(0, 1000).has_value());
}

TEST(FrameStore, OutOfOrderArrivalIsFoundAndEvictedByArrival) {
  FrameStore s(3);
  for (int64_t t : {300, 100, 200, 400}) s.push(frame(t));  // 300 arrived first: it goes
  EXPECT_FALSE(s.nearest(300000000, 50000000).has_value());
  EXPECT_EQ(s.nearest(120000000, 50000000)->sample_time_ns, 100000000);
}

TEST(FrameStore, ClockJumpBackDoesNotBlockNewFrames) {
  // A simulated camera stamps wall time (~1.8e9 s) until the scenario clock starts, then
  // scenario time from 0: the wall-clock frames must age out, not block every new frame.
  FrameStore s(4);
  for (int i = 0; i < 4; ++i) s.push(frame(1797187107000LL + 100 * i));
  for (int64_t t = 0; t <= 1000; t += 100) s.push(frame(t));
  EXPECT_EQ(s.size(), 4u);
  const auto f = s.nearest(970000000, 250000000);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->sample_time_ns, 1000000000);
}
