// One camera's configuration (the `camera:` block of deploy/config/camera_<id>.yaml), shared by
// the camera service and the scene projector so both see the same intrinsics, alignment,
// resolution, pixel format, rate and device address. No DDS here.
#pragma once

#include <string>

#include "dsaa/config/config.hpp"
#include "dsaa/gige/capture_client.hpp"
#include "dsaa/vision/camera_model.hpp"

namespace dsaa::camera {

enum class Modality { Panchromatic, Color, Thermal };
const char* to_string(Modality m);

/// Largest image each modality's DDS type holds (idl/Camera.idl).
constexpr int kVisibleMaxWidth = 1280, kVisibleMaxHeight = 960;
constexpr int kThermalMaxWidth = 320, kThermalMaxHeight = 240;

struct CameraSettings {
  std::string id;                 // "pan", "color", "ir_left", "ir_right"
  Modality modality = Modality::Panchromatic;
  gige::CaptureConfig capture;    // device, region, format, rate, exposure, stream and link
  vision::CameraModel model;      // intrinsics, distortion, BRF -> CRF alignment (full sensor)
  double startup_timeout_s = 5.0; // [s] wait this long for the device before running degraded
  /// device_clock: scenario — the device stamps frames in scenario time (the scene projector in
  /// simulation), so image sample times share the time base of every other message; latency is
  /// then measured from host receive, not from the device stamp.
  bool scenario_time = false;
};

/// Keys of the camera block: id, modality (panchromatic|color|thermal), device, pixel_format
/// (Mono8|BayerRG8|Mono16, must suit the modality), frame_rate_hz, exposure_s,
/// region {x_px, y_px, width_px, height_px} (default: the whole sensor), buffer_count,
/// packet_resend, packet_timeout_s, frame_retention_s, link_timeout_s, stale_frame_s, reconnect_initial_s,
/// reconnect_max_s, device_clock (synchronized|free_running|scenario), startup_timeout_s, and
/// model {vision::CameraModel keys}. Throws config::ConfigError naming file, key and reason.
CameraSettings load_camera_settings(const config::Config& camera_block);

}  // namespace dsaa::camera
