#include "dsaa/vision/frame_store.hpp"

#include <algorithm>
#include <cstdlib>

namespace dsaa::vision {

void FrameStore::push(Frame f) {
  std::lock_guard<std::mutex> l(m_);
  const auto pos = std::upper_bound(frames_.begin(), frames_.end(), f.sample_time_ns,
                                    [](int64_t t, const Frame& x) { return t < x.sample_time_ns; });
  frames_.insert(pos, std::move(f));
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

size_t FrameStore::size() const {
  std::lock_guard<std::mutex> l(m_);
  return frames_.size();
}

}  // namespace dsaa::vision
