#include "dsaa/camera/camera_settings.hpp"

#include <set>

namespace dsaa::camera {

const char* to_string(Modality m) {
  switch (m) {
    case Modality::Panchromatic: return "panchromatic";
    case Modality::Color: return "color";
    case Modality::Thermal: return "thermal";
  }
  return "?";
}

CameraSettings load_camera_settings(const config::Config& c) {
  c.check_keys({"id", "modality", "device", "pixel_format", "frame_rate_hz", "exposure_s", "region",
                "buffer_count", "packet_resend", "packet_timeout_s", "frame_retention_s",
                "link_timeout_s", "stale_frame_s", "reconnect_initial_s", "reconnect_max_s", "device_clock",
                "startup_timeout_s", "model"});
  const std::string id = c.get<std::string>("id");
  if (id.empty() || id.size() > 15) c.fail("id", "must have 1 to 15 characters (got '" + id + "')");
  const std::string modality = c.get_enum("modality", {"panchromatic", "color", "thermal"});
  const Modality m = modality == "panchromatic" ? Modality::Panchromatic
                     : modality == "color"      ? Modality::Color
                                                : Modality::Thermal;
  const std::string format_name = c.get<std::string>("pixel_format");
  const auto format = gige::parse_pixel_format(format_name);
  if (!format)
    c.fail("pixel_format", "'" + format_name + "' is not a supported pixel format (" +
                               gige::supported_pixel_formats() + ")");
  const gige::PixelFormat expected = m == Modality::Panchromatic ? gige::PixelFormat::Mono8
                                     : m == Modality::Color      ? gige::PixelFormat::BayerRG8
                                                                 : gige::PixelFormat::Mono16;
  if (*format != expected)
    c.fail("pixel_format", "'" + format_name + "' does not suit a " + modality + " camera (use " +
                               gige::to_string(expected) + ")");

  vision::CameraModel model = vision::CameraModel::from_config(c.child("model"));
  const bool thermal = m == Modality::Thermal;
  const int max_w = thermal ? kThermalMaxWidth : kVisibleMaxWidth;
  const int max_h = thermal ? kThermalMaxHeight : kVisibleMaxHeight;
  if (model.width() > max_w || model.height() > max_h)
    c.fail("model", "resolution " + std::to_string(model.width()) + "x" +
                        std::to_string(model.height()) + " exceeds the " + std::to_string(max_w) +
                        "x" + std::to_string(max_h) + " a " + modality + " image can carry");

  gige::CaptureConfig cap;
  cap.device = c.get<std::string>("device");
  if (cap.device.empty()) c.fail("device", "must name an address, serial or Aravis id");
  cap.pixel_format = *format;
  cap.frame_rate_hz = c.get_range("frame_rate_hz", 0.1, thermal ? 60.0 : 30.0);
  cap.exposure_s = c.get_range("exposure_s", 1e-5, 1.0 / cap.frame_rate_hz);
  cap.region = {0, 0, model.width(), model.height()};
  if (auto r = c.optional_child("region")) {
    r->check_keys({"x_px", "y_px", "width_px", "height_px"});
    cap.region.x = static_cast<int>(r->get_range("x_px", 0, model.width() - 1, 0));
    cap.region.y = static_cast<int>(r->get_range("y_px", 0, model.height() - 1, 0));
    cap.region.width = static_cast<int>(r->get_range("width_px", 1, max_w, model.width() - cap.region.x));
    cap.region.height = static_cast<int>(r->get_range("height_px", 1, max_h, model.height() - cap.region.y));
    if (cap.region.x + cap.region.width > model.width() ||
        cap.region.y + cap.region.height > model.height())
      r->fail("width_px", "region does not fit the " + std::to_string(model.width()) + "x" +
                              std::to_string(model.height()) + " sensor of the model");
  }
  cap.buffer_count = static_cast<int>(c.get_range("buffer_count", 2, 64, 4));
  cap.packet_resend = c.get<bool>("packet_resend", false);
  cap.packet_timeout_s = c.get_range("packet_timeout_s", 1e-4, 1.0, 0.02);
  cap.frame_retention_s = c.get_range("frame_retention_s", 1e-3, 5.0, 0.2);
  cap.link_timeout_s = c.get_range("link_timeout_s", 0.1, 60.0, 2.0);
  cap.stale_frame_s = c.get_range("stale_frame_s", 0.01, 60.0, 0.5);
  cap.reconnect_initial_s = c.get_range("reconnect_initial_s", 0.01, 60.0, 0.25);
  cap.reconnect_max_s = c.get_range("reconnect_max_s", cap.reconnect_initial_s, 600.0, 4.0);
  const std::string clock =
      c.get_enum("device_clock", {"synchronized", "free_running", "scenario"}, "synchronized");
  cap.device_clock = clock == "free_running" ? gige::DeviceClock::FreeRunning
                                             : gige::DeviceClock::Synchronized;
  try {
    gige::validate(cap);
  } catch (const gige::GigeError& e) {
    c.fail("device", e.what());
  }
  CameraSettings s{id, m, cap, model, c.get_range("startup_timeout_s", 0.0, 600.0, 5.0),
                   clock == "scenario"};
  return s;
}

}  // namespace dsaa::camera
