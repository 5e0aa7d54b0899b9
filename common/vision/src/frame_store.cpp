#include "dsaa/vision/frame_store.hpp"

#include <algorithm>
#include <cstdlib>

namespace dsaa::vision {

void FrameStore::push(Frame f) {
  // The store holds the last `capacity_` frames *received*. Evicting by sample time instead
  // would keep frames stamped far ahead forever (a camera whose clock jumps back, or a
  // simulated camera that stamps wall time before the scenario clock starts) and drop every
  // newer frame at once: the eo_detection service then found no fresh frame for any request.
  std::lock_guard<std::mutex> l(m_);
  frames_.push_back(std::move(f));
  while (frames_.size() > capacity_) frames_.pop_front();
}

std::optional<Frame> FrameStore::nearest(int64_t t_ns, int64_t max_age_ns) const {
  std::lock_guard<std::mutex> l(m_);
  const Frame* best = nullptr;
  int64_t best_dt = 0;
  for (const Frame& f : frames_) {
    const int64_t dt = std::llabs(f.sample_time_ns - t_ns);
    if (dt <= max_age_ns && (!best || dt < best_dt)) {
      best = &f;
      best_dt = dt;
    }
  }
  if (!best) return std::nullopt;
  return *best;  // cv::Mat header copy; the pixels are shared and never written after push
}

std::vector<int64_t> FrameStore::times(int64_t t_ns, int64_t max_age_ns) const {
  std::lock_guard<std::mutex> l(m_);
  std::vector<int64_t> out;
  for (const Frame& f : frames_)
    if (std::llabs(f.sample_time_ns - t_ns) <= max_age_ns) out.push_back(f.sample_time_ns);
  return out;
}

std::optional<Frame> FrameStore::at(int64_t sample_time_ns) const {
  std::lock_guard<std::mutex> l(m_);
  for (auto it = frames_.rbegin(); it != frames_.rend(); ++it)
    if (it->sample_time_ns == sample_time_ns) return *it;
  return std::nullopt;
}

size_t FrameStore::size() const {
  std::lock_guard<std::mutex> l(m_);
  return frames_.size();
}

}  // namespace dsaa::vision
