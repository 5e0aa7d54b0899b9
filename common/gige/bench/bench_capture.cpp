// CPU cost of GigE Vision capture (Aravis GVSP receive + buffer hand-over) for the four DSAA
// streams at full rate. The devices run in a forked child process so that the parent's CPU time
// (getrusage RUSAGE_SELF) is the capture cost alone. Needs loopback addresses 127.0.0.11..14
// (services/scene_projector/setup_loopback.sh).
#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <memory>
#include <thread>
#include <vector>

#include "dsaa/gige/capture_client.hpp"
#include "dsaa/gige/device_server.hpp"

using namespace dsaa;
using namespace dsaa::gige;

namespace {

struct Stream {
  const char* address;
  int width, height;
  PixelFormat format;
  double rate_hz;
};
const Stream kStreams[] = {
    {"127.0.0.11", 1280, 960, PixelFormat::Mono8, 10.0},
    {"127.0.0.12", 1280, 960, PixelFormat::BayerRG8, 10.0},
    {"127.0.0.13", 320, 240, PixelFormat::Mono16, 30.0},
    {"127.0.0.14", 320, 240, PixelFormat::Mono16, 30.0},
};

double cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

pid_t fork_devices(int n) {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  prctl(PR_SET_PDEATHSIG, SIGTERM);  // never outlive the benchmark
  core::SystemClock clock;
  std::vector<std::unique_ptr<DeviceServer>> servers;
  for (int i = 0; i < n; ++i) {
    const Stream& s = kStreams[i];
    ServerConfig c;
    c.address = s.address;
    c.serial = "BENCH" + std::to_string(i);
    c.width = s.width;
    c.height = s.height;
    c.pixel_format = s.format;
    c.frame_rate_hz = s.rate_hz;
    auto frame = std::make_shared<std::vector<uint8_t>>(
        static_cast<std::size_t>(s.width) * s.height * bytes_per_pixel(s.format));
    for (std::size_t k = 0; k < frame->size(); ++k) (*frame)[k] = static_cast<uint8_t>(k * 31);
    servers.push_back(std::make_unique<DeviceServer>(
        c,
        [frame, w = s.width](const FrameRequest& r, uint8_t* d, std::size_t n) {
          copy_region(frame->data(), w, r, d, n);
        },
        clock));
  }
  pause();  // until the parent kills us
  _exit(0);
}

void BM_CaptureFourStreams(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  for (int i = 0; i < n; ++i)
    if (!address_on_interface(kStreams[i].address)) {
      state.SkipWithError("loopback aliases 127.0.0.11..14 missing: run "
                          "services/scene_projector/setup_loopback.sh");
      return;
    }
  const pid_t child = fork_devices(n);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  core::SystemClock clock;
  std::vector<std::unique_ptr<CaptureClient>> clients;
  std::atomic<uint64_t> frames{0};
  std::atomic<uint64_t> bytes{0};
  for (int i = 0; i < n; ++i) {
    CaptureConfig c;
    c.device = kStreams[i].address;
    c.pixel_format = kStreams[i].format;
    c.frame_rate_hz = kStreams[i].rate_hz;
    c.exposure_s = 0.005;
    c.packet_resend = false;
    clients.push_back(std::make_unique<CaptureClient>(c, clock));
    clients.back()->start([&](const Frame& f) {
      frames++;
      bytes += f.size;
    });
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));  // connected and streaming
  for (auto _ : state) {
    const double c0 = cpu_s();
    const uint64_t f0 = frames;
    const auto t0 = std::chrono::steady_clock::now();
    std::this_thread::sleep_for(std::chrono::seconds(5));
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(wall);
    state.counters["cpu_pct_of_one_core"] = 100.0 * (cpu_s() - c0) / wall;
    state.counters["frames_per_s"] = (frames - f0) / wall;
  }
  uint64_t dropped = 0;
  for (auto& c : clients) {
    const auto s = c->stats();
    dropped += s.incomplete + s.missed + s.underruns;
    c->stop();
  }
  state.counters["dropped"] = static_cast<double>(dropped);
  clients.clear();
  kill(child, SIGTERM);
  waitpid(child, nullptr, 0);
}

}  // namespace

BENCHMARK(BM_CaptureFourStreams)->Arg(1)->Arg(4)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);
BENCHMARK_MAIN();
