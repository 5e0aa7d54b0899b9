// Test-only closed loop: an Encounter feeding a Tracker with navigation at 50 Hz, one radar
// scan per second and, for firm tracks, EO answers to the tracker's cues delivered a few
// navigation steps late (so some arrive after a later radar plot: the out-of-sequence path).
#pragma once

#include "dsaa/tracking/metrics.hpp"
#include "dsaa/tracking/tracker.hpp"

#include "sim.hpp"

#include <deque>
#include <map>

namespace dsaa::tracking::test {

struct RunOptions {
  double duration_s = 50;
  bool eo = true;
  double eo_sigma_rad = core::deg_to_rad(0.1);
  int eo_delay_steps = 3;  // 60 ms from frame to fusion
  double radar_range_sigma_m = 20, radar_angle_sigma_rad = core::deg_to_rad(1.7);
  double radar_bias_az_rad = 0, radar_bias_el_rad = 0;
  int sample_every_steps = 5;  // 10 Hz evaluation
  double radar_range_rate_sigma_mps = std::numeric_limits<double>::quiet_NaN();  // NaN: plots without range rate
};

struct RunSample {
  int step = 0;
  GaussianState est;
  Vec9 truth;
};

struct RunResult {
  std::vector<RunSample> samples;  // while exactly one firm track exists
  std::size_t max_tracks = 0;
  BiasEstimate bias;
  TrackerCounters counters;
};

inline RunResult run_encounter(const EncounterSpec& spec, uint32_t seed, const TrackerConfig& cfg,
                               const RunOptions& opt) {
  Encounter enc(spec, seed);
  Tracker tr(cfg);
  RunResult res;
  struct Pending { int due; EoAnswerInput answer; };
  std::deque<Pending> pending;
  tr.add_nav(enc.nav_sample());
  const int steps = int(opt.duration_s * 50);
  for (int k = 1; k <= steps; ++k) {  // bounded: duration_s * 50 steps
    enc.step();
    tr.add_nav(enc.nav_sample());
    if (k % 50 == 0) {
      RadarScanInput scan;
      scan.scan_id = uint32_t(k / 50);
      scan.t_ns = enc.t_ns();
      scan.plots.push_back(enc.radar_plot(opt.radar_range_sigma_m, opt.radar_angle_sigma_rad, opt.radar_angle_sigma_rad,
                                          opt.radar_bias_az_rad, opt.radar_bias_el_rad, opt.radar_range_rate_sigma_mps));
      tr.process_scan(scan);
    }
    if (opt.eo) {
      for (const EoCue& c : tr.eo_cues(enc.t_ns())) {
        EoAnswerInput a = enc.eo_answer(c.track_id, opt.eo_sigma_rad);
        a.request_id = c.request_id;
        pending.push_back({k + opt.eo_delay_steps, a});
      }
      while (!pending.empty() && pending.front().due <= k) {
        tr.process_eo(pending.front().answer);
        pending.pop_front();
      }
    }
    res.max_tracks = std::max(res.max_tracks, tr.track_count());
    if (k % opt.sample_every_steps == 0 && tr.firm_count() == 1 && tr.track_count() == 1) {
      const auto reports = tr.report(enc.t_ns());
      res.samples.push_back({k, reports.front().state, enc.relative()});
    }
  }
  res.bias = tr.radar_bias();
  res.counters = tr.counters();
  return res;
}

}  // namespace dsaa::tracking::test
