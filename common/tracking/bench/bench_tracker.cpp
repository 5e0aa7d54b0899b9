// Tracker cycle time with 1, 10 and 100 intruders plus clutter (issue 5 goal: 100 intruders
// at 10 Hz in <= 1 ms per cycle, cost ~linear in the plots after gating).
//
// Intruders are spread over 1.5-12 km, +-69 deg azimuth, +-11 deg elevation, each turning
// (300 m radius, ~45 m/s, ~6.5 m/s^2); clutter is uniform over 0.5-15 km in the same sector.
#include "dsaa/tracking/tracker.hpp"

#include <dsaa/config/config.hpp>
#include <dsaa/core/frames.hpp>
#include <dsaa/core/units.hpp>

#include <benchmark/benchmark.h>

#include <random>

using namespace dsaa::tracking;
namespace core = dsaa::core;

namespace {
constexpr double kSa = 0.0297;

struct Scenario {
  // Each intruder circles (radius 300 m, 40-50 m/s) about a fixed relative point, so the
  // geometry stays the same however many iterations the benchmark runs.
  std::vector<Vec3> centre, pos;
  std::vector<double> omega, phase;
  std::mt19937 rng{42};
  int64_t t = 1'000'000'000'000LL;
  double ts = 0;

  explicit Scenario(int n) {
    std::uniform_real_distribution<double> r(1500, 12000), az(-1.2, 1.2), el(-0.2, 0.2), w(0.13, 0.17), ph(0, 6.28);
    for (int i = 0; i < n; ++i) {
      centre.push_back(core::rae_to_cartesian({r(rng), az(rng), el(rng)}));
      omega.push_back(w(rng));
      phase.push_back(ph(rng));
    }
    pos = centre;
    advance(0);
  }
  void advance(double dt) {
    ts += dt;
    t += core::s_to_ns(dt);
    for (std::size_t i = 0; i < pos.size(); ++i)
      pos[i] = centre[i] + 300.0 * Vec3(std::cos(omega[i] * ts + phase[i]), std::sin(omega[i] * ts + phase[i]), 0);
  }
  RadarPlotInput plot(std::size_t i) {
    std::normal_distribution<double> n(0, 1);
    const core::Rae z = core::cartesian_to_rae(pos[i]);
    RadarPlotInput p;
    p.plot_id = i;
    p.t_ns = t;
    p.range_m = z.range_m + 20 * n(rng);
    p.azimuth_rad = z.azimuth_rad + kSa * n(rng);
    p.elevation_rad = z.elevation_rad + kSa * n(rng);
    p.range_sigma_m = 20;
    p.azimuth_sigma_rad = p.elevation_sigma_rad = kSa;
    return p;
  }
  RadarPlotInput clutter() {
    std::uniform_real_distribution<double> r(500, 15000), az(-1.2, 1.2), el(-0.25, 0.25);
    RadarPlotInput p;
    p.plot_id = 100000;
    p.t_ns = t;
    p.range_m = r(rng);
    p.azimuth_rad = az(rng);
    p.elevation_rad = el(rng);
    p.range_sigma_m = 20;
    p.azimuth_sigma_rad = p.elevation_sigma_rad = kSa;
    return p;
  }
};

NavSample nav(int64_t t) {
  NavSample s;
  s.t_ns = t;
  s.attitude.sigma_rad = Vec3::Constant(core::deg_to_rad(0.05));
  return s;
}

// One 10 Hz fusion cycle: 5 navigation samples, the EO cues due and their answers, the track
// report; every tenth cycle also carries the radar scan (all intruders plus clutter).
ScanResult cycle(Tracker& tr, Scenario& sc, int k, int clutter_per_scan, bool eo) {
  ScanResult res;
  for (int j = 0; j < 5; ++j) {
    sc.advance(0.02);
    tr.add_nav(nav(sc.t));
  }
  if (k % 10 == 0) {
    RadarScanInput scan;
    scan.t_ns = sc.t;
    for (std::size_t i = 0; i < sc.pos.size(); ++i) scan.plots.push_back(sc.plot(i));
    for (int c = 0; c < clutter_per_scan; ++c) scan.plots.push_back(sc.clutter());
    res = tr.process_scan(scan);
  }
  if (eo) {
    std::normal_distribution<double> n(0, core::deg_to_rad(0.1));
    for (const EoCue& q : tr.eo_cues(sc.t)) {
      EoAnswerInput a;
      a.track_id = q.track_id;
      a.request_id = q.request_id;
      a.t_ns = sc.t;
      a.azimuth_rad = q.azimuth_rad + n(sc.rng);
      a.elevation_rad = q.elevation_rad + n(sc.rng);
      a.covariance_rad2 = Eigen::Matrix2d::Identity() * std::pow(core::deg_to_rad(0.1), 2);
      tr.process_eo(a);
    }
  }
  benchmark::DoNotOptimize(tr.report(sc.t));
  return res;
}

/// The tracker settings of the benchmarks: the code defaults (one white-jerk model), or
/// deploy/config/fusion.yaml's (the IMM of two models the fusion service runs).
TrackerConfig bench_config(bool deployed) {
  if (!deployed) return TrackerConfig{};
  return load_tracker_config(dsaa::config::Config::load_file(std::string(DSAA_DEPLOY_DIR) + "/config/fusion.yaml").child("tracker"));
}

struct Setup {
  Scenario sc;
  Tracker tr;
  Setup(int n, int clutter, bool eo, bool deployed = false) : sc(n), tr(bench_config(deployed)) {
    tr.add_nav(nav(sc.t));
    for (int k = 0; k < 100; ++k) cycle(tr, sc, k, clutter, eo);  // 10 s: intruders firm
  }
};

void counters(benchmark::State& state, const Setup& s) {
  state.counters["tracks"] = double(s.tr.track_count());
  state.counters["firm"] = double(s.tr.firm_count());
}

// Average 10 Hz cycle (radar scan amortised over its 10 cycles).
void BM_TenHzCycle(benchmark::State& state) {
  Setup s(int(state.range(0)), int(state.range(1)), state.range(2) != 0);
  int k = 0;
  for (auto _ : state) cycle(s.tr, s.sc, k++, int(state.range(1)), state.range(2) != 0);
  counters(state, s);
}

// The radar-scan cycle alone (the worst 10 Hz cycle): one scan, all plots, plus the report.
void BM_ScanCycle(benchmark::State& state) {
  const int clutter = int(state.range(1));
  Setup s(int(state.range(0)), clutter, true);
  for (auto _ : state) {
    state.PauseTiming();
    for (int j = 0; j < 50; ++j) {
      s.sc.advance(0.02);
      s.tr.add_nav(nav(s.sc.t));
    }
    RadarScanInput scan;
    scan.t_ns = s.sc.t;
    for (std::size_t i = 0; i < s.sc.pos.size(); ++i) scan.plots.push_back(s.sc.plot(i));
    for (int c = 0; c < clutter; ++c) scan.plots.push_back(s.sc.clutter());
    state.ResumeTiming();
    s.tr.process_scan(scan);
    benchmark::DoNotOptimize(s.tr.report(s.sc.t));
  }
  counters(state, s);
  state.counters["plots"] = double(state.range(0) + clutter);
}

// The worst 10 Hz cycle as it runs: the one carrying the radar scan, with its 5 navigation
// samples, the EO cues due and their answers, and the report (the other 9 cycles untimed).
void BM_WorstCycle(benchmark::State& state) {
  const int clutter = int(state.range(1));
  Setup s(int(state.range(0)), clutter, true, state.range(2) != 0);
  int k = 100;
  for (auto _ : state) {
    state.PauseTiming();
    for (int j = 1; j < 10; ++j) cycle(s.tr, s.sc, ++k, clutter, true);
    ++k;
    state.ResumeTiming();
    cycle(s.tr, s.sc, k, clutter, true);
  }
  counters(state, s);
}

// Scaling in plots: 100 intruders with 0, 100, 300 clutter plots per scan (worst cycle). The
// counters give, per scan, the plots, the pairs left by the pre-gates (candidates) and the
// pairs inside the chi-square gate, and the time per plot.
void BM_PlotScaling(benchmark::State& state) {
  const int clutter = int(state.range(1));
  Setup s(int(state.range(0)), clutter, true);
  int k = 100;
  double candidates = 0, gated = 0, n = 0;
  for (auto _ : state) {
    state.PauseTiming();
    for (int j = 1; j < 10; ++j) cycle(s.tr, s.sc, ++k, clutter, true);
    ++k;
    state.ResumeTiming();
    const ScanResult r = cycle(s.tr, s.sc, k, clutter, true);
    candidates += double(r.candidates);
    gated += double(r.gated);
    n += 1;
  }
  counters(state, s);
  const double plots = double(state.range(0) + clutter);
  state.counters["plots"] = plots;
  state.counters["candidates"] = candidates / std::max(n, 1.0);
  state.counters["gated"] = gated / std::max(n, 1.0);
  state.counters["us_per_plot"] =
      benchmark::Counter(plots * 1e-6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
}  // namespace

// Args: intruders, clutter plots per radar scan, EO answers on/off.
BENCHMARK(BM_TenHzCycle)
    ->Args({1, 20, 1})->Args({10, 20, 1})->Args({100, 20, 1})->Args({100, 100, 1})->Args({200, 20, 1})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ScanCycle)
    ->Args({1, 20})->Args({10, 20})->Args({100, 0})->Args({100, 20})->Args({100, 100})->Args({200, 20})
    ->Args({400, 20})
    ->Unit(benchmark::kMicrosecond);
// Args: intruders, clutter plots per radar scan, tracker settings (0 code defaults: one model;
// 1 deploy/config/fusion.yaml: the IMM).
BENCHMARK(BM_WorstCycle)->Args({100, 20, 0})->Args({100, 100, 0})->Args({100, 20, 1})->Args({100, 100, 1})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlotScaling)->Args({100, 0})->Args({100, 100})->Args({100, 300})->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
