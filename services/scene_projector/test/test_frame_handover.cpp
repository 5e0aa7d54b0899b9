// The frame hand-over between a camera's render thread and its device thread: the device gets
// each render once, a repeat only when no new render came within its wait, the render thread
// renders the next frame only after the device took the newest one, and stop() ends both.
#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <thread>

#include "frame_handover.hpp"

using namespace dsaa;
using namespace std::chrono_literals;
using projector::FrameHandOver;
using projector::Rendered;

namespace {
std::shared_ptr<const Rendered> frame(uint64_t index, int64_t scene_ns) {
  auto r = std::make_shared<Rendered>();
  r->render_index = index;
  r->scene_time_ns = scene_ns;
  return r;
}

// Frame 0 put and not yet taken: the render thread's wait for the next frame, checked to be
// still waiting after `still_waiting`.
std::future<bool> render_thread_waiting(FrameHandOver& h, std::chrono::milliseconds still_waiting) {
  h.put(frame(0, 0));
  auto next = std::async(std::launch::async, [&h] { return h.wait_for_next(); });
  EXPECT_EQ(next.wait_for(still_waiting), std::future_status::timeout);
  return next;
}
}  // namespace

TEST(FrameHandOver, EachRenderIsServedOnceThenRepeatedOnlyWhenNoNewOneCame) {
  core::MonotonicClock mono;
  FrameHandOver h(0.1, mono);
  bool repeat = true;
  EXPECT_EQ(h.take(1ms, repeat), nullptr);  // nothing rendered yet
  EXPECT_FALSE(repeat);
  h.put(frame(0, 0));
  auto f = h.take(1s, repeat);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->render_index, 0u);
  EXPECT_FALSE(repeat);
  f = h.take(5ms, repeat);  // no new render within the wait: the same frame again
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->render_index, 0u);
  EXPECT_TRUE(repeat);
  h.put(frame(1, 20'000'000));
  f = h.take(1s, repeat);
  EXPECT_EQ(f->render_index, 1u);
  EXPECT_EQ(f->scene_time_ns, 20'000'000);
  EXPECT_FALSE(repeat);
}

TEST(FrameHandOver, TheDeviceWaitsForTheRenderThreadsNextFrame) {
  core::MonotonicClock mono;
  FrameHandOver h(0.05, mono);
  h.put(frame(0, 0));
  std::atomic<int> rendered{0};
  std::thread render([&] {
    for (uint64_t i = 1; i <= 5 && h.wait_for_next(); ++i) {
      h.put(frame(i, static_cast<int64_t>(i)));
      h.rendered(1'000'000);
      ++rendered;
    }
  });
  // The device takes frames 0..5 in order, each new (the render thread renders the next one only
  // once the newest was taken); a loaded box may delay a render past a wait, so repeats are
  // skipped rather than failed, but an index never goes back and none is skipped.
  uint64_t expect = 0;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (expect <= 5 && std::chrono::steady_clock::now() < deadline) {
    bool repeat = false;
    const auto f = h.take(500ms, repeat);
    ASSERT_NE(f, nullptr);
    if (repeat) {
      EXPECT_EQ(f->render_index + 1, expect);
      continue;
    }
    EXPECT_EQ(f->render_index, expect);
    ++expect;
  }
  EXPECT_EQ(expect, 6u);
  render.join();
  EXPECT_EQ(rendered.load(), 5);
}

TEST(FrameHandOver, TheRenderThreadDoesNotRenderAheadOfTheDevice) {
  core::MonotonicClock mono;
  FrameHandOver h(0.05, mono);
  auto next = render_thread_waiting(h, 100ms);  // frame 0 has not been taken: it keeps waiting
  bool repeat = false;
  ASSERT_NE(h.take(1s, repeat), nullptr);
  ASSERT_EQ(next.wait_for(10s), std::future_status::ready);
  EXPECT_TRUE(next.get());
}

TEST(FrameHandOver, StopEndsTheRenderThreadsWait) {
  core::MonotonicClock mono;
  FrameHandOver h(0.05, mono);
  auto next = render_thread_waiting(h, 50ms);
  h.stop();
  ASSERT_EQ(next.wait_for(10s), std::future_status::ready);
  EXPECT_FALSE(next.get());
  EXPECT_TRUE(h.stopped());
  EXPECT_FALSE(h.wait_for_next());
}

TEST(SceneSource, GivesTheDefaultSceneUntilATruthIsSet) {
  render::Scene initial;
  initial.pose.height_agl_m = 1234;
  projector::SceneSource s(initial);
  auto snap = s.get();
  EXPECT_EQ(snap.sample_time_ns, 0);
  EXPECT_DOUBLE_EQ(snap.scene.pose.height_agl_m, 1234);
  render::Scene later;
  later.pose.height_agl_m = 500;
  s.set(later, 2.5, 2'500'000'000);
  snap = s.get();
  EXPECT_EQ(snap.sample_time_ns, 2'500'000'000);
  EXPECT_DOUBLE_EQ(snap.sim_time_s, 2.5);
  EXPECT_DOUBLE_EQ(snap.scene.pose.height_agl_m, 500);
}
