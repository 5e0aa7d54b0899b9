// Cost of the avoidance pieces: one threat assessment, one manoeuvre plan (head-on, the search
// has to go past the "hold" candidate), the alerting of a whole NRC encounter file, and one
// 10 Hz cycle of alerting 100 intruders with sensor uncertainty mitigation (issue 15: <= 1 ms).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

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
// One 10 Hz cycle of the avoidance service's alerting with DO-365B SUM: 100 tracked intruders
// (ranges 1-20 km, all bearings, +-600 ft, converging and diverging, covariances of a fused
// track), each assessed with the WCV_TAUMOD_SUM alerter of deploy's DO_365B_SUM.conf and its
// hysteresis. Issue 15 requires <= 1 ms per cycle on one core.
static void BM_AlertingSum100Intruders(benchmark::State& st) {
  ThreatAssessor a(read_daidalus_conf(std::string(DSAA_DEPLOY_DIR) + "/config/daidalus/DO_365B_SUM.conf"));
  std::vector<RelativeState> rs;
  for (int i = 0; i < 100; ++i) {
    const double b = 2 * M_PI * i / 100.0, range = 1000 + 190.0 * i;
    const Vec3 p(range * std::cos(b), range * std::sin(b), ((i % 7) - 3) * 60.0);
    const Vec3 v = -p.normalized() * (40 + i % 30) + Vec3(5.0 * ((i % 5) - 2), 3.0 * ((i % 3) - 1), 0.5 * ((i % 4) - 2));
    RelativeState r = relative_state(Vec3::Zero(), Vec3::Zero(), p, (i % 4 == 3) ? Vec3(-v) : v);
    r.covariance.diagonal() << 400 + i, 300 + i, 100, 9, 6, 1;
    r.covariance(0, 1) = r.covariance(1, 0) = 50;
    rs.push_back(r);
  }
  double t = 0;
  int alerts = 0;
  for (auto _ : st) {
    alerts = 0;
    for (size_t i = 0; i < rs.size(); ++i) alerts += a.assess(t, i, rs[i]).alert_level > 0;
    t += 0.1;
  }
  st.counters["intruders"] = 100;
  st.counters["alerting"] = alerts;
}
BENCHMARK(BM_AlertingSum100Intruders)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
