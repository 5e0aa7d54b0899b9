// Conversion between captured frames / camera settings and the idl/Camera.idl messages.
#pragma once

#include <algorithm>
#include <cstring>
#include <string>

#include "dsaa/camera/camera_settings.hpp"
#include "dsaa/gige/capture_client.hpp"
#include "dsaa_msgs/Camera.h"

namespace dsaa::camera {

template <std::size_t N>
void copy_chars(std::array<char, N>& dst, const std::string& s) {
  dst.fill('\0');
  std::memcpy(dst.data(), s.data(), std::min(s.size(), N - 1));
}

template <std::size_t N>
std::string chars(const std::array<char, N>& a) {
  return std::string(a.data(), strnlen(a.data(), N));
}

inline msg::PixelFormat to_msg(gige::PixelFormat f) {
  switch (f) {
    case gige::PixelFormat::Mono8: return msg::PIXEL_MONO8;
    case gige::PixelFormat::BayerRG8: return msg::PIXEL_BAYER_RG8;
    case gige::PixelFormat::Mono16: return msg::PIXEL_MONO16;
  }
  return msg::PIXEL_MONO8;
}

/// Fills an image message (ImageVisible or ImageThermal) from a frame. The sample time is the
/// exposure mid-point: the device stamp (taken at exposure start) mapped to host time plus half
/// the exposure. Returns false when the frame does not fit the message.
template <typename Image>
bool fill_image(Image& m, const gige::Frame& f, const std::string& camera_id,
                const std::string& source) {
  if (f.size > m.data().size()) return false;
  m.header().sample_time_ns(f.device_time_host_ns + static_cast<int64_t>(f.exposure_s * 0.5e9));
  m.header().publish_time_ns(0);
  copy_chars(m.header().source(), source);
  copy_chars(m.camera_id(), camera_id);
  m.frame_id(static_cast<uint32_t>(f.frame_id));
  m.device_timestamp_ns(f.device_timestamp_ns);
  m.receive_time_ns(f.receive_ns);
  m.width(static_cast<uint16_t>(f.width));
  m.height(static_cast<uint16_t>(f.height));
  m.offset_x(static_cast<uint16_t>(f.x));
  m.offset_y(static_cast<uint16_t>(f.y));
  m.step(static_cast<uint32_t>(f.step));
  m.pixel_format(static_cast<uint32_t>(to_msg(f.pixel_format)));
  m.exposure_s(f.exposure_s);
  std::memcpy(m.data().data(), f.data, f.size);
  return true;
}

inline msg::CameraInfo camera_info(const CameraSettings& s, const std::string& device) {
  msg::CameraInfo i;
  i.camera_id(s.id);
  i.modality(s.modality == Modality::Panchromatic ? msg::MODALITY_PANCHROMATIC
             : s.modality == Modality::Color      ? msg::MODALITY_COLOR
                                                  : msg::MODALITY_THERMAL_IR);
  i.width(static_cast<uint16_t>(s.model.width()));
  i.height(static_cast<uint16_t>(s.model.height()));
  i.pixel_format(to_msg(s.capture.pixel_format));
  i.frame_rate_hz(s.capture.frame_rate_hz);
  const auto& k = s.model.intrinsics();
  i.fx(k.fx);
  i.fy(k.fy);
  i.cx(k.cx);
  i.cy(k.cy);
  i.skew(k.skew);
  const auto& d = s.model.distortion();
  i.k1(d.k1);
  i.k2(d.k2);
  i.p1(d.p1);
  i.p2(d.p2);
  i.k3(d.k3);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) i.alignment_brf_to_crf()[static_cast<std::size_t>(3 * r + c)] = s.model.alignment()(r, c);
  i.fov_horizontal_rad(s.model.fov_horizontal_rad());
  i.fov_vertical_rad(s.model.fov_vertical_rad());
  i.device(device);
  return i;
}

}  // namespace dsaa::camera
