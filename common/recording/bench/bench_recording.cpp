// Recording throughput: samples of a given size queued and committed (write + flush).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>

#include "dsaa/recording/recording.hpp"

static void BM_WriteAndCommit(benchmark::State& state) {
  const auto bytes = static_cast<size_t>(state.range(0));
  const std::string path = "/tmp/dsaa_bench_recording_" + std::to_string(::getpid()) + ".db";
  dsaa::recording::Writer w(path);
  w.add_topic("t", "dsaa::msg::X", "truth");
  uint64_t seq = 0;
  for (auto _ : state) {
    for (int i = 0; i < 1000; ++i) {
      dsaa::recording::Sample s;
      s.topic = "t";
      s.source = "bench";
      s.seq = ++seq;
      s.payload.assign(bytes, 0x5a);
      w.write(std::move(s));
    }
    w.flush();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * 1000);
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * 1000 * bytes));
  w.close();
  std::remove(path.c_str());
}
BENCHMARK(BM_WriteAndCommit)->Arg(200)->Arg(2000)->Arg(150000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
