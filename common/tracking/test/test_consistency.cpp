// Monte Carlo filter consistency (Bar-Shalom, Li & Kirubarajan, "Estimation with Applications
// to Tracking and Navigation", 5.4): at each evaluation time the NEES averaged over N runs
// must lie inside the two-sided 95 % chi-square interval [chi2(0.025, 9N), chi2(0.975, 9N)] / N
// at (almost) every time, for a straight and for a manoeuvring intruder, with radar only and
// with EO answers. The intruder's acceleration follows the filter's own white-jerk model.
#include "run.hpp"

#include <dsaa/core/stats.hpp>

#include <gtest/gtest.h>

using namespace dsaa::tracking;
using namespace dsaa::tracking::test;

namespace {
struct Consistency {
  double mean_anees = 0;
  double fraction_inside = 0;
  double lo = 0, hi = 0;
  std::size_t times = 0;
};

Consistency monte_carlo(const EncounterSpec& spec, const RunOptions& opt, int runs, double burn_in_s) {
  TrackerConfig cfg;
  cfg.jerk_psd_m2ps5 = spec.intruder_jerk_psd;
  cfg.gate_probability = 0.999;
  cfg.estimate_radar_bias = false;
  std::map<int, std::vector<double>> by_step;
  for (int r = 0; r < runs; ++r) {
    const RunResult res = run_encounter(spec, uint32_t(1000 + r), cfg, opt);
    for (const RunSample& s : res.samples)
      if (s.step >= int(burn_in_s * 50)) by_step[s.step].push_back(dsaa::core::nees(s.est.x - s.truth, s.est.P));
  }
  Consistency c;
  c.lo = dsaa::core::chi2_quantile(0.025, 9 * runs) / runs;
  c.hi = dsaa::core::chi2_quantile(0.975, 9 * runs) / runs;
  std::size_t inside = 0;
  double sum = 0;
  for (const auto& [step, v] : by_step) {
    if (int(v.size()) != runs) continue;  // every run must have its firm track at that time
    double m = 0;
    for (double x : v) m += x;
    m /= runs;
    sum += m;
    ++c.times;
    if (m >= c.lo && m <= c.hi) ++inside;
  }
  c.mean_anees = c.times ? sum / double(c.times) : 0;
  c.fraction_inside = c.times ? double(inside) / double(c.times) : 0;
  return c;
}

EncounterSpec straight() {
  EncounterSpec s;
  s.intruder_p0 = Vec3(4000, 800, -150);
  s.intruder_v0 = Vec3(-10, -10, 0);
  s.own_v0 = Vec3(40, 0, 0);
  s.intruder_jerk_psd = 1e-3;  // accelerations stay below ~0.2 m/s^2
  return s;
}

EncounterSpec maneuvering() {
  EncounterSpec s = straight();
  s.intruder_jerk_psd = 0.3;          // acceleration wanders to ~4 m/s^2 (1-sigma) in 50 s
  s.own_lateral_accel_mps2 = 3.0;     // own-ship turns from 10 s to 25 s
  return s;
}

void expect_consistent(const Consistency& c, const char* what) {
  std::printf("%s: mean ANEES %.2f (95%% interval per time [%.2f, %.2f]), %.0f%% of %zu times inside\n", what,
              c.mean_anees, c.lo, c.hi, 100 * c.fraction_inside, c.times);
  EXPECT_GT(c.times, 100u) << what;
  EXPECT_GE(c.mean_anees, c.lo) << what;
  EXPECT_LE(c.mean_anees, c.hi) << what;
  EXPECT_GE(c.fraction_inside, 0.85) << what;
}
}  // namespace

constexpr int kRuns = 40;

TEST(Consistency, StraightIntruderRadarOnly) {
  RunOptions o;
  o.eo = false;
  expect_consistent(monte_carlo(straight(), o, kRuns, 15), "straight, radar only");
}

TEST(Consistency, StraightIntruderRadarAndEo) {
  expect_consistent(monte_carlo(straight(), RunOptions{}, kRuns, 15), "straight, radar + EO");
}

TEST(Consistency, ManeuveringIntruderRadarAndEo) {
  expect_consistent(monte_carlo(maneuvering(), RunOptions{}, kRuns, 15), "manoeuvring, radar + EO");
}

TEST(Consistency, ManeuveringIntruderRadarOnly) {
  RunOptions o;
  o.eo = false;
  expect_consistent(monte_carlo(maneuvering(), o, kRuns, 15), "manoeuvring, radar only");
}
