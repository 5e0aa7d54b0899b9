// scene_projector — the laboratory sky of thesis 5.1.4-5.1.5 without the monitor: for each
// camera it renders the view from simulation truth (dsaa_render) and serves it as a GigE Vision
// device on the camera's own loopback address (dsaa_gige, Aravis fake camera), at the camera's
// resolution, pixel format and rate, so the camera services run their flight capture path.
// Publishes what each served frame shows on dsaa/sim/camera/<id>/truth. README.md here.
#include <arpa/inet.h>

#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "dsaa/camera/camera_settings.hpp"
#include "dsaa/gige/device_server.hpp"
#include "dsaa/render/renderer.hpp"
#include "dsaa/runtime/service.hpp"
#include "dsaa_msgs/CameraPubSubTypes.h"
#include "dsaa_msgs/SimPubSubTypes.h"
#include "projection.hpp"

using namespace dsaa;

namespace {

// The scene every camera renders: the latest truth, or the default scene before any arrives.
class SceneSource {
 public:
  SceneSource(render::Scene initial) : scene_(std::move(initial)) {}
  void set(render::Scene s, double sim_time_s) {
    std::lock_guard<std::mutex> lock(m_);
    scene_ = std::move(s);
    sim_time_s_ = sim_time_s;
  }
  std::pair<render::Scene, double> get() const {
    std::lock_guard<std::mutex> lock(m_);
    return {scene_, sim_time_s_};
  }

 private:
  mutable std::mutex m_;
  render::Scene scene_;
  double sim_time_s_ = NAN;
};

// The projector's device clock in simulation: scenario time, extrapolated at rate 1 from the
// latest truth sample (so image sample times share the time base of all other messages), or
// wall time before any truth arrives / when device_clock is "wall".
class ScenarioClock final : public core::Clock {
 public:
  explicit ScenarioClock(const core::Clock& wall, bool follow_truth) : wall_(wall), follow_(follow_truth) {}
  void anchor(int64_t truth_ns, int64_t wall_ns) {
    if (!follow_) return;
    std::lock_guard<std::mutex> lock(m_);
    truth_ns_ = truth_ns;
    wall_ns_ = wall_ns;
    anchored_ = true;
  }
  int64_t now_ns() const override {
    const int64_t w = wall_.now_ns();
    std::lock_guard<std::mutex> lock(m_);
    return anchored_ ? truth_ns_ + (w - wall_ns_) : w;
  }

 private:
  const core::Clock& wall_;
  bool follow_;
  mutable std::mutex m_;
  bool anchored_ = false;
  int64_t truth_ns_ = 0, wall_ns_ = 0;
};

struct ProjectedCamera {
  camera::CameraSettings settings;
  std::unique_ptr<render::Renderer> renderer;
  std::shared_ptr<runtime::Writer<msg::CameraFrameTruth>> truth_writer;
  std::unique_ptr<gige::DeviceServer> server;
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
    p.check_keys({"ground_elevation_m", "default_height_agl_m", "truth_topic_prefix",
                  "device_clock", "environment", "cameras"});
    ScenarioClock device_clock(svc.wall_clock(),
                               p.get_enum("device_clock", {"scenario", "wall"}, "scenario") == "scenario");
    const double ground_elevation_m = p.get_range("ground_elevation_m", -500, 9000, 0.0);
    const double default_height_m = p.get_range("default_height_agl_m", 0, 20000, 1000.0);
    const std::string truth_prefix = p.get<std::string>("truth_topic_prefix", "dsaa/sim/camera");
    render::Environment environment;
    if (auto e = p.optional_child("environment")) environment = render::environment_from_config(*e);
    render::validate(environment);
    SceneSource scenes(projector::default_scene(environment, default_height_m));

    std::vector<std::unique_ptr<ProjectedCamera>> cameras;
    for (const auto& c : p.list("cameras")) {
      c.check_keys({"camera_config", "serial", "packet_loss", "sensor"});
      auto cam = std::make_unique<ProjectedCamera>(ProjectedCamera{
          camera::load_camera_settings(
              config::Config::load_file(svc.resolve_path(c.get<std::string>("camera_config")))
                  .child("camera")),
          nullptr, nullptr, nullptr});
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
      auto source = [raw, &scenes, &svc, frames_name](const gige::FrameRequest& r, uint8_t* data,
                                                      std::size_t size) {
        const auto [scene, sim_time_s] = scenes.get();
        try {
          const auto result =
              raw->renderer->render_window(scene, r.frame_id, cv::Rect(r.x, r.y, r.width, r.height));
          if (!projector::copy_image(result.image, data, size)) {
            svc.counters().add("err.size." + raw->settings.id);
            return;
          }
          auto truth = projector::frame_truth(raw->settings.id, r.frame_id, r.device_time_ns,
                                              sim_time_s, r.frame_id, result);
          raw->truth_writer->publish(truth);
          svc.counters().add(frames_name);
        } catch (const std::exception& e) {
          svc.counters().add("err.render." + raw->settings.id);
          svc.log().error("camera {}: frame {}: {}", raw->settings.id, r.frame_id, e.what());
        }
      };
      cam->server = std::make_unique<gige::DeviceServer>(sc, source, device_clock);
      svc.log().info("serving {} ({} {}x{} {} at {} Hz, packet loss {}) on {}", cam->settings.id,
                     camera::to_string(cam->settings.modality), sc.width, sc.height,
                     gige::to_string(sc.pixel_format), sc.frame_rate_hz, sc.packet_loss, sc.address);
      cameras.push_back(std::move(cam));
    }
    if (cameras.empty()) p.fail("cameras", "lists no camera");

    std::atomic<int64_t> last_truth_ns{0};
    auto reader = svc.reader<msg::SimTruthPubSubType>(
        svc.topic("truth", "dsaa/sim/truth"), "truth",
        [&](const msg::SimTruth& t, const runtime::SampleMeta& meta) {
          try {
            scenes.set(projector::scene_from_truth(t, environment, ground_elevation_m), t.sim_time_s());
            device_clock.anchor(t.header().sample_time_ns(), meta.reception_timestamp_ns);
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
    cameras.clear();  // stop serving before the participant goes away
  });
}
