// A GigE Vision camera served by this process, built on Aravis' GV fake camera
// (arv_gv_fake_camera_new_full): GVCP control on UDP 3956 and GVSP streaming from the given
// IPv4 address. A callback supplies every frame's pixels.
//
// Binding: the fake camera binds to the address of an existing network interface (it looks the
// configured name up among the host's interfaces, by name or by address). 127.0.0.1 always
// exists; other loopback addresses must be added to lo first (`ip addr add 127.0.0.11/8 dev lo`,
// see services/scene_projector/setup_loopback.sh). One device per address (one GVCP port each).
//
// Packet loss: the fake camera's "gvsp-lost-ratio" property drops each GVSP packet (leader, data
// block or trailer) independently with the given probability before it is sent, so a frame
// arrives incomplete, exactly as on a lossy link.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "dsaa/core/clock.hpp"
#include "dsaa/gige/pixel_format.hpp"

namespace dsaa::gige {

/// Any failure to set up or use a GigE device; the message names what was wrong.
class GigeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ServerConfig {
  std::string address = "127.0.0.1";  // IPv4 address of an existing interface
  std::string serial = "DSAA0001";    // device serial number (discovery answers with it)
  std::string model = "DSAA scene projector";
  int width = 1280;                   // [px] sensor width
  int height = 960;                   // [px] sensor height
  PixelFormat pixel_format = PixelFormat::Mono8;  // the only format the device offers
  double frame_rate_hz = 10.0;        // [Hz] default rate (a client may change it)
  double exposure_s = 0.005;          // [s] default exposure
  double packet_loss = 0.0;           // [-] probability of dropping each GVSP packet [0, 1)
};

/// Validates a server configuration; throws GigeError naming the bad field.
void validate(const ServerConfig& c);

/// What the client asked for when a frame is due: the region of the sensor and its format.
struct FrameRequest {
  uint64_t frame_id = 0;          // [-] device frame counter
  int64_t device_time_ns = 0;     // [ns] the device timestamp this frame will carry
  int x = 0, y = 0;               // [px] region offset on the sensor
  int width = 0, height = 0;      // [px] region size
  PixelFormat pixel_format = PixelFormat::Mono8;
  double exposure_s = 0.0;        // [s]
};

/// Fills `size` bytes (width * height * bytes_per_pixel, row-major, no padding) at `data` with
/// the requested region. Runs on the device's streaming thread. The source may overwrite
/// `request.device_time_ns` with the time its content shows (a scene projector whose rendering
/// lags the device clock stamps the scene's time, as a camera stamps its exposure); the frame
/// carries that stamp.
using FrameSource = std::function<void(FrameRequest& request, uint8_t* data, std::size_t size)>;

/// Copies the requested region out of a full sensor frame (row-major, sensor width stride).
void copy_region(const uint8_t* sensor, int sensor_width, const FrameRequest& request,
                 uint8_t* data, std::size_t size);

class DeviceServer {
 public:
  /// Starts the device; throws GigeError if the address is not on an interface, the GVCP port
  /// is taken, or the configuration is invalid. `clock` stamps the frames (device time).
  DeviceServer(const ServerConfig& config, FrameSource source, const core::Clock& clock);
  ~DeviceServer();
  DeviceServer(const DeviceServer&) = delete;
  DeviceServer& operator=(const DeviceServer&) = delete;

  const ServerConfig& config() const { return config_; }
  /// Changes the packet loss probability while running.
  void set_packet_loss(double ratio);
  uint64_t frames_served() const { return frames_served_.load(); }

 private:
  void fill(void* arv_buffer, uint32_t exposure_us, uint32_t pixel_format);
  ServerConfig config_;
  FrameSource source_;
  const core::Clock& clock_;
  void* gv_camera_ = nullptr;    // ArvGvFakeCamera*
  void* fake_camera_ = nullptr;  // ArvFakeCamera* owned by gv_camera_
  std::atomic<uint64_t> frames_served_{0};
};

/// True when `address` (dotted IPv4) is assigned to one of this host's interfaces.
bool address_on_interface(const std::string& address);

}  // namespace dsaa::gige
