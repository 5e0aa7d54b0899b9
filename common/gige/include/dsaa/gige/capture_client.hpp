// Capture from a GigE Vision camera through Aravis: find the device by address or serial, set
// region, pixel format, frame rate and exposure, stream into a buffer pool, stamp every frame
// (device time mapped to host time), detect device loss and reconnect with backoff.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <memory>
#include <thread>
#include <vector>

#include "dsaa/core/clock.hpp"
#include "dsaa/gige/device_server.hpp"  // GigeError
#include "dsaa/gige/pixel_format.hpp"
#include "dsaa/gige/timestamp_mapper.hpp"

namespace dsaa::gige {

struct Region {
  int x = 0, y = 0;           // [px] offset on the sensor
  int width = 0, height = 0;  // [px]; 0 means "the whole sensor"
};

struct CaptureConfig {
  std::string device;          // dotted IPv4 address, serial number or Aravis device id
  Region region;               // [px]
  PixelFormat pixel_format = PixelFormat::Mono8;
  double frame_rate_hz = 10.0; // [Hz]
  double exposure_s = 0.005;   // [s]
  int buffer_count = 4;        // [-] buffers in the stream pool
  bool packet_resend = false;  // ask the device to resend lost packets
  double packet_timeout_s = 0.02;  // [s] wait for a missing packet before giving up on it
  double frame_retention_s = 0.2;  // [s] keep an incomplete frame this long
  double link_timeout_s = 2.0;     // [s] no buffer for this long = device lost
  double stale_frame_s = 0.5;      // [s] streaming but no complete frame this long = degraded
  double reconnect_initial_s = 0.25;  // [s] first retry delay; doubles up to the maximum
  double reconnect_max_s = 4.0;       // [s]
  DeviceClock device_clock = DeviceClock::Synchronized;
};

/// Validates the parts of a capture configuration that need no device; throws GigeError.
void validate(const CaptureConfig& c);

/// A received frame. `data` is valid only during the callback.
struct Frame {
  const uint8_t* data = nullptr;
  std::size_t size = 0;              // [bytes] width * height * bytes_per_pixel
  int x = 0, y = 0, width = 0, height = 0;  // [px]
  std::size_t step = 0;              // [bytes] row stride
  PixelFormat pixel_format = PixelFormat::Mono8;
  uint64_t frame_id = 0;             // [-] device frame counter (GVSP block id)
  int64_t device_timestamp_ns = 0;   // [ns] device clock
  int64_t device_time_host_ns = 0;   // [ns] device timestamp mapped to host time
  int64_t receive_ns = 0;            // [ns] host time when the frame was handed over
  double exposure_s = 0.0;           // [s]
};

enum class LinkState { Disconnected, Streaming, Lost };
const char* to_string(LinkState s);

struct CaptureStats {
  uint64_t frames = 0;          // complete frames delivered
  uint64_t incomplete = 0;      // buffers that arrived with missing packets / timed out
  uint64_t missed = 0;          // frame ids that never arrived at all (gaps in the counter)
  uint64_t underruns = 0;       // frames lost because no buffer was free (Aravis count)
  uint64_t losses = 0;          // times the device was lost
  uint64_t connects = 0;        // successful (re)connections
  double last_latency_s = 0.0;  // [s] receive - mapped device time, last frame
  int64_t streaming_since_ns = 0;  // [ns] host time the current stream started (0: not streaming yet)
  int64_t last_frame_ns = 0;       // [ns] host time of the last complete frame (0: none yet)
  uint64_t incomplete_since_frame = 0;  // incomplete buffers since the last complete frame
  LinkState link = LinkState::Disconnected;
  std::string last_error;       // why the link is not streaming
};

/// What a stream's statistics say about its health at host time `now_ns`. Healthy means
/// streaming and a complete frame within `stale_frame_s` (of the last one, or of the stream's
/// start): a link that delivers only incomplete frames (packet loss without resend) or none at
/// all is not healthy, although its device answers. `message` says why not ("" when healthy).
struct LinkAssessment {
  bool healthy = false;
  std::string message;
};
LinkAssessment assess_link(const CaptureStats& s, int64_t now_ns, double stale_frame_s);

/// Thrown when the device is reachable but cannot do what the configuration asks (impossible
/// pixel format, region or rate): retrying cannot help.
class CaptureConfigError : public GigeError {
 public:
  using GigeError::GigeError;
};

class CaptureClient {
 public:
  using FrameCallback = std::function<void(const Frame&)>;

  /// `clock` gives host time (receive stamps, latency). Throws GigeError on a bad config.
  CaptureClient(const CaptureConfig& config, const core::Clock& clock);
  ~CaptureClient();
  CaptureClient(const CaptureClient&) = delete;
  CaptureClient& operator=(const CaptureClient&) = delete;

  /// Connects and configures once. Throws CaptureConfigError if the device refuses the
  /// configuration, GigeError if it cannot be reached.
  void connect();
  /// Waits up to timeout_s for the next buffer and hands a complete frame to `cb`. Returns true
  /// when a frame was delivered. Does not reconnect.
  bool grab(const FrameCallback& cb, double timeout_s);

  /// Runs capture on a thread: connects (with backoff), delivers frames, reconnects after a
  /// loss. `on_fatal` is called once (and the thread ends) on a CaptureConfigError.
  void start(FrameCallback cb, std::function<void(const std::string&)> on_fatal = {});
  void stop();

  CaptureStats stats() const;
  const CaptureConfig& config() const { return config_; }
  /// Aravis id of the connected device ("" when disconnected).
  std::string device_id() const;

 private:
  /// Releases the device. When it was lost, Aravis' teardown of the dead device blocks on
  /// GVCP timeouts (about 12 s in Aravis 0.8.26), so it is handed to a reaper thread and capture
  /// can reconnect at once.
  void disconnect(const std::string& reason, bool device_lost = false);
  void join_reapers(bool all);
  void run(FrameCallback cb, std::function<void(const std::string&)> on_fatal);
  std::string resolve_device_id() const;

  CaptureConfig config_;
  const core::Clock& clock_;
  TimestampMapper mapper_;
  void* camera_ = nullptr;  // ArvCamera*
  void* stream_ = nullptr;  // ArvStream*
  unsigned long control_lost_handler_ = 0;
  std::atomic<bool> control_lost_{false};
  std::size_t payload_ = 0;
  int64_t last_buffer_ns_ = 0;
  bool have_last_id_ = false;
  uint64_t last_id_ = 0;
  std::string device_id_;

  mutable std::mutex stats_mutex_;
  CaptureStats stats_;

  std::vector<std::thread> reapers_;
  std::vector<std::shared_ptr<std::atomic<bool>>> reaper_done_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::mutex wait_mutex_;
  std::condition_variable wait_cv_;
};

}  // namespace dsaa::gige
