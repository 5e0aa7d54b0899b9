// The EO answer's cost (issue 13): one request through eo::Processor on frames held in its
// frame store, as the eo_detection service runs it. Goals: the answer incl. multi-frame work
// <= 1 ms CPU per cue; whole-frame detection <= 2 ms per 1280 x 960 frame on one core.
//   - acquisition: a radar-only cue (1.5 deg sigma: a ~250 px region), 16 frames integrated;
//     on empty sky the rate bank runs as well (and within fallback_max_range_m the single-frame look)
//   - locked: an EO-aided cue (0.05 deg sigma: the minimum region), 16 frames
//   - thesis window: the 150 x 100 window law, edge labeling, one frame
//   - whole frame: the small-target stage over the whole 1280 x 960 frame, one frame
// Settings: deploy/config/eo_detection.yaml as the service loads it (the panchromatic camera
// answers: first in the configured order, its field of view holds every cue here).
// Frames: sky at 150 DN with a smooth gradient, Gaussian noise of 2 DN, a faint 3 x 2 px target.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "dsaa/config/config.hpp"
#include "dsaa/core/frames.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/eo/processor.hpp"

using namespace dsaa;

namespace {

constexpr int64_t kT0 = 1'000'000'000'000LL;
constexpr int64_t kFrameNs = 100'000'000;  // 10 Hz

// The deployed settings, read as the service reads them (deploy/config/eo_detection.yaml through
// eo::load_eo_config): the bench cannot drift from the deploy config.
eo::EoConfig deployed() {
  return eo::load_eo_config(config::Config::load_file(std::string(DSAA_DEPLOY_DIR) + "/config/eo_detection.yaml"));
}

// The deployed config with the thesis's window law and edge labeling only (no small-target stage).
eo::EoConfig thesis_window() {
  eo::EoConfig c = deployed();
  for (auto& cam : c.cameras) {
    cam.detector.region.mode = vision::RegionMode::ThesisWindow;
    cam.detector.small_target.max_span_px = 0;
  }
  return c;
}

std::shared_ptr<eo::StoreFrameSource> frames() {
  static std::shared_ptr<eo::StoreFrameSource> src = [] {
    auto s = std::make_shared<eo::StoreFrameSource>(1, 18);
    for (int k = 0; k < 16; ++k) {
      cv::Mat1f f(960, 1280);
      for (int r = 0; r < f.rows; ++r)
        for (int c = 0; c < f.cols; ++c) f(r, c) = 150.0f + 0.01f * c - 0.02f * r;
      cv::Mat1f noise(f.size());
      cv::RNG(k + 1).fill(noise, cv::RNG::NORMAL, 0, 2);
      f += noise;
      f(cv::Rect(700, 420, 3, 2)) += 6.0f;
      vision::Frame fr;
      f.convertTo(fr.image, CV_8U);
      fr.sample_time_ns = kT0 - (15 - k) * kFrameNs;
      s->push(0, fr);
    }
    return s;
  }();
  return src;
}

eo::Request cue(double sigma_deg, double range_m) {
  const auto cam = vision::CameraModel::panchromatic_default();
  const core::Rae rae = core::cartesian_to_rae(cam.pixel_to_brf_ray({701, 420.5}));
  eo::Request q;
  q.request_id = 1;
  q.track_id = 1;
  q.t_ns = kT0;
  q.range_m = range_m;
  q.azimuth_rad = rae.azimuth_rad;
  q.elevation_rad = rae.elevation_rad;
  q.range_sigma_m = 20;
  q.azimuth_sigma_rad = q.elevation_sigma_rad = core::deg_to_rad(sigma_deg);
  // Level flight at 1000 m over flat ground: the true horizon (about 1 deg below the boresight)
  // crosses the acquisition regions, so the horizon test runs as in flight.
  q.ownship_alt_m = 1000;
  q.ownship_pitch_rad = q.ownship_roll_rad = 0;
  return q;
}

void run(benchmark::State& st, eo::Processor& p, const eo::Request& q) {
  auto src = frames();
  int detected = 0;
  for (auto _ : st) {
    const eo::Answer a = p.answer(q, *src);
    detected += a.status == eo::Status::Detected;
    benchmark::DoNotOptimize(a.azimuth_rad);
  }
  st.counters["detected"] = benchmark::Counter(detected, benchmark::Counter::kAvgIterations);
}

void BM_Answer_Acquisition(benchmark::State& st) {
  eo::Processor p(deployed());
  run(st, p, cue(1.5, 2800));
}
BENCHMARK(BM_Answer_Acquisition)->Unit(benchmark::kMicrosecond);

// The same region on empty sky: the integration finds nothing, so the single-frame look runs too.
void BM_Answer_AcquisitionEmptySky(benchmark::State& st) {
  eo::Processor p(deployed());
  auto q = cue(1.5, 2800);
  q.elevation_rad -= dsaa::core::deg_to_rad(8);  // 8 deg below the target: sky only
  run(st, p, q);
}
BENCHMARK(BM_Answer_AcquisitionEmptySky)->Unit(benchmark::kMicrosecond);

// The same at 1.5 km: within fallback_max_range_m the single-frame look follows the bank.
void BM_Answer_AcquisitionEmptySkyNear(benchmark::State& st) {
  eo::Processor p(deployed());
  auto q = cue(1.5, 1500);
  q.elevation_rad -= dsaa::core::deg_to_rad(8);
  run(st, p, q);
}
BENCHMARK(BM_Answer_AcquisitionEmptySkyNear)->Unit(benchmark::kMicrosecond);

// The same, the cue's sigma changing from one request to the next (1.40 .. 1.60 deg in 9 steps) as a
// track's covariance does in flight: every region a new size (the working buffers must not be
// allocated anew per cue).
void BM_Answer_AcquisitionEmptySkyNearVarying(benchmark::State& st) {
  eo::Processor p(deployed());
  auto src = frames();
  int k = 0;
  for (auto _ : st) {
    auto q = cue(1.40 + 0.025 * (k++ % 9), 1500);
    q.elevation_rad -= dsaa::core::deg_to_rad(8);
    const eo::Answer a = p.answer(q, *src);
    benchmark::DoNotOptimize(a.azimuth_rad);
  }
}
BENCHMARK(BM_Answer_AcquisitionEmptySkyNearVarying)->Unit(benchmark::kMicrosecond);

void BM_Answer_Locked(benchmark::State& st) {
  eo::Processor p(deployed());
  run(st, p, cue(0.05, 2800));
}
BENCHMARK(BM_Answer_Locked)->Unit(benchmark::kMicrosecond);

void BM_Answer_ThesisWindow(benchmark::State& st) {
  eo::Processor p(thesis_window());
  run(st, p, cue(1.5, 1500));
}
BENCHMARK(BM_Answer_ThesisWindow)->Unit(benchmark::kMicrosecond);

void BM_SmallTarget_WholeFrame(benchmark::State& st) {
  const vision::SmallTargetParams sp = deployed().cameras.front().detector.small_target;
  const vision::Window whole{0, 0, 1280, 960};
  std::vector<vision::ShiftedFrame> f{{frames()->frame(0, kT0, {})->image, {0, 0}, {0, 0}}};
  for (auto _ : st) {
    auto r = vision::detect_small_targets(f, whole, sp, 1.0);
    benchmark::DoNotOptimize(r.blobs.data());
  }
}
BENCHMARK(BM_SmallTarget_WholeFrame)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
