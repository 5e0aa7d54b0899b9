// scene_projector — the laboratory sky of thesis 5.1.4-5.1.5 without the monitor: for each
// camera it renders the view from simulation truth (dsaa_render) and serves it as a GigE Vision
// device on the camera's own loopback address (dsaa_gige, Aravis fake camera), at the camera's
// resolution, pixel format and rate, so the camera services run their flight capture path.
// Publishes what each served frame shows on dsaa/sim/camera/<id>/truth. README.md here.
#include <arpa/inet.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "dsaa/camera/camera_settings.hpp"
#include "dsaa/gige/device_server.hpp"
#include "dsaa/render/renderer.hpp"
#include "dsaa/render/truth_scene.hpp"
#include "dsaa/runtime/service.hpp"
#include "dsaa/runtime/truth_convert.hpp"
#include "dsaa_msgs/CameraPubSubTypes.h"
#include "dsaa_msgs/SimPubSubTypes.h"
#include "frame_handover.hpp"
#include "projection.hpp"

using namespace dsaa;

namespace {

// Rendering runs on its own thread per camera, paced by the device (projector::FrameHandOver):
// every frame the device serves is then a render of its own, showing the scene of max(lead,
// render time) + at most one truth period before it is served, and nothing is rendered while no
// camera streams. The device waits for a late render up to 3/4 of a period (its frame clock,
// multiples of the period, does not drift by it) and only then serves the previous render again
// (counted: repeat.<id>).
struct ProjectedCamera {
  explicit ProjectedCamera(camera::CameraSettings s)
      : settings(std::move(s)), frames(1.0 / settings.capture.frame_rate_hz, mono) {}
  camera::CameraSettings settings;
  core::MonotonicClock mono;
  projector::FrameHandOver frames;
  std::unique_ptr<render::Renderer> renderer;
  std::shared_ptr<runtime::Writer<msg::CameraFrameTruth>> truth_writer;
  std::unique_ptr<gige::DeviceServer> server;
  std::thread render_thread;

  void render(const projector::SceneSource& scenes, uint64_t index) {
    const projector::SceneSource::Snapshot snap = scenes.get();
    auto r = std::make_shared<projector::Rendered>();
    r->result = renderer->render(snap.scene, index);
    r->sim_time_s = snap.sim_time_s;
    r->scene_time_ns = snap.sample_time_ns;
    r->render_index = index;
    frames.put(std::move(r));
  }
  void stop_rendering() {
    frames.stop();
    if (render_thread.joinable()) render_thread.join();
  }
  ~ProjectedCamera() {
    server.reset();  // the device thread may be waiting in take()
    stop_rendering();
  }
};

render::Modality render_modality(camera::Modality m) {
  return m == camera::Modality::Panchromatic ? render::Modality::kPanchromatic
         : m == camera::Modality::Color      ? render::Modality::kColor
                                             : render::Modality::kThermal;
}

}  // namespace

int main(int argc, char** argv) {
  return runtime::run_service(argc, argv, "scene_projector", [](runtime::Service& svc) {
    const auto p = svc.config().child("projector");
    sim::refuse_ground_key(p, "ground_elevation_m");
    p.check_keys({"default_height_agl_m", "truth_topic_prefix", "device_clock", "environment", "cameras"});
    // device_clock scenario: a frame carries the stamp of the truth it shows (below); the device
    // clock itself is the wall clock, which stamps the default scene before the first truth.
    const bool stamp_scene = p.get_enum("device_clock", {"scenario", "wall"}, "scenario") == "scenario";
    const double default_height_m = p.get_range("default_height_agl_m", 0, 20000, 1000.0);
    const std::string truth_prefix = p.get<std::string>("truth_topic_prefix", "dsaa/sim/camera");
    render::Environment environment;
    if (auto e = p.optional_child("environment")) environment = render::environment_from_config(*e);
    render::validate(environment);
    projector::SceneSource scenes(projector::default_scene(environment, default_height_m));

    std::vector<std::unique_ptr<ProjectedCamera>> cameras;
    for (const auto& c : p.list("cameras")) {
      c.check_keys({"camera_config", "serial", "packet_loss", "sensor"});
      auto cam = std::make_unique<ProjectedCamera>(camera::load_camera_settings(
          config::Config::load_file(svc.resolve_path(c.get<std::string>("camera_config")))
              .child("camera")));
      render::SensorModel sensor;
      sensor.modality = render_modality(cam->settings.modality);
      if (auto s = c.optional_child("sensor")) {
        sensor = render::sensor_from_config(*s);
        if (sensor.modality != render_modality(cam->settings.modality))
          s->fail("modality", std::string("does not match the ") +
                                  camera::to_string(cam->settings.modality) + " camera '" +
                                  cam->settings.id + "'");
      }
      cam->renderer = std::make_unique<render::Renderer>(cam->settings.model, sensor);
      cam->truth_writer = svc.writer<msg::CameraFrameTruthPubSubType>(
          truth_prefix + "/" + cam->settings.id + "/truth", "event_reliable");

      gige::ServerConfig sc;
      sc.address = cam->settings.capture.device;
      in_addr a{};
      if (inet_pton(AF_INET, sc.address.c_str(), &a) != 1)
        c.fail("camera_config", "camera '" + cam->settings.id + "' device '" + sc.address +
                                    "' must be a dotted IPv4 address for the projector to serve it");
      sc.serial = c.get<std::string>("serial", "DSAA-" + cam->settings.id);
      sc.model = "DSAA scene projector " + cam->settings.id;
      sc.width = cam->settings.model.width();
      sc.height = cam->settings.model.height();
      sc.pixel_format = cam->settings.capture.pixel_format;
      sc.frame_rate_hz = cam->settings.capture.frame_rate_hz;
      sc.exposure_s = cam->settings.capture.exposure_s;
      sc.packet_loss = c.get_range("packet_loss", 0.0, 0.99, 0.0);
      ProjectedCamera* raw = cam.get();
      const std::string frames_name = "out.frames." + cam->settings.id;
      const std::string rendered_name = "rendered." + cam->settings.id;
      const std::string repeat_name = "repeat." + cam->settings.id;
      const auto max_wait = std::chrono::nanoseconds(static_cast<int64_t>(0.75e9 / sc.frame_rate_hz));
      cam->render(scenes, 0);  // the device never serves an unrendered frame
      auto source = [raw, &svc, frames_name, repeat_name, max_wait, stamp_scene](gige::FrameRequest& r, uint8_t* data,
                                                                                 std::size_t size) {
        bool repeat = false;
        const auto frame = raw->frames.take(max_wait, repeat);
        if (repeat) svc.counters().add(repeat_name);
        // The frame shows the world at its truth's time, not at the (later) moment it is
        // served: a stamp at serve time put every EO answer that far behind truth.
        if (stamp_scene && frame->scene_time_ns > 0) r.device_time_ns = frame->scene_time_ns;
        const cv::Rect roi(r.x, r.y, r.width, r.height);
        if ((roi & cv::Rect(0, 0, frame->result.image.cols, frame->result.image.rows)) != roi ||
            !projector::copy_image(frame->result.image(roi), data, size)) {
          svc.counters().add("err.size." + raw->settings.id);
          return;
        }
        auto truth = projector::frame_truth(raw->settings.id, r.frame_id, r.device_time_ns,
                                            frame->sim_time_s, frame->render_index, frame->result);
        raw->truth_writer->publish(truth);
        svc.counters().add(frames_name);
      };
      cam->server = std::make_unique<gige::DeviceServer>(sc, source, svc.wall_clock());
      svc.log().info("serving {} ({} {}x{} {} at {} Hz, packet loss {}) on {}", cam->settings.id,
                     camera::to_string(cam->settings.modality), sc.width, sc.height,
                     gige::to_string(sc.pixel_format), sc.frame_rate_hz, sc.packet_loss, sc.address);
      cam->render_thread = std::thread([raw, &scenes, &svc, rendered_name] {
        for (uint64_t index = 1; raw->frames.wait_for_next(); ++index) {
          const int64_t t0 = raw->mono.now_ns();
          try {
            raw->render(scenes, index);
            svc.counters().add(rendered_name);
          } catch (const std::exception& e) {
            svc.counters().add("err.render." + raw->settings.id);
            svc.log().error("camera {}: render {}: {}", raw->settings.id, index, e.what());
          }
          raw->frames.rendered(raw->mono.now_ns() - t0);
        }
      });
      cameras.push_back(std::move(cam));
    }
    if (cameras.empty()) p.fail("cameras", "lists no camera");

    std::atomic<int64_t> last_truth_ns{0};
    auto reader = svc.reader<msg::SimTruthPubSubType>(
        svc.topic("truth", "dsaa/sim/truth"), "truth",
        [&](const msg::SimTruth& t, const runtime::SampleMeta& meta) {
          try {
            scenes.set(render::scene_from_truth(runtime::truth_from_msg(t), environment), t.sim_time_s(),
                       t.header().sample_time_ns());
            last_truth_ns = meta.reception_timestamp_ns;
          } catch (const std::invalid_argument& e) {
            svc.counters().add("err.truth");
            svc.log().warn("{}", e.what());
          }
        });

    svc.set_state(runtime::State::Degraded, "no truth yet: rendering the default scene");
    svc.run_at(1.0, [&] {
      const bool fresh = last_truth_ns > 0 &&
                         (svc.wall_clock().now_ns() - last_truth_ns.load()) < 2'000'000'000;
      const auto want = fresh ? runtime::State::Running : runtime::State::Degraded;
      if (want != svc.state())
        svc.set_state(want, fresh ? "" : "no fresh truth: rendering the last scene");
    });
    for (auto& c : cameras) {
      c->server.reset();  // stop serving (joins the device thread), then the render thread
      c->stop_rendering();
    }
    cameras.clear();
  });
}
