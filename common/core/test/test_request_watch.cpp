#include "dsaa/core/request_watch.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

using dsaa::core::RequestWatch;

namespace {
constexpr int64_t kMs = 1'000'000;
}

TEST(RequestWatch, AnsweredRequestsAreForgottenUnansweredOnesCountedOnce) {
  RequestWatch w(2000 * kMs);
  w.requested(1, 0);
  w.requested(2, 200 * kMs);
  w.answered(1, 300 * kMs);
  EXPECT_EQ(w.outstanding(), 1u);
  EXPECT_EQ(w.expire(1999 * kMs), 0u);
  EXPECT_EQ(w.expire(2200 * kMs), 1u);  // request 2, once
  EXPECT_EQ(w.expire(9000 * kMs), 0u);
  EXPECT_EQ(w.unanswered(), 1u);
  EXPECT_EQ(w.answered_count(), 1u);
  EXPECT_EQ(w.outstanding(), 0u);
  w.answered(2, 9100 * kMs);  // late: the peer is alive, nothing double-counted
  EXPECT_EQ(w.unanswered(), 1u);
}

TEST(RequestWatch, SilentWhenARequestWaitedTheTimeoutWithNoAnswerAtAll) {
  RequestWatch w(2000 * kMs);
  EXPECT_FALSE(w.silent(0));
  // 5 Hz requests, answers stop after t = 1 s (the peer died).
  for (int k = 0; k <= 25; ++k) {
    const int64_t t = k * 200 * kMs;
    w.requested(static_cast<uint64_t>(k), t);
    if (t <= 1000 * kMs) w.answered(static_cast<uint64_t>(k), t + 50 * kMs);
    w.expire(t);
    // The first request after the last answer is at 1.2 s: silent from 3.2 s.
    EXPECT_EQ(w.silent(t), t >= 3200 * kMs) << t;
  }
  EXPECT_EQ(w.unanswered(), 10u);  // 1.2 .. 3.0 s: the ones 2 s old at 5.0 s
  w.answered(25, 5100 * kMs);  // back
  EXPECT_FALSE(w.silent(5100 * kMs));
  // Unknown ids prove the peer alive as well; a full table counts its oldest unanswered.
  RequestWatch small(1000 * kMs, 3);
  for (uint64_t i = 1; i <= 5; ++i) small.requested(i, 0);
  EXPECT_EQ(small.outstanding(), 3u);
  EXPECT_EQ(small.unanswered(), 2u);
  EXPECT_THROW(RequestWatch(0), std::invalid_argument);
  EXPECT_THROW(RequestWatch(1, 0), std::invalid_argument);
}
