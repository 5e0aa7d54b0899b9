// Render time per frame per camera type (pan 1280x960 Mono8, colour 1280x960 Bayer RG8, IR
// 320x240 Mono16) and for a 150x100 search window (thesis 6.1.1). Wall-clock time; the renderer
// spreads rows over OpenCV's thread pool (set OPENCV_FOR_THREADS_NUM=1 for one thread).
// The reference_* cases time the renderer before issue 18 (test/reference_renderer.cpp, the old
// code verbatim) in the same run, so the speed-up is measured under the same machine load.
// Run: OPENCV_FOR_THREADS_NUM=1 build/bench/bench_render --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "../test/reference_renderer.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/render/renderer.hpp"

namespace {

using namespace dsaa::render;
using dsaa::core::deg_to_rad;
using dsaa::core::Vec3;
using dsaa::vision::CameraModel;

Scene encounter(double cloud_cover) {
  Scene s;
  s.pose.height_agl_m = 1000;
  s.pose.pitch_rad = deg_to_rad(1.5);
  s.environment.cloud_cover = cloud_cover;
  s.environment.sun.azimuth_ned_rad = deg_to_rad(140);
  s.environment.sun.elevation_rad = deg_to_rad(35);
  Intruder a;
  a.position_ned_m = Vec3(1200, 60, -40);
  a.velocity_ned_mps = Vec3(-50, 0, 0);
  Intruder b;
  b.type = AircraftType::kB737_800;
  b.position_ned_m = Vec3(5000, -900, -350);
  b.velocity_ned_mps = Vec3(20, 150, 0);
  s.intruders = {a, b};
  return s;
}

const Renderer& renderer(Modality m) {
  static const Renderer pan(CameraModel::panchromatic_default(), SensorModel{});
  static const Renderer col(CameraModel::panchromatic_default(), [] {
    SensorModel s;
    s.modality = Modality::kColor;
    return s;
  }());
  static const Renderer ir(CameraModel::from_fov(320, 240, deg_to_rad(24), deg_to_rad(18)), [] {
    SensorModel s;
    s.modality = Modality::kThermal;
    return s;
  }());
  return m == Modality::kPanchromatic ? pan : m == Modality::kColor ? col : ir;
}

// The own-ship turns by 1e-7 rad a frame, so every frame renders its texture nodes (a frame with
// the attitude, height and environment of the one before reuses them: frame_static).
void frame(benchmark::State& st, Modality m, double cloud) {
  const Renderer& r = renderer(m);
  Scene s = encounter(cloud);
  uint64_t k = 0;
  for (auto _ : st) {
    s.pose.heading_rad = 1e-7 * static_cast<double>(k);
    benchmark::DoNotOptimize(r.render(s, k++).image.data);
  }
  st.counters["px"] = r.camera().width() * r.camera().height();
}

void frame_static(benchmark::State& st, Modality m, double cloud) {
  const Renderer& r = renderer(m);
  const Scene s = encounter(cloud);
  uint64_t k = 0;
  for (auto _ : st) benchmark::DoNotOptimize(r.render(s, k++).image.data);
}

void reference_frame(benchmark::State& st, Modality m, double cloud) {
  // The same camera and sensor as the fast case of that modality (one renderer per modality).
  static std::map<Modality, std::unique_ptr<reference::Renderer>> old;
  auto& slot = old[m];
  if (!slot) slot = std::make_unique<reference::Renderer>(renderer(m).camera(), renderer(m).sensor());
  const reference::Renderer& r = *slot;
  const Scene s = encounter(cloud);
  uint64_t k = 0;
  for (auto _ : st) benchmark::DoNotOptimize(r.render(s, k++).image.data);
}

void window(benchmark::State& st, Modality m) {
  const Renderer& r = renderer(m);
  Scene s = encounter(0.5);
  const auto t = r.render(s, 0).truth[0];
  const cv::Rect roi(static_cast<int>(t.projected_px.x()) - 75, static_cast<int>(t.projected_px.y()) - 50, 150, 100);
  uint64_t k = 0;
  for (auto _ : st) {
    s.pose.heading_rad = 1e-7 * static_cast<double>(k);  // no node reuse (see frame)
    benchmark::DoNotOptimize(r.render_window(s, k++, roi).image.data);
  }
}

}  // namespace

BENCHMARK_CAPTURE(frame, pan_clear, Modality::kPanchromatic, 0.0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(frame, pan_cloudy, Modality::kPanchromatic, 0.5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(frame, color_cloudy, Modality::kColor, 0.5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(frame, ir_cloudy, Modality::kThermal, 0.5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(frame_static, pan_clear, Modality::kPanchromatic, 0.0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(frame_static, color_cloudy, Modality::kColor, 0.5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(frame_static, ir_cloudy, Modality::kThermal, 0.5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(reference_frame, pan_clear, Modality::kPanchromatic, 0.0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(reference_frame, ir_cloudy, Modality::kThermal, 0.5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(window, pan_150x100, Modality::kPanchromatic)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK_CAPTURE(window, ir_150x100, Modality::kThermal)->Unit(benchmark::kMicrosecond)->UseRealTime();

BENCHMARK_MAIN();
