#include <gtest/gtest.h>

#include "dsaa/core/log_limiter.hpp"

using dsaa::core::LogLimiter;

namespace {
constexpr int64_t kSecond = 1000000000;
}

TEST(LogLimiter, BurstThenRateAndTheCountsOfWhatWasHeldBack) {
  LogLimiter lim(1.0, 3.0);
  int logged = 0;
  for (int i = 0; i < 3; ++i) {
    auto r = lim.admit(0, "a");
    ASSERT_TRUE(r);
    EXPECT_EQ(*r, "");
    ++logged;
  }
  // A flood within the same instant: all held back, counted by kind.
  for (int i = 0; i < 1000; ++i) EXPECT_FALSE(lim.admit(i, i % 4 == 0 ? "b" : "a"));
  EXPECT_EQ(lim.held_back(), 1000u);
  // One second later one token is back: that line carries the summary.
  auto r = lim.admit(kSecond + 999, "a");
  ASSERT_TRUE(r);
  EXPECT_EQ(*r, "1000 more not logged in the last 1.0 s: a 750, b 250");
  EXPECT_EQ(lim.held_back(), 0u);
  EXPECT_FALSE(lim.admit(kSecond + 1000, "a"));
  EXPECT_EQ(lim.flush(kSecond + kSecond / 2), "1 more not logged in the last 0.5 s: a 1");
  EXPECT_EQ(lim.flush(3 * kSecond), "");  // nothing left to report
}

TEST(LogLimiter, AFloodOfMillionsCostsBurstPlusRateTimesDurationLines) {
  LogLimiter lim(1.0, 20.0);
  int logged = 0;
  // 2.6 million events over 0.7 s (the radar sync-word flood of issue 14).
  const int n = 2600000;
  for (int i = 0; i < n; ++i)
    if (lim.admit(static_cast<int64_t>(0.7 * kSecond * i / n), "header_checksum")) ++logged;
  EXPECT_EQ(logged, 20);
  EXPECT_EQ(lim.held_back(), static_cast<uint64_t>(n - 20));
}

TEST(LogLimiter, TheBucketRefillsButNeverAboveTheBurstNorOnAClockStepBack) {
  LogLimiter lim(2.0, 2.0);
  EXPECT_TRUE(lim.admit(0, "a"));
  EXPECT_TRUE(lim.admit(0, "a"));
  EXPECT_FALSE(lim.admit(0, "a"));
  // An hour of silence refills only up to the burst.
  EXPECT_TRUE(lim.admit(3600 * kSecond, "a"));
  EXPECT_TRUE(lim.admit(3600 * kSecond, "a"));
  EXPECT_FALSE(lim.admit(3600 * kSecond, "a"));
  // The clock steps back: no refill from it.
  EXPECT_FALSE(lim.admit(0, "a"));
  EXPECT_TRUE(lim.admit(3600 * kSecond + kSecond / 2, "a"));  // 0.5 s at 2 Hz: one line
}

TEST(LogLimiter, RefusesSettingsThatWouldLogNothing) {
  EXPECT_THROW(LogLimiter(0.0, 5.0), std::invalid_argument);
  EXPECT_THROW(LogLimiter(1.0, 0.5), std::invalid_argument);
}
