// CPU cost of capture + publish for the four camera streams at full rate (rendering excluded)
// and image transport latency to a DDS subscriber, p50 / p99.
//
// A forked child serves four GigE Vision devices (127.0.0.11-14: pan and colour 1280x960 at
// 10 Hz, two IR 320x240 Mono16 at 30 Hz) with fixed frames, so no rendering cost enters; four
// `camera` service processes capture and publish; this process subscribes to the four image
// topics. CPU: /proc of the four camera processes over the measuring window, in % of one core.
// Latency: subscriber reception (wall clock) minus the frame's device timestamp (the device is
// on this host: device time is host time) and minus the camera's receive time.
#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "dsaa/core/stats.hpp"
#include "dsaa/gige/device_server.hpp"
#include "dsaa/runtime/participant.hpp"
#include "dsaa/runtime/process.hpp"
#include "dsaa_msgs/CameraPubSubTypes.h"

using namespace dsaa;

namespace {

struct Cam {
  const char* id;
  const char* modality;
  const char* address;
  gige::PixelFormat format;
  int w, h;
  double rate;
  const char* model;
};
const Cam kCams[] = {
    {"pan", "panchromatic", "127.0.0.11", gige::PixelFormat::Mono8, 1280, 960, 10,
     "{width_px: 1280, height_px: 960, fx_px: 1434.115, fy_px: 1436.389, cx_px: 643.563, cy_px: 473.611}"},
    {"color", "color", "127.0.0.12", gige::PixelFormat::BayerRG8, 1280, 960, 10,
     "{width_px: 1280, height_px: 960, fx_px: 1448.752, fy_px: 1451.470, cx_px: 644.576, cy_px: 483.668}"},
    {"ir_left", "thermal", "127.0.0.13", gige::PixelFormat::Mono16, 320, 240, 30,
     "{width_px: 320, height_px: 240, fx_px: 752.741, fy_px: 757.650, cx_px: 159.5, cy_px: 119.5}"},
    {"ir_right", "thermal", "127.0.0.14", gige::PixelFormat::Mono16, 320, 240, 30,
     "{width_px: 320, height_px: 240, fx_px: 752.741, fy_px: 757.650, cx_px: 159.5, cy_px: 119.5}"},
};

pid_t fork_devices() {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  prctl(PR_SET_PDEATHSIG, SIGTERM);  // never outlive the benchmark
  core::SystemClock clock;
  std::vector<std::unique_ptr<gige::DeviceServer>> servers;
  for (const Cam& c : kCams) {
    gige::ServerConfig s;
    s.address = c.address;
    s.serial = std::string("B-") + c.id;
    s.width = c.w;
    s.height = c.h;
    s.pixel_format = c.format;
    s.frame_rate_hz = c.rate;
    auto frame = std::make_shared<std::vector<uint8_t>>(
        static_cast<std::size_t>(c.w) * c.h * gige::bytes_per_pixel(c.format));
    for (std::size_t k = 0; k < frame->size(); ++k) (*frame)[k] = static_cast<uint8_t>(k * 13);
    servers.push_back(std::make_unique<gige::DeviceServer>(
        s, [frame, w = c.w](const gige::FrameRequest& r, uint8_t* d, std::size_t n) {
          gige::copy_region(frame->data(), w, r, d, n);
        },
        clock));
  }
  pause();
  _exit(0);
}

void BM_FourCameraServices(benchmark::State& state) {
  for (const Cam& c : kCams)
    if (!gige::address_on_interface(c.address)) {
      state.SkipWithError("loopback aliases 127.0.0.11..14 missing: services/scene_projector/setup_loopback.sh");
      return;
    }
  const int domain = 200 + static_cast<int>(getpid() % 30);  // the runtime accepts 0 .. 232
  const std::string qos = std::string(DSAA_SOURCE_DIR) + "/deploy/qos/dsaa_qos.xml";
  const pid_t devices = fork_devices();
  std::vector<runtime::ChildProcess> services;
  for (const Cam& c : kCams) {
    const std::string path = "/tmp/dsaa_bench_camera_" + std::string(c.id) + ".yaml";
    std::ofstream(path) << "service: {name: camera." << c.id << "}\ndds: {domain_id: " << domain
                        << ", qos_file: " << qos << "}\nlog: {level: warn}\ncamera:\n  id: " << c.id
                        << "\n  modality: " << c.modality << "\n  device: " << c.address
                        << "\n  pixel_format: " << gige::to_string(c.format) << "\n  frame_rate_hz: " << c.rate
                        << "\n  exposure_s: 0.005\n  model: " << c.model << "\n";
    services.push_back(runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/camera", "--config", path},
                                                    "/tmp/dsaa_bench_camera_" + std::string(c.id) + ".log"));
  }
  runtime::Participant dds("bench_camera", domain, qos, "", {}, runtime::security_from_env("harness"));
  std::mutex m;
  std::vector<double> from_device_s, from_receive_s;
  uint64_t received = 0;
  auto on_image = [&](auto& img, const runtime::SampleMeta& meta) {
    std::lock_guard<std::mutex> l(m);
    ++received;
    from_device_s.push_back((meta.reception_timestamp_ns - img.device_timestamp_ns()) * 1e-9);
    from_receive_s.push_back((meta.reception_timestamp_ns - img.receive_time_ns()) * 1e-9);
  };
  std::vector<std::shared_ptr<void>> readers;
  for (const Cam& c : kCams) {
    const std::string topic = std::string("dsaa/camera/") + c.id + "/image";
    if (c.format == gige::PixelFormat::Mono16)
      readers.push_back(dds.reader<msg::ImageThermalPubSubType>(topic, "image",
          [&](const msg::ImageThermal& i, const runtime::SampleMeta& mt) { on_image(i, mt); }));
    else
      readers.push_back(dds.reader<msg::ImageVisiblePubSubType>(topic, "image",
          [&](const msg::ImageVisible& i, const runtime::SampleMeta& mt) { on_image(i, mt); }));
  }
  std::this_thread::sleep_for(std::chrono::seconds(6));  // connect, match, settle
  {
    std::lock_guard<std::mutex> l(m);
    from_device_s.clear();
    from_receive_s.clear();
    received = 0;
  }
  for (auto _ : state) {
    std::vector<runtime::ProcSample> a;
    for (auto& s : services) a.push_back(runtime::sample_process(s.pid()).value_or(runtime::ProcSample{}));
    const auto t0 = std::chrono::steady_clock::now();
    std::this_thread::sleep_for(std::chrono::seconds(static_cast<int>(state.range(0))));
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double cpu = 0;
    for (std::size_t i = 0; i < services.size(); ++i) {
      const auto b = runtime::sample_process(services[i].pid());
      if (b) {
        const double pct = runtime::cpu_percent(a[i], *b);
        cpu += pct;
        state.counters[std::string("cpu_pct_") + kCams[i].id] = pct;
      }
    }
    state.SetIterationTime(wall);
    state.counters["cpu_pct_four_cameras"] = cpu;
    std::lock_guard<std::mutex> l(m);
    state.counters["images_per_s"] = received / wall;
    state.counters["lat_device_p50_ms"] = 1e3 * core::percentile(from_device_s, 50);
    state.counters["lat_device_p99_ms"] = 1e3 * core::percentile(from_device_s, 99);
    state.counters["lat_receive_p50_ms"] = 1e3 * core::percentile(from_receive_s, 50);
    state.counters["lat_receive_p99_ms"] = 1e3 * core::percentile(from_receive_s, 99);
  }
  readers.clear();
  for (auto& s : services) s.stop();
  kill(devices, SIGTERM);
  waitpid(devices, nullptr, 0);
}

}  // namespace

BENCHMARK(BM_FourCameraServices)->Arg(20)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);
BENCHMARK_MAIN();
