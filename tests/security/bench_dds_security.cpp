// The cost of DDS Security on the IP <-> RTT exchange (docs/security.md, "Cost"): an EoRequest
// published by a "fusion" participant, answered at once with an EoMeasurement by an
// "eo_detection" participant in another process (this binary re-run with --echo), both with the
// deploy QoS (event_reliable, the default participant profile: UDP on the loopback).
// Arg 0: unsecured; arg 1: secured as the services are (PKI-DH, access control, AES-GCM).
// Counters: round-trip p50 / p99 / max [ms] over the timed iterations.
//
//   build/bench/bench_dds_security [--benchmark_repetitions=3]
//   DSAA_PARTICIPANT_PROFILE=dsaa_participant_shm build/bench/bench_dds_security   (another transport)
#include <benchmark/benchmark.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <thread>

#include "dsaa/runtime/participant.hpp"
#include "dsaa/runtime/process.hpp"
#include "dsaa_msgs/Eo.h"
#include "dsaa_msgs/EoPubSubTypes.h"

using namespace dsaa;
using namespace std::chrono_literals;

namespace {

const std::string kQos = std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml";
volatile sig_atomic_t g_stop = 0;

/// The participant profile: env DSAA_PARTICIPANT_PROFILE (as for the services), else the default.
std::string profile() {
  const char* p = std::getenv("DSAA_PARTICIPANT_PROFILE");
  return p ? p : "";
}

runtime::DdsSecurity security(bool on, const std::string& identity) {
  auto s = runtime::security_from_env(identity);
  s.enabled = on;
  return s;
}

/// The answering side: every request is answered at once with a measurement of the same id.
int echo_main(int domain, bool secured) {
  signal(SIGTERM, [](int) { g_stop = 1; });
  runtime::Participant p("bench_eo", domain, kQos, profile(), {}, security(secured, "eo_detection"));
  auto w = p.writer<msg::EoMeasurementPubSubType>("dsaa/eo/measurements", "event_reliable");
  auto r = p.reader<msg::EoRequestPubSubType>("dsaa/eo/requests", "event_reliable", [&](const msg::EoRequest& q, const runtime::SampleMeta&) {
    msg::EoMeasurement m;
    m.request_id(q.request_id());
    m.track_id(q.track_id());
    w->publish(m);
  });
  for (int i = 0; i < 6000 && !g_stop; ++i) std::this_thread::sleep_for(100ms);  // at most 10 min
  return 0;
}

void BM_RequestAnswer(benchmark::State& state) {
  const bool secured = state.range(0) != 0;
  const int domain = 150 + static_cast<int>(getpid() % 40) + (secured ? 41 : 0);
  char self[4096] = {};
  if (readlink("/proc/self/exe", self, sizeof self - 1) <= 0) {
    state.SkipWithError("cannot find this executable");
    return;
  }
  auto echo = runtime::ChildProcess::spawn({self, "--echo", std::to_string(domain), secured ? "1" : "0"}, "/tmp/dsaa_bench_dds_security_echo.log");
  runtime::Participant p("bench_fusion", domain, kQos, profile(), {}, security(secured, "fusion"));
  std::mutex m;
  std::condition_variable cv;
  uint64_t answered = 0;
  auto w = p.writer<msg::EoRequestPubSubType>("dsaa/eo/requests", "event_reliable");
  auto r = p.reader<msg::EoMeasurementPubSubType>("dsaa/eo/measurements", "event_reliable",
                                                  [&](const msg::EoMeasurement& a, const runtime::SampleMeta&) {
                                                    std::lock_guard<std::mutex> l(m);
                                                    answered = std::max<uint64_t>(answered, a.request_id());
                                                    cv.notify_all();
                                                  });
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while ((w->matched_readers() < 1 || r->matched_writers() < 1) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  if (w->matched_readers() < 1 || r->matched_writers() < 1) {
    state.SkipWithError("the echo process never matched (see /tmp/dsaa_bench_dds_security_echo.log)");
    return;
  }
  uint64_t id = 0;
  auto round_trip = [&]() -> double {
    msg::EoRequest q;
    q.request_id(++id);
    const auto t0 = std::chrono::steady_clock::now();
    w->publish(q);
    std::unique_lock<std::mutex> l(m);
    if (!cv.wait_for(l, 2s, [&] { return answered >= id; })) return -1;
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  for (int i = 0; i < 100; ++i) round_trip();  // warm-up: first samples, crypto sessions, caches
  std::vector<double> ms;
  for (auto _ : state) {
    const double t = round_trip();
    if (t < 0) {
      state.SkipWithError("an answer did not come within 2 s");
      break;
    }
    ms.push_back(t);
  }
  echo.stop();
  if (ms.empty()) return;
  std::sort(ms.begin(), ms.end());
  auto q = [&](double f) { return ms[std::min(ms.size() - 1, static_cast<size_t>(f * static_cast<double>(ms.size())))]; };
  state.counters["p50_ms"] = q(0.50);
  state.counters["p99_ms"] = q(0.99);
  state.counters["max_ms"] = ms.back();
  state.SetLabel(secured ? "secured" : "unsecured");
}
BENCHMARK(BM_RequestAnswer)->Arg(0)->Arg(1)->Iterations(3000)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::strcmp(argv[1], "--echo") == 0) return echo_main(std::atoi(argv[2]), std::strcmp(argv[3], "1") == 0);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
