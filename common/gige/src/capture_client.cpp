#include "dsaa/gige/capture_client.hpp"

#include <arpa/inet.h>
#include <arv.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace dsaa::gige {

namespace {

std::string take_message(GError*& e) {
  std::string m = e && e->message ? e->message : "unknown error";
  g_clear_error(&e);
  return m;
}

bool is_ipv4(const std::string& s) {
  in_addr a{};
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

std::string region_text(int x, int y, int w, int h) {
  return std::to_string(w) + "x" + std::to_string(h) + "+" + std::to_string(x) + "+" +
         std::to_string(y);
}

}  // namespace

const char* to_string(LinkState s) {
  switch (s) {
    case LinkState::Disconnected: return "disconnected";
    case LinkState::Streaming: return "streaming";
    case LinkState::Lost: return "lost";
  }
  return "?";
}

void validate(const CaptureConfig& c) {
  const std::string who = "gige capture '" + c.device + "': ";
  if (c.device.empty()) throw GigeError("gige capture: device (address or serial) is empty");
  const Region& r = c.region;
  if (r.x < 0 || r.y < 0 || r.width < 0 || r.height < 0)
    throw GigeError(who + "region " + region_text(r.x, r.y, r.width, r.height) +
                    " has a negative field");
  if (!std::isfinite(c.frame_rate_hz) || c.frame_rate_hz <= 0.0)
    throw GigeError(who + "frame_rate_hz must be positive and finite");
  if (!std::isfinite(c.exposure_s) || c.exposure_s <= 0.0 ||
      c.exposure_s * c.frame_rate_hz > 1.0 + 1e-9)
    throw GigeError(who + "exposure_s " + std::to_string(c.exposure_s) +
                    " must be positive and no longer than one frame period");
  if (c.buffer_count < 2 || c.buffer_count > 64)
    throw GigeError(who + "buffer_count " + std::to_string(c.buffer_count) + " outside 2 .. 64");
  for (double v : {c.packet_timeout_s, c.frame_retention_s, c.link_timeout_s, c.stale_frame_s,
                   c.reconnect_initial_s, c.reconnect_max_s})
    if (!std::isfinite(v) || v <= 0.0) throw GigeError(who + "timeouts must be positive and finite");
  if (c.stale_frame_s * c.frame_rate_hz < 1.5)
    throw GigeError(who + "stale_frame_s " + std::to_string(c.stale_frame_s) +
                    " must cover at least 1.5 frame periods (" + std::to_string(1.5 / c.frame_rate_hz) + " s)");
  if (c.reconnect_max_s < c.reconnect_initial_s)
    throw GigeError(who + "reconnect_max_s is below reconnect_initial_s");
}

CaptureClient::CaptureClient(const CaptureConfig& config, const core::Clock& clock)
    : config_(config), clock_(clock), mapper_(config.device_clock) {
  validate(config_);
}

CaptureClient::~CaptureClient() {
  stop();
  disconnect("shutdown");
  join_reapers(true);
}

std::string CaptureClient::device_id() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  return device_id_;
}

LinkAssessment assess_link(const CaptureStats& s, int64_t now_ns, double stale_frame_s) {
  LinkAssessment a;
  if (s.link != LinkState::Streaming) {
    a.message = std::string("link ") + to_string(s.link) + ": " + s.last_error;
    return a;
  }
  const int64_t since = std::max(s.last_frame_ns, s.streaming_since_ns);
  const double age_s = (now_ns - since) * 1e-9;
  if (age_s <= stale_frame_s) {
    a.healthy = true;
    return a;
  }
  char buf[160];
  std::snprintf(buf, sizeof buf, "no complete frame for %.2f s (%llu incomplete%s)", age_s,
                static_cast<unsigned long long>(s.incomplete_since_frame),
                s.last_frame_ns == 0 || s.last_frame_ns < s.streaming_since_ns ? ", none since the stream started" : "");
  a.message = buf;
  return a;
}

CaptureStats CaptureClient::stats() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  return stats_;
}

std::string CaptureClient::resolve_device_id() const {
  if (is_ipv4(config_.device)) return config_.device;  // Aravis opens GigE devices by address
  arv_update_device_list();
  std::string seen;
  const unsigned n = arv_get_n_devices();
  for (unsigned i = 0; i < n; ++i) {
    const char* id = arv_get_device_id(i);
    const char* serial = arv_get_device_serial_nbr(i);
    if ((serial && config_.device == serial) || (id && config_.device == id)) return id;
    if (id) seen += std::string(seen.empty() ? "" : ", ") + id;
  }
  throw GigeError("gige capture: no device with serial or id '" + config_.device +
                  "' found (discovered: " + (seen.empty() ? "none" : seen) + ")");
}

void CaptureClient::connect() {
  if (camera_) return;
  const std::string id = resolve_device_id();
  const std::string who = "gige capture " + id + ": ";
  GError* e = nullptr;
  ArvCamera* cam = arv_camera_new(id.c_str(), &e);
  if (!cam) throw GigeError(who + "cannot open the device: " + take_message(e));
  camera_ = cam;
  auto fail = [&](const std::string& what, bool config_error) {
    disconnect(what);
    if (config_error) throw CaptureConfigError(who + what);
    throw GigeError(who + what);
  };

  // Pixel format: only what the device offers.
  guint n_formats = 0;
  const char** formats = arv_camera_dup_available_pixel_formats_as_strings(cam, &n_formats, &e);
  if (e) fail("cannot read its pixel formats: " + take_message(e), false);
  std::string offered;
  bool found = false;
  for (guint i = 0; i < n_formats; ++i) {
    offered += std::string(i ? ", " : "") + formats[i];
    found = found || std::strcmp(formats[i], to_string(config_.pixel_format)) == 0;
  }
  g_free(formats);
  if (!found)
    fail(std::string("pixel format ") + to_string(config_.pixel_format) +
             " is not offered by the device (offers: " + offered + ")",
         true);
  arv_camera_set_pixel_format_from_string(cam, to_string(config_.pixel_format), &e);
  if (e) fail("cannot set pixel format: " + take_message(e), true);

  // Region: must fit the sensor.
  gint sw = 0, sh = 0;
  arv_camera_get_sensor_size(cam, &sw, &sh, &e);
  if (e) fail("cannot read the sensor size: " + take_message(e), false);
  const Region& r = config_.region;
  const int w = r.width ? r.width : sw - r.x;
  const int h = r.height ? r.height : sh - r.y;
  if (w <= 0 || h <= 0 || r.x + w > sw || r.y + h > sh)
    fail("region " + region_text(r.x, r.y, w, h) + " does not fit the sensor " +
             std::to_string(sw) + "x" + std::to_string(sh),
         true);
  arv_camera_set_region(cam, 0, 0, w, h, &e);  // size first, then offset (GenICam max checks)
  if (!e) arv_camera_set_region(cam, r.x, r.y, w, h, &e);
  if (e) fail("cannot set region " + region_text(r.x, r.y, w, h) + ": " + take_message(e), true);
  gint gx = 0, gy = 0, gw = 0, gh = 0;
  arv_camera_get_region(cam, &gx, &gy, &gw, &gh, &e);
  if (e || gx != r.x || gy != r.y || gw != w || gh != h)
    fail("device did not accept region " + region_text(r.x, r.y, w, h) +
             (e ? ": " + take_message(e) : " (has " + region_text(gx, gy, gw, gh) + ")"),
         true);

  // Frame rate and exposure.
  double fmin = 0, fmax = 0;
  arv_camera_get_frame_rate_bounds(cam, &fmin, &fmax, &e);
  if (e) g_clear_error(&e);
  else if (fmax > 0 && (config_.frame_rate_hz < fmin - 1e-9 || config_.frame_rate_hz > fmax + 1e-9))
    fail("frame rate " + std::to_string(config_.frame_rate_hz) + " Hz outside the device's " +
             std::to_string(fmin) + " .. " + std::to_string(fmax) + " Hz",
         true);
  arv_camera_set_frame_rate(cam, config_.frame_rate_hz, &e);
  if (e) fail("cannot set frame rate: " + take_message(e), true);
  arv_camera_set_exposure_time(cam, config_.exposure_s * 1e6, &e);
  if (e) fail("cannot set exposure: " + take_message(e), true);
  arv_camera_set_acquisition_mode(cam, ARV_ACQUISITION_MODE_CONTINUOUS, &e);
  if (e) fail("cannot set continuous acquisition: " + take_message(e), false);

  const guint payload = arv_camera_get_payload(cam, &e);
  if (e) fail("cannot read the payload size: " + take_message(e), false);
  const std::size_t expect = static_cast<std::size_t>(w) * h * bytes_per_pixel(config_.pixel_format);
  if (payload < expect)
    fail("payload " + std::to_string(payload) + " bytes is smaller than the " +
             std::to_string(expect) + " bytes of the image",
         false);
  payload_ = payload;

  ArvStream* stream = arv_camera_create_stream(cam, nullptr, nullptr, &e);
  if (!stream) fail("cannot create the stream: " + take_message(e), false);
  stream_ = stream;
  if (ARV_IS_GV_STREAM(stream))
    g_object_set(stream, "packet-resend",
                 config_.packet_resend ? ARV_GV_STREAM_PACKET_RESEND_ALWAYS
                                       : ARV_GV_STREAM_PACKET_RESEND_NEVER,
                 "packet-timeout", static_cast<guint>(config_.packet_timeout_s * 1e6),
                 "frame-retention", static_cast<guint>(config_.frame_retention_s * 1e6), nullptr);
  for (int i = 0; i < config_.buffer_count; ++i)
    arv_stream_push_buffer(stream, arv_buffer_new_allocate(payload_));

  control_lost_ = false;
  control_lost_handler_ = g_signal_connect(
      arv_camera_get_device(cam), "control-lost",
      G_CALLBACK(+[](ArvDevice*, gpointer self) {
        static_cast<CaptureClient*>(self)->control_lost_ = true;
      }),
      this);
  arv_camera_start_acquisition(cam, &e);
  if (e) fail("cannot start acquisition: " + take_message(e), false);

  mapper_.reset();
  have_last_id_ = false;
  last_buffer_ns_ = clock_.now_ns();
  std::lock_guard<std::mutex> lock(stats_mutex_);
  device_id_ = id;
  stats_.link = LinkState::Streaming;
  stats_.streaming_since_ns = last_buffer_ns_;
  stats_.incomplete_since_frame = 0;
  stats_.connects += 1;
  stats_.last_error.clear();
}

void CaptureClient::disconnect(const std::string& reason, bool device_lost) {
  auto* cam = static_cast<ArvCamera*>(camera_);
  auto* stream = static_cast<ArvStream*>(stream_);
  camera_ = nullptr;
  stream_ = nullptr;
  if (cam) {
    if (control_lost_handler_)
      g_signal_handler_disconnect(arv_camera_get_device(cam), control_lost_handler_);
    control_lost_handler_ = 0;
    auto release = [cam, stream, device_lost]() {
      if (stream && !device_lost) {
        GError* e = nullptr;
        arv_camera_stop_acquisition(cam, &e);
        g_clear_error(&e);
      }
      if (stream) g_object_unref(stream);
      g_object_unref(cam);
    };
    if (device_lost) {
      join_reapers(false);
      auto done = std::make_shared<std::atomic<bool>>(false);
      reaper_done_.push_back(done);
      reapers_.emplace_back([release, done] {
        release();
        *done = true;
      });
    } else {
      release();
    }
  }
  std::lock_guard<std::mutex> lock(stats_mutex_);
  if (stats_.link == LinkState::Streaming) stats_.link = LinkState::Disconnected;
  device_id_.clear();
  if (reason != "shutdown") stats_.last_error = reason;
}

void CaptureClient::join_reapers(bool all) {
  for (std::size_t i = 0; i < reapers_.size();) {
    if (all || *reaper_done_[i]) {
      reapers_[i].join();
      reapers_.erase(reapers_.begin() + static_cast<long>(i));
      reaper_done_.erase(reaper_done_.begin() + static_cast<long>(i));
    } else {
      ++i;
    }
  }
}

bool CaptureClient::grab(const FrameCallback& cb, double timeout_s) {
  auto* stream = static_cast<ArvStream*>(stream_);
  if (!stream) return false;
  ArvBuffer* buffer =
      arv_stream_timeout_pop_buffer(stream, static_cast<guint64>(std::max(0.0, timeout_s) * 1e6));
  if (!buffer) return false;
  const int64_t now = clock_.now_ns();
  last_buffer_ns_ = now;
  const uint64_t id = arv_buffer_get_frame_id(buffer);
  uint64_t missed = 0;
  if (have_last_id_ && id > last_id_) missed = id - last_id_ - 1;  // a wrap or restart counts none
  have_last_id_ = true;
  last_id_ = id;

  bool delivered = false;
  if (arv_buffer_get_status(buffer) == ARV_BUFFER_STATUS_SUCCESS &&
      arv_buffer_get_payload_type(buffer) == ARV_BUFFER_PAYLOAD_TYPE_IMAGE) {
    Frame f;
    size_t size = 0;
    f.data = static_cast<const uint8_t*>(arv_buffer_get_image_data(buffer, &size));
    f.x = arv_buffer_get_image_x(buffer);
    f.y = arv_buffer_get_image_y(buffer);
    f.width = arv_buffer_get_image_width(buffer);
    f.height = arv_buffer_get_image_height(buffer);
    const auto format = from_pfnc_code(arv_buffer_get_image_pixel_format(buffer));
    f.pixel_format = format.value_or(config_.pixel_format);
    f.step = static_cast<std::size_t>(f.width) * bytes_per_pixel(f.pixel_format);
    f.size = f.step * static_cast<std::size_t>(f.height);
    f.frame_id = id;
    f.device_timestamp_ns = static_cast<int64_t>(arv_buffer_get_timestamp(buffer));
    f.device_time_host_ns = mapper_.update(f.device_timestamp_ns, now);
    f.receive_ns = now;
    f.exposure_s = config_.exposure_s;
    if (format && f.data && f.size <= size) {
      cb(f);
      delivered = true;
    }
    std::lock_guard<std::mutex> lock(stats_mutex_);
    stats_.last_latency_s = (now - f.device_time_host_ns) * 1e-9;
  }
  arv_stream_push_buffer(stream, buffer);

  guint64 completed = 0, failures = 0, underruns = 0;
  arv_stream_get_statistics(stream, &completed, &failures, &underruns);
  std::lock_guard<std::mutex> lock(stats_mutex_);
  stats_.missed += missed;
  stats_.underruns = underruns;
  if (delivered) {
    stats_.frames += 1;
    stats_.last_frame_ns = now;
    stats_.incomplete_since_frame = 0;
  } else {
    stats_.incomplete += 1;
    stats_.incomplete_since_frame += 1;
  }
  return delivered;
}

void CaptureClient::start(FrameCallback cb, std::function<void(const std::string&)> on_fatal) {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this, cb = std::move(cb), on_fatal = std::move(on_fatal)]() mutable {
    run(std::move(cb), std::move(on_fatal));
  });
}

void CaptureClient::stop() {
  running_ = false;
  wait_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void CaptureClient::run(FrameCallback cb, std::function<void(const std::string&)> on_fatal) {
  double backoff = config_.reconnect_initial_s;
  const double frame_wait_s = std::min(0.1, config_.link_timeout_s / 4);
  while (running_) {
    if (!camera_) {
      try {
        connect();
        backoff = config_.reconnect_initial_s;
      } catch (const CaptureConfigError& e) {
        {
          std::lock_guard<std::mutex> lock(stats_mutex_);
          stats_.last_error = e.what();
        }
        if (on_fatal) on_fatal(e.what());
        running_ = false;
        return;
      } catch (const GigeError& e) {
        {
          std::lock_guard<std::mutex> lock(stats_mutex_);
          stats_.last_error = e.what();
        }
        std::unique_lock<std::mutex> lock(wait_mutex_);
        wait_cv_.wait_for(lock, std::chrono::duration<double>(backoff), [this] { return !running_; });
        backoff = std::min(backoff * 2, config_.reconnect_max_s);
        continue;
      }
    }
    grab(cb, frame_wait_s);
    const double silent_s = (clock_.now_ns() - last_buffer_ns_) * 1e-9;
    if (control_lost_ || silent_s > config_.link_timeout_s) {
      const std::string why = control_lost_ ? "device lost: control channel heartbeat failed"
                                            : "device lost: no frame for " +
                                                  std::to_string(silent_s) + " s";
      disconnect(why, true);
      // The loss is counted together with the state it leaves behind, so a reader that sees
      // the count also sees the link down and the reason.
      std::lock_guard<std::mutex> lock(stats_mutex_);
      stats_.link = LinkState::Lost;
      stats_.losses += 1;
    }
  }
}

}  // namespace dsaa::gige
