#include "frame_handover.hpp"

namespace dsaa::projector {

void SceneSource::set(render::Scene s, double sim_time_s, int64_t sample_time_ns) {
  std::lock_guard<std::mutex> lock(m_);
  snap_.scene = std::move(s);
  snap_.sim_time_s = sim_time_s;
  snap_.sample_time_ns = sample_time_ns;
}

SceneSource::Snapshot SceneSource::get() const {
  std::lock_guard<std::mutex> lock(m_);
  return snap_;
}

FrameHandOver::FrameHandOver(double period_s, const core::Clock& mono) : mono_(mono), pacer_(period_s) {}

void FrameHandOver::put(std::shared_ptr<const Rendered> r) {
  std::lock_guard<std::mutex> lock(m_);
  latest_ = std::move(r);
  cv_.notify_all();
}

std::shared_ptr<const Rendered> FrameHandOver::take(std::chrono::nanoseconds max_wait, bool& repeat) {
  std::unique_lock<std::mutex> lock(m_);
  last_take_ns_ = mono_.now_ns();
  cv_.wait_for(lock, max_wait, [&] { return stop_ || (latest_ && latest_->render_index != served_index_); });
  repeat = false;
  if (!latest_) return nullptr;
  repeat = latest_->render_index == served_index_;
  served_index_ = latest_->render_index;
  cv_.notify_all();  // the render thread schedules the next frame
  return latest_;
}

bool FrameHandOver::wait_for_next() {
  std::unique_lock<std::mutex> lock(m_);
  cv_.wait(lock, [&] { return stop_ || (latest_ && latest_->render_index == served_index_); });
  if (stop_) return false;
  const int64_t start_ns = pacer_.start_ns(last_take_ns_);
  const int64_t now = mono_.now_ns();
  if (start_ns > now) cv_.wait_for(lock, std::chrono::nanoseconds(start_ns - now), [&] { return stop_; });
  return !stop_;
}

void FrameHandOver::stop() {
  std::lock_guard<std::mutex> lock(m_);
  stop_ = true;
  cv_.notify_all();
}

bool FrameHandOver::stopped() const {
  std::lock_guard<std::mutex> lock(m_);
  return stop_;
}

}  // namespace dsaa::projector
