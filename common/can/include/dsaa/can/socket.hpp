// SocketCAN transport: a raw CAN socket (PF_CAN, SOCK_RAW, CAN_RAW) on one interface, with
// receive filters, error frames, kernel receive timestamps (SO_TIMESTAMPNS) and reconnection
// after bus-off or the interface going down. Linux only; no DDS.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "dsaa/can/codec.hpp"

namespace dsaa::can {

/// True when this kernel offers AF_CAN raw sockets; otherwise `why` says what failed.
bool af_can_available(std::string* why = nullptr);

struct Filter {
  uint32_t id = 0;
  uint32_t mask = 0;  // a frame passes when (frame.id & mask) == (id & mask)
};

struct LinkOptions {
  std::string interface = "can0";
  std::vector<Filter> filters;  // empty: every frame
  bool error_frames = true;     // receive CAN error frames (bus-off, controller problems)
  double reconnect_s = 0.2;     // wait between reopen attempts while down
};

struct RxFrame {
  Frame frame;
  int64_t rx_time_ns = 0;   // kernel receive time (CLOCK_REALTIME, SO_TIMESTAMPNS)
  bool error = false;       // an error frame; error_class holds its CAN_ERR_* bits
  uint32_t error_class = 0;
  bool bus_off = false;     // CAN_ERR_BUSOFF
};

/// The link: opens lazily, closes on bus-off / ENETDOWN / ENODEV and reopens every
/// reconnect_s. receive() is for one thread; send() may be called from another.
class CanLink {
 public:
  explicit CanLink(LinkOptions o);
  ~CanLink();
  CanLink(const CanLink&) = delete;
  CanLink& operator=(const CanLink&) = delete;

  enum class Rx { kFrame, kTimeout, kDown };
  /// Waits up to timeout_ms for a frame. kDown: the link is down (reason in last_error());
  /// the next calls keep trying to reopen it. A bus-off error frame is returned as a frame
  /// (bus_off set) and closes the link after it.
  Rx receive(RxFrame& out, int timeout_ms);
  /// Sends one frame; false (reason in `err`) when the link is down or the kernel refused it.
  bool send(const Frame& f, std::string& err);

  bool up() const;
  uint64_t reconnects() const { return reconnects_; }
  std::string last_error() const;
  const LinkOptions& options() const { return o_; }

 private:
  bool try_open();
  void close_locked(const std::string& why);

  LinkOptions o_;
  mutable std::mutex m_;
  int fd_ = -1;
  int64_t next_attempt_ns_ = 0;
  uint64_t opens_ = 0, reconnects_ = 0;
  std::string last_error_;
};

}  // namespace dsaa::can
