// Radar codec and model throughput. Prints figures; asserts nothing.
//   build/bench/bench_radar
#include <benchmark/benchmark.h>

#include <random>

#include "dsaa/radar/protocol.hpp"
#include "dsaa/radar/radar_model.hpp"

using namespace dsaa::radar;

namespace {
PlotBatch full_batch(std::size_t n) {
  PlotBatch b;
  b.scan_id = 1;
  b.scan_start_ns = 1;
  b.scan_end_ns = 2;
  Plot p;
  p.sample_time_ns = 1;
  p.range_m = 1000;
  p.range_sigma_m = 7;
  p.azimuth_sigma_rad = p.elevation_sigma_rad = 0.03;
  p.range_rate_sigma_mps = 1;
  b.plots.assign(n, p);
  return b;
}
}  // namespace

static void BM_EncodeBatch(benchmark::State& s) {
  const PlotBatch b = full_batch(static_cast<std::size_t>(s.range(0)));
  uint32_t seq = 0;
  for (auto _ : s) benchmark::DoNotOptimize(encode(b, ++seq));
  s.SetBytesProcessed(static_cast<int64_t>(s.iterations()) * static_cast<int64_t>(encode(b, 0).size()));
}
BENCHMARK(BM_EncodeBatch)->Arg(1)->Arg(16)->Arg(256);

static void BM_DecodeStream(benchmark::State& s) {
  std::vector<uint8_t> bytes;
  for (uint32_t i = 0; i < 100; ++i) {
    auto f = encode(full_batch(static_cast<std::size_t>(s.range(0))), i);
    bytes.insert(bytes.end(), f.begin(), f.end());
  }
  for (auto _ : s) {
    StreamDecoder d;
    std::size_t frames = 0;
    for (std::size_t off = 0; off < bytes.size(); off += 4096) {
      d.feed(bytes.data() + off, std::min<std::size_t>(4096, bytes.size() - off));
      while (auto r = d.next()) frames += std::holds_alternative<Frame>(*r);
    }
    benchmark::DoNotOptimize(frames);
  }
  s.SetBytesProcessed(static_cast<int64_t>(s.iterations()) * static_cast<int64_t>(bytes.size()));
}
BENCHMARK(BM_DecodeStream)->Arg(1)->Arg(16)->Arg(256);

static void BM_DecodeGarbage(benchmark::State& s) {
  std::vector<uint8_t> bytes(1 << 20);
  std::mt19937 rng(1);
  for (auto& b : bytes) b = static_cast<uint8_t>(rng());
  for (auto _ : s) {
    StreamDecoder d;
    for (std::size_t off = 0; off < bytes.size(); off += 65536) {
      d.feed(bytes.data() + off, 65536);
      while (auto r = d.next()) benchmark::DoNotOptimize(r);
    }
  }
  s.SetBytesProcessed(static_cast<int64_t>(s.iterations()) * static_cast<int64_t>(bytes.size()));
}
BENCHMARK(BM_DecodeGarbage);

// One 50 Hz truth step of the beam-sweep model with N targets and clutter.
static void BM_ModelUpdate(benchmark::State& s) {
  RadarModel m(RadarModelConfig{}, 1);
  Scene sc;
  sc.ownship.height_agl_m = 100;
  for (int i = 0; i < s.range(0); ++i) {
    Target t;
    t.id = static_cast<uint32_t>(i + 1);
    t.position_ned_m = dsaa::core::Vec3(500.0 + 40.0 * i, 30.0 * i - 300.0, -10.0);
    sc.targets.push_back(t);
  }
  int64_t t = 1;
  for (auto _ : s) {
    sc.time_ns = (t += 20'000'000);
    benchmark::DoNotOptimize(m.update(sc));
  }
}
BENCHMARK(BM_ModelUpdate)->Arg(1)->Arg(32);

BENCHMARK_MAIN();
