// The scene projector's render pacing: when a camera's next frame starts rendering.
#include <gtest/gtest.h>

#include <stdexcept>

#include "projection.hpp"

using dsaa::projector::RenderPacer;

TEST(RenderPacer, StartsTheTypicalRecentRenderBeforeTheFrameIsDue) {
  RenderPacer p(0.1);  // 10 Hz
  // No render timed yet: start as soon as a frame is taken.
  EXPECT_EQ(p.lead_ns(), 100'000'000);
  EXPECT_EQ(p.start_ns(5'000'000'000), 5'000'000'000);
  p.rendered(8'000'000);
  p.rendered(60'000'000);
  p.rendered(12'000'000);
  // 1.25 x the median 12 ms + 2 ms before the frame due 100 ms after the last one was taken;
  // the one slow render does not move it.
  EXPECT_EQ(p.lead_ns(), 17'000'000);
  EXPECT_EQ(p.start_ns(5'000'000'000), 5'083'000'000);
  // Only the last 20 count.
  for (int i = 0; i < 20; ++i) p.rendered(4'000'000);
  EXPECT_EQ(p.lead_ns(), 7'000'000);
  // Renders longer than the period: start at once.
  for (int i = 0; i < 11; ++i) p.rendered(150'000'000);
  EXPECT_EQ(p.lead_ns(), 100'000'000);
}

TEST(RenderPacer, RejectsABadPeriod) {
  EXPECT_THROW(RenderPacer(0.0), std::invalid_argument);
  EXPECT_THROW(RenderPacer(-1.0), std::invalid_argument);
}
