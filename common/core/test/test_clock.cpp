#include <gtest/gtest.h>

#include <thread>

#include "dsaa/core/clock.hpp"

using namespace dsaa::core;

TEST(Clock, SimulatedAdvancesOnlyWhenTold) {
  SimulatedClock c(100);
  EXPECT_EQ(c.now_ns(), 100);
  c.advance(50);
  EXPECT_EQ(c.now_ns(), 150);
  c.set(10);
  EXPECT_EQ(c.now_ns(), 10);
}

TEST(Clock, SystemIsEpochAndMonotonicIncreases) {
  SystemClock s;
  EXPECT_GT(s.now_ns(), 1600000000LL * 1000000000LL);  // after Sept 2020
  MonotonicClock m;
  const auto a = m.now_ns();
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_GE(m.now_ns() - a, 2000000);
}

TEST(Clock, ReplayFollowsReferenceAtRate) {
  SimulatedClock ref(1000);
  ReplayClock r(ref, 5000, 2.0);
  EXPECT_EQ(r.now_ns(), 5000);
  ref.advance(100);
  EXPECT_EQ(r.now_ns(), 5200);
  r.pause();
  ref.advance(100);
  EXPECT_EQ(r.now_ns(), 5200);
  r.resume();
  ref.advance(10);
  EXPECT_EQ(r.now_ns(), 5220);
  r.set_rate(0.5);
  ref.advance(100);
  EXPECT_EQ(r.now_ns(), 5270);
  r.seek(0);
  EXPECT_EQ(r.now_ns(), 0);
  EXPECT_THROW(r.set_rate(0), std::invalid_argument);
}
