#include "dsaa/gige/timestamp_mapper.hpp"

#include <gtest/gtest.h>

using namespace dsaa::gige;

TEST(TimestampMapper, SynchronizedClockIsIdentity) {
  TimestampMapper m(DeviceClock::Synchronized);
  EXPECT_EQ(m.update(1'000'000, 5'000'000), 1'000'000);
  EXPECT_EQ(m.map(42), 42);
}

// Device clock 10 s behind the host; transit delays 3, 1, 2 ms: the estimate is the smallest
// host - device difference seen, 10.001 s, and maps every stamp with it.
TEST(TimestampMapper, FreeRunningTakesTheMinimumTransit) {
  TimestampMapper m(DeviceClock::FreeRunning, 8);
  const int64_t off = 10'000'000'000;
  EXPECT_EQ(m.update(100'000'000, 100'000'000 + off + 3'000'000), 100'000'000 + off + 3'000'000);
  EXPECT_EQ(m.update(200'000'000, 200'000'000 + off + 1'000'000), 200'000'000 + off + 1'000'000);
  EXPECT_EQ(m.update(300'000'000, 300'000'000 + off + 2'000'000), 300'000'000 + off + 1'000'000);
  EXPECT_EQ(m.offset_ns(), off + 1'000'000);
  EXPECT_EQ(m.map(400'000'000), 400'000'000 + off + 1'000'000);
}

TEST(TimestampMapper, WindowForgetsOldSamples) {
  TimestampMapper m(DeviceClock::FreeRunning, 2);
  m.update(1, 11);   // diff 10
  m.update(2, 22);   // diff 20
  m.update(3, 33);   // diff 30; the 10 leaves the window
  EXPECT_EQ(m.offset_ns(), 20);
}

TEST(TimestampMapper, DeviceClockGoingBackwardsRestarts) {
  TimestampMapper m(DeviceClock::FreeRunning, 8);
  m.update(1'000, 2'000);     // diff 1000
  m.update(500, 100'500);     // device restarted: only diff 100000 counts now
  EXPECT_EQ(m.offset_ns(), 100'000);
  m.reset();
  EXPECT_FALSE(m.has_estimate());
}
