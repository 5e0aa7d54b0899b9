// assess_link: a link is healthy while it streams complete frames; a device that answers but
// delivers only incomplete frames (packet loss without resend) or none is degraded, with a
// message that says how long and how many.
#include <gtest/gtest.h>

#include "dsaa/gige/capture_client.hpp"

using namespace dsaa::gige;

namespace {
constexpr int64_t kS = 1'000'000'000;

CaptureStats streaming(int64_t since_ns) {
  CaptureStats s;
  s.link = LinkState::Streaming;
  s.streaming_since_ns = since_ns;
  return s;
}
}  // namespace

TEST(LinkAssessment, CompleteFramesWithinTheLimitAreHealthy) {
  CaptureStats s = streaming(10 * kS);
  s.last_frame_ns = 20 * kS;
  const auto a = assess_link(s, 20 * kS + kS / 2, 0.5);
  EXPECT_TRUE(a.healthy);
  EXPECT_EQ(a.message, "");
}

TEST(LinkAssessment, OnlyIncompleteFramesForLongerThanTheLimitIsDegraded) {
  CaptureStats s = streaming(10 * kS);
  s.last_frame_ns = 20 * kS;
  s.incomplete_since_frame = 6;
  const auto a = assess_link(s, 20 * kS + 620'000'000, 0.5);
  EXPECT_FALSE(a.healthy);
  EXPECT_EQ(a.message, "no complete frame for 0.62 s (6 incomplete)");
}

TEST(LinkAssessment, ANewStreamHasItsLimitToDeliverAFirstFrame) {
  // A reconnect restarts the clock: the frame before the loss does not count against it.
  CaptureStats s = streaming(30 * kS);
  s.last_frame_ns = 20 * kS;
  EXPECT_TRUE(assess_link(s, 30 * kS + kS / 4, 0.5).healthy);
  const auto a = assess_link(s, 31 * kS, 0.5);
  EXPECT_FALSE(a.healthy);
  EXPECT_EQ(a.message, "no complete frame for 1.00 s (0 incomplete, none since the stream started)");
}

TEST(LinkAssessment, ALostOrDisconnectedDeviceIsDegradedWithItsReason) {
  CaptureStats s;
  s.link = LinkState::Lost;
  s.last_error = "device control lost";
  s.last_frame_ns = 20 * kS;
  const auto a = assess_link(s, 20 * kS, 0.5);
  EXPECT_FALSE(a.healthy);
  EXPECT_EQ(a.message, "link lost: device control lost");
  s.link = LinkState::Disconnected;
  EXPECT_EQ(assess_link(s, 20 * kS, 0.5).message, "link disconnected: device control lost");
}

TEST(LinkAssessment, AStaleLimitShorterThanOneAndAHalfFramePeriodsIsRefused) {
  CaptureConfig c;
  c.device = "127.0.0.1";
  c.frame_rate_hz = 10;
  c.stale_frame_s = 0.1;
  EXPECT_THROW(validate(c), GigeError);
  c.stale_frame_s = 0.15;
  EXPECT_NO_THROW(validate(c));
}
