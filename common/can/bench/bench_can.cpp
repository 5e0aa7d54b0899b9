// Codec pack + unpack of the whole catalogue in one 50 Hz cycle: the nine NAV frames, the
// manoeuvre pair, the status, kMaxThreatSlots threat pairs and kMaxTrackSlots track pairs
// (the 10 Hz frames counted every cycle: the worst cycle). Target <= 10 us (docs/can.md).
#include <benchmark/benchmark.h>

#include "dsaa/can/codec.hpp"

using namespace dsaa::can;

static void BM_CatalogueCycle(benchmark::State& st) {
  NavData n;
  n.sample_time_us = 1766000000123456;
  n.valid = true;
  n.lat_rad = 0.78;
  n.lon_rad = 0.02;
  n.alt_m = 1500;
  n.vel_ned_mps = {50, 1, 0};
  n.heading_rad = 1;
  n.pos_sigma_m = {1.5, 1.5, 3};
  const ManeuverData m{2, true, 2, 60, 0.1, 1.2, 7, 300};
  const StatusData s{8, 4, 2, 2, true, true};
  FrameChecker rtt(Node::kRtt, 0), fcc(Node::kFcc, 0);
  uint8_t c = 0;
  int64_t t = 0;
  for (auto _ : st) {
    std::vector<Frame> to_rtt, to_fcc;
    to_rtt.reserve(kNavFrames);
    to_fcc.reserve(3 + 2 * (kMaxThreatSlots + kMaxTrackSlots));
    NavFrames nf;
    encode_nav(n, c, nf);
    to_rtt.assign(nf.begin(), nf.end());
    std::array<Frame, 2> p;
    encode_maneuver(m, c, p);
    to_fcc.insert(to_fcc.end(), p.begin(), p.end());
    Frame f;
    encode_status(s, c, f);
    to_fcc.push_back(f);
    for (unsigned i = 0; i < kMaxThreatSlots; ++i) {
      encode_threat(ThreatData{i, 2, false, 100 + i, 30, 200, 1000, 50, 25}, c, c, p);
      to_fcc.insert(to_fcc.end(), p.begin(), p.end());
    }
    for (unsigned i = 0; i < kMaxTrackSlots; ++i) {
      encode_track(TrackData{i, 1, 1, 100 + i, 3000, 10, 0.1, 0.01, -80}, c, c, p);
      to_fcc.insert(to_fcc.end(), p.begin(), p.end());
    }
    NavAssembler a;
    uint32_t lost;
    std::optional<NavData> got;
    for (const auto& x : to_rtt) got = a.add(rtt.check(x, t, lost));
    for (const auto& x : to_fcc) benchmark::DoNotOptimize(fcc.check(x, t, lost));
    benchmark::DoNotOptimize(got);
    c = static_cast<uint8_t>((c + 1) & 0x0F);
    t += 20'000'000;
  }
  st.counters["frames"] = 9 + 3 + 2 * (kMaxThreatSlots + kMaxTrackSlots);
}
BENCHMARK(BM_CatalogueCycle);

BENCHMARK_MAIN();
