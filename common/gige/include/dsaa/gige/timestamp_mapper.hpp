// Maps a camera's device timestamps to host (system) time.
//
// Two device clocks exist in practice:
//  - Synchronised (PTP / IEEE 1588, or a device on this host, like the scene projector): the
//    device clock already is host time, so host = device.
//  - Free running: the device counts from its own epoch. Each frame gives one pair
//    (device stamp, host receive time); host - device = offset + transit delay, with transit >= 0.
//    The minimum of that difference over a sliding window is the best offset estimate (the frame
//    with the least queueing). A device clock that jumps backwards (device reset, reconnect)
//    restarts the estimate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>

namespace dsaa::gige {

enum class DeviceClock { Synchronized, FreeRunning };

class TimestampMapper {
 public:
  explicit TimestampMapper(DeviceClock kind = DeviceClock::Synchronized, std::size_t window = 64);

  /// Feeds one frame: its device stamp and the host time it was received. Returns the mapped
  /// host time of device_ns.
  int64_t update(int64_t device_ns, int64_t host_receive_ns);
  /// Maps a device stamp with the current estimate (host = device when none yet).
  int64_t map(int64_t device_ns) const;
  /// Current offset host - device [ns].
  int64_t offset_ns() const { return offset_ns_; }
  bool has_estimate() const { return kind_ == DeviceClock::Synchronized || !window_.empty(); }
  void reset();

 private:
  DeviceClock kind_;
  std::size_t window_size_;
  std::deque<int64_t> window_;  // host - device for the last frames
  int64_t last_device_ns_ = 0;
  int64_t offset_ns_ = 0;
};

}  // namespace dsaa::gige
