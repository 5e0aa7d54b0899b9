// bench_can_bridge — latency of can_bridge from a CAN frame in to the DDS sample out:
// the nine NAV frames of one solution written to vcan0, timed from the write of the last
// frame to the dsaa/nav/state sample's arrival at a subscriber (DDS on loopback). 50 Hz, as
// the FCC sends. Needs AF_CAN and vcan0: run inside the VM with
//   tests/can_vm/run_vm.sh build . --bench
// (elsewhere it reports the missing AF_CAN as the benchmark's error). Target p99 <= 1 ms.
#include <benchmark/benchmark.h>

#include <condition_variable>
#include <mutex>

#include "dsaa/can/codec.hpp"
#include "dsaa/can/socket.hpp"
#include "dsaa/core/stats.hpp"
#include "dsaa/runtime/participant.hpp"
#include "dsaa/testing/harness.hpp"
#include "dsaa_msgs/Navigation.h"
#include "dsaa_msgs/NavigationPubSubTypes.h"

using namespace dsaa;
using namespace std::chrono_literals;

static void BM_BridgeCanToDds(benchmark::State& st) {
  std::string why;
  if (!can::af_can_available(&why)) {
    st.SkipWithError(("needs AF_CAN and vcan0 (" + why + "): run tests/can_vm/run_vm.sh BUILD SRC --bench").c_str());
    return;
  }
  const std::string dir = itest::scratch_dir("bench_can_bridge");
  const int domain = itest::unique_domain(3);
  const auto cfg = itest::patched_config("can_bridge", dir, {{"can_bridge.interface", "vcan0"}});
  // As the topologies run it: SCHED_FIFO 30.
  auto bridge = runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/can_bridge", "--config", cfg, "--domain", std::to_string(domain)},
                                             dir + "/can_bridge.log", {}, 0, 30);
  runtime::Participant p("bench", domain, std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml");
  std::mutex m;
  std::condition_variable cv;
  int64_t got_sample = -1, got_at = 0;
  core::MonotonicClock mono;
  auto rd = p.reader<msg::NavStatePubSubType>("dsaa/nav/state", "sensor_fast", [&](const msg::NavState& s, const runtime::SampleMeta&) {
    const int64_t t = mono.now_ns();
    std::lock_guard<std::mutex> l(m);
    got_sample = s.header().sample_time_ns();
    got_at = t;
    cv.notify_all();
  });
  can::CanLink tx({"vcan0", {}, false, 0.1});
  can::NavData n;
  n.valid = true;
  n.lat_rad = 0.716;
  n.lon_rad = 0.243;
  n.alt_m = 1500;
  uint8_t c = 0;
  int64_t t_us = 1;
  std::string err;
  auto send = [&] {
    can::NavFrames f;
    n.sample_time_us = t_us;
    can::encode_nav(n, c++ & 0x0F, f);
    for (const auto& x : f) tx.send(x, err);
    return mono.now_ns();
  };
  // Until the bridge and the subscriber have matched.
  const bool ready = itest::wait_until(
      [&] {
        ++t_us;
        send();
        std::lock_guard<std::mutex> l(m);
        return got_sample == t_us * 1000;
      },
      30s);
  if (!ready) {
    st.SkipWithError(("can_bridge never published: " + itest::tail(dir + "/can_bridge.log", 5)).c_str());
    return;
  }
  std::vector<double> lat_us;
  int missed = 0;
  for (auto _ : st) {
    ++t_us;
    const int64_t sent = send();
    std::unique_lock<std::mutex> l(m);
    if (!cv.wait_for(l, 1s, [&] { return got_sample == t_us * 1000; })) {
      ++missed;
      st.SetIterationTime(1.0);
      continue;
    }
    const double us = static_cast<double>(got_at - sent) / 1e3;
    lat_us.push_back(us);
    st.SetIterationTime(us / 1e6);
    l.unlock();
    std::this_thread::sleep_for(20ms);  // the FCC's 50 Hz
  }
  st.counters["p50_us"] = core::percentile(lat_us, 50);
  st.counters["p99_us"] = core::percentile(lat_us, 99);
  st.counters["max_us"] = lat_us.empty() ? 0 : *std::max_element(lat_us.begin(), lat_us.end());
  st.counters["missed"] = missed;
  bridge.stop();
}
BENCHMARK(BM_BridgeCanToDds)->Iterations(1000)->UseManualTime()->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
