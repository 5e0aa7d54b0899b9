// Recent frames of one camera and the choice of the frame for a request: the one nearest the
// request's sample time, never one farther from it than a configured age (thesis 3.3: the image
// used must be the one taken when the radar cue refers to). Thread-safe: frames arrive on one
// thread, requests on another.
#pragma once

#include <cstdint>
#include <deque>
#include <mutex>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

namespace dsaa::vision {

struct Frame {
  int64_t sample_time_ns = 0;     // [ns]
  cv::Mat image;                  // CV_8UC1 or CV_16UC1, owned (not shared with the DDS sample)
  double saturated_fraction = 0;  // [-] whole image, computed once per frame
  cv::Point origin{0, 0};         // [px] full-frame pixel of image(0, 0): a part of a frame (batch)
};

class FrameStore {
 public:
  explicit FrameStore(size_t capacity = 4) : capacity_(capacity < 1 ? 1 : capacity) {}
  /// Adds a frame (sample times in any order); beyond capacity the earliest received is dropped.
  void push(Frame f);
  /// The frame nearest t_ns with |frame time - t_ns| <= max_age_ns, if any.
  std::optional<Frame> nearest(int64_t t_ns, int64_t max_age_ns) const;
  /// Sample times of the frames with |frame time - t_ns| <= max_age_ns, in order of arrival.
  std::vector<int64_t> times(int64_t t_ns, int64_t max_age_ns) const;
  /// The frame with exactly this sample time (the latest received of equal times), if held.
  std::optional<Frame> at(int64_t sample_time_ns) const;
  size_t size() const;

 private:
  size_t capacity_;
  mutable std::mutex m_;
  std::deque<Frame> frames_;  // in order of arrival
};

}  // namespace dsaa::vision
