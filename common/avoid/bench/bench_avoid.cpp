// Cost of the avoidance pieces: one threat assessment, one manoeuvre plan (head-on, the search
// has to go past the "hold" candidate), and the alerting of a whole NRC encounter file.
#include <benchmark/benchmark.h>

#include "dsaa/avoid/avoidance.hpp"
#include "dsaa/avoid/daa_alerting.hpp"

using namespace dsaa;
using namespace dsaa::avoid;

static void BM_AssessThreat(benchmark::State& st) {
  ThreatAssessor a(default_daidalus_config());
  RelativeState r = relative_state(Vec3::Zero(), Vec3(50, 0, 0), Vec3(5000, 100, -30), Vec3(-50, 0, 0));
  r.covariance.diagonal() << 25, 25, 25, 1, 1, 1;
  double t = 0;
  for (auto _ : st) {
    auto x = a.assess(t, 1, r);
    benchmark::DoNotOptimize(x);
    t += 0.1;
  }
}
BENCHMARK(BM_AssessThreat);

static void BM_PlanHeadOn(benchmark::State& st) {
  const auto cfg = default_daidalus_config();
  ManeuverPlanner p({}, {}, cfg.detector("DWC_Non_Coop_det_2"));
  autopilot::AircraftKinematics own;
  own.position_ned_m = Vec3(0, 0, -1000);
  own.velocity_ned_mps = Vec3(50, 0, 0);
  own.speed_mps = 50;
  const std::vector<IntruderState> in = {{1, Vec3(6000, 0, -1000), Vec3(-50, 0, 0)}};
  for (auto _ : st) {
    auto m = p.plan(own, in);
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_PlanHeadOn)->Unit(benchmark::kMillisecond);

static void BM_AlertingNrcFile(benchmark::State& st) {
  const auto f = daa::read_daa(std::string(DSAA_SHARED_DATA) + "/encounters/nrc/NRC_Intercept3.daa");
  const auto cfg = default_daidalus_config();
  size_t rows = 0;
  for (auto _ : st) {
    auto r = run_alerting(f, cfg);
    rows = r.size();
    benchmark::DoNotOptimize(r);
  }
  st.counters["rows"] = static_cast<double>(rows);
}
BENCHMARK(BM_AlertingNrcFile)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
