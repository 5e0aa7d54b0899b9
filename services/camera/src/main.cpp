// camera — one GigE Vision camera (pan, color, ir_left or ir_right, one config each): captures
// through Aravis (dsaa_gige), publishes every frame on dsaa/camera/<id>/image from a loaned,
// plain sample (data sharing: no serialisation, no copy between writer and local readers) and
// the camera's intrinsics/alignment on dsaa/camera/<id>/info (transient local). README.md here.
#include <mutex>
#include <vector>

#include "dsaa/camera/camera_settings.hpp"
#include "dsaa/core/stats.hpp"
#include "dsaa/runtime/service.hpp"
#include "dsaa_msgs/CameraPubSubTypes.h"
#include "image_message.hpp"

using namespace dsaa;

namespace {

template <typename ImagePubSub>
void run_camera(runtime::Service& svc, const camera::CameraSettings& settings) {
  using Image = typename ImagePubSub::type;
  const std::string image_topic = svc.topic("image", "dsaa/camera/" + settings.id + "/image");
  const std::string info_topic = svc.topic("info", "dsaa/camera/" + settings.id + "/info");
  auto info_writer = svc.writer<msg::CameraInfoPubSubType>(info_topic, "latched");
  auto image_writer = svc.writer<ImagePubSub>(image_topic, "image");
  auto info = camera::camera_info(settings, settings.capture.device);
  info.header().sample_time_ns(svc.wall_clock().now_ns());
  info_writer->publish(info);

  auto& counters = svc.counters();
  const std::string out_name = "out." + runtime::topic_counter_name(image_topic);
  std::mutex latency_mutex;
  std::vector<double> latencies_s;  // capture -> publish, this health period
  uint64_t seq = 0;

  gige::CaptureClient client(settings.capture, svc.wall_clock());
  auto on_frame = [&](const gige::Frame& f) {
    Image* m = image_writer->loan();
    if (m == nullptr) {
      counters.add("err.loan");
      return;
    }
    if (!camera::fill_image(*m, f, settings.id, svc.name())) {
      image_writer->discard(m);
      counters.add("err.frame_too_large");
      return;
    }
    m->header().seq(++seq);
    const int64_t now = svc.wall_clock().now_ns();
    m->header().publish_time_ns(now);
    if (image_writer->raw()->write(m)) {
      counters.add(out_name);
    } else {
      image_writer->discard(m);
      counters.add("err.write." + runtime::topic_counter_name(image_topic));
    }
    counters.add("in.frames");
    std::lock_guard<std::mutex> lock(latency_mutex);
    // Device stamp -> publish; with scenario-time stamps only host receive -> publish is a latency.
    const int64_t from = settings.scenario_time ? f.receive_ns : f.device_time_host_ns;
    if (latencies_s.size() < 1000) latencies_s.push_back((now - from) * 1e-9);
  };

  // Startup: an impossible configuration ends the process; an absent device is waited for.
  core::MonotonicClock mono;
  const int64_t give_up = mono.now_ns() + static_cast<int64_t>(settings.startup_timeout_s * 1e9);
  std::string last_error;
  while (!svc.stopping()) {
    try {
      client.connect();
      break;
    } catch (const gige::CaptureConfigError&) {
      throw;
    } catch (const gige::GigeError& e) {
      last_error = e.what();
      if (mono.now_ns() > give_up) break;
      svc.sleep_for(0.25);
    }
  }
  if (!last_error.empty() && client.device_id().empty())
    svc.log().warn("device {} not reachable yet ({}); retrying in the background",
                   settings.capture.device, last_error);
  else
    svc.log().info("{} camera {} on {}: {} {}x{} at {} Hz", camera::to_string(settings.modality),
                   settings.id, client.device_id(), gige::to_string(settings.capture.pixel_format),
                   settings.capture.region.width, settings.capture.region.height,
                   settings.capture.frame_rate_hz);

  std::mutex fatal_mutex;
  std::string fatal;
  client.start(on_frame, [&](const std::string& why) {
    {
      std::lock_guard<std::mutex> lock(fatal_mutex);
      fatal = why;
    }
    svc.request_stop();
  });

  runtime::State shown = runtime::State::Starting;
  std::string shown_message;
  svc.run_at(5.0, [&] {
    const gige::CaptureStats s = client.stats();
    counters.set("frames", s.frames);
    counters.set("drops.incomplete", s.incomplete);
    counters.set("drops.missed", s.missed);
    counters.set("drops.underrun", s.underruns);
    counters.set("link_up", s.link == gige::LinkState::Streaming ? 1 : 0);
    counters.set("link_losses", s.losses);
    counters.set("connects", s.connects);
    std::vector<double> lat;
    {
      std::lock_guard<std::mutex> lock(latency_mutex);
      lat.swap(latencies_s);
    }
    if (!lat.empty()) {
      counters.set("latency_p50_us", static_cast<uint64_t>(core::percentile(lat, 50) * 1e6));
      counters.set("latency_p99_us", static_cast<uint64_t>(core::percentile(lat, 99) * 1e6));
    }
    // Degraded while the device is lost and while it streams nothing usable (packet loss).
    const gige::LinkAssessment link = gige::assess_link(s, svc.wall_clock().now_ns(), settings.capture.stale_frame_s);
    const runtime::State want = link.healthy ? runtime::State::Running : runtime::State::Degraded;
    const std::string& message = link.message;
    if (want != shown || message != shown_message) {
      svc.set_state(want, message.substr(0, 127));
      if (want == runtime::State::Degraded) svc.log().warn("{}", message);
      else svc.log().info("link streaming from {}, complete frames", client.device_id());
      shown = want;
      shown_message = message;
    }
  });
  client.stop();
  std::lock_guard<std::mutex> lock(fatal_mutex);
  if (!fatal.empty()) throw std::runtime_error(fatal);
}

}  // namespace

int main(int argc, char** argv) {
  return runtime::run_service(argc, argv, "camera", [](runtime::Service& svc) {
    const camera::CameraSettings settings = camera::load_camera_settings(svc.config().child("camera"));
    if (settings.modality == camera::Modality::Thermal)
      run_camera<msg::ImageThermalPubSubType>(svc, settings);
    else
      run_camera<msg::ImageVisiblePubSubType>(svc, settings);
  });
}
