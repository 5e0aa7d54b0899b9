// Encode/parse throughput of the ground-link codec (prints figures; asserts nothing).
#include <benchmark/benchmark.h>

#include "dsaa/mavlink/frame.hpp"
#include "dsaa/mavlink/messages.hpp"

using namespace dsaa::mavlink;

static void BM_EncodeAdsb(benchmark::State& st) {
  Encoder e(1, 1);
  AdsbVehicle a;
  a.lat = 450000000; a.lon = 100000000; a.callsign = "DSAA1";
  for (auto _ : st) benchmark::DoNotOptimize(e.encode(a));
}
BENCHMARK(BM_EncodeAdsb);

static void BM_EncodeSignedCommandAck(benchmark::State& st) {
  Encoder e(1, 1);
  e.enable_signing({key_from_passphrase("bench"), 0});
  CommandAck c;
  c.command = 31010;
  uint64_t ts = 1;
  for (auto _ : st) benchmark::DoNotOptimize(e.encode(c, ts++));
}
BENCHMARK(BM_EncodeSignedCommandAck);

static void BM_ParseStream(benchmark::State& st) {
  Encoder e(1, 1);
  Bytes stream;
  for (int i = 0; i < 100; ++i) {
    const Bytes f = e.encode(Attitude{});
    stream.insert(stream.end(), f.begin(), f.end());
  }
  for (auto _ : st) {
    Parser p;
    benchmark::DoNotOptimize(p.feed(stream));
  }
  st.SetBytesProcessed(static_cast<int64_t>(st.iterations() * stream.size()));
}
BENCHMARK(BM_ParseStream);

BENCHMARK_MAIN();
