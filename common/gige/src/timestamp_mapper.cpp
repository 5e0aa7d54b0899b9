#include "dsaa/gige/timestamp_mapper.hpp"

#include <algorithm>

namespace dsaa::gige {

TimestampMapper::TimestampMapper(DeviceClock kind, std::size_t window)
    : kind_(kind), window_size_(window == 0 ? 1 : window) {}

void TimestampMapper::reset() {
  window_.clear();
  last_device_ns_ = 0;
  offset_ns_ = 0;
}

int64_t TimestampMapper::update(int64_t device_ns, int64_t host_receive_ns) {
  if (kind_ == DeviceClock::Synchronized) return device_ns;
  if (!window_.empty() && device_ns < last_device_ns_) reset();  // device clock restarted
  last_device_ns_ = device_ns;
  window_.push_back(host_receive_ns - device_ns);
  if (window_.size() > window_size_) window_.pop_front();
  offset_ns_ = *std::min_element(window_.begin(), window_.end());
  return device_ns + offset_ns_;
}

int64_t TimestampMapper::map(int64_t device_ns) const {
  return kind_ == DeviceClock::Synchronized ? device_ns : device_ns + offset_ns_;
}

}  // namespace dsaa::gige
