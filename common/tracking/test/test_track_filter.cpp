// Out-of-sequence handling: a late EO answer fused after later radar plots gives the same
// state as fusing everything in time order.
#include "dsaa/tracking/track_filter.hpp"

#include "sim.hpp"

#include <gtest/gtest.h>

using namespace dsaa::tracking;
using namespace dsaa::tracking::test;

namespace {
struct RunData {
  NavHistory nav{60.0, 0.25};
  std::vector<Detection> dets;  // in time order
  GaussianState initial;
};

RunData make_run() {
  EncounterSpec spec;
  spec.own_lateral_accel_mps2 = 3.0;  // own-ship turning: the known input matters
  spec.own_turn_start_s = 0;
  Encounter enc(spec, 7);
  RunData r;
  std::mt19937 rng(3);
  for (int k = 0; k <= 250; ++k) {  // 5 s
    EXPECT_TRUE(r.nav.add(enc.nav_sample()));
    if (k == 0) {
      r.initial.t_ns = enc.t_ns();
      r.initial.x = enc.relative();
      r.initial.x.segment<3>(0) += Vec3(30, -20, 10);
      r.initial.P = Mat9::Identity() * 100.0;
    } else if (k % 50 == 0) {
      const RadarPlotInput p = enc.radar_plot(20, 0.03, 0.03);
      r.dets.push_back(make_radar_detection(p.t_ns, p.range_m, p.azimuth_rad, p.elevation_rad, 20, 0.03, 0.03));
    } else if (k % 10 == 3) {
      const EoAnswerInput e = enc.eo_answer(1, 0.002);
      r.dets.push_back(make_eo_detection(e.t_ns, e.azimuth_rad, e.elevation_rad, e.covariance_rad2, 1));
    }
    enc.step();
  }
  return r;
}
/// Each EO answer that precedes a radar plot delivered after that plot (0.14 s late).
std::vector<Detection> late_order(std::vector<Detection> dets) {
  for (std::size_t i = 0; i + 1 < dets.size(); ++i)
    if (dets[i].model->sensor() == Sensor::Eo && dets[i + 1].model->sensor() == Sensor::Radar) {
      std::swap(dets[i], dets[i + 1]);
      ++i;
    }
  return dets;
}
}  // namespace

TEST(TrackFilter, OutOfOrderEqualsInOrder) {
  const RunData r = make_run();
  ASSERT_GT(r.dets.size(), 20u);
  const WhiteJerkModel model(0.5);
  const Imm pred(model);
  TrackFilter in_order(r.initial, pred, 10.0, 100), late(r.initial, pred, 10.0, 100);
  for (const auto& d : r.dets) ASSERT_TRUE(in_order.fuse(d, pred, r.nav, nullptr));
  const std::vector<Detection> shuffled = late_order(r.dets);
  int late_count = 0;
  int64_t newest = 0;
  for (const auto& d : shuffled) {
    if (d.t_ns < newest) ++late_count;
    newest = std::max(newest, d.t_ns);
    ASSERT_TRUE(late.fuse(d, pred, r.nav, nullptr));
  }
  EXPECT_GT(late_count, 3);
  const GaussianState& a = in_order.state();
  const GaussianState& b = late.state();
  EXPECT_EQ(a.t_ns, b.t_ns);
  EXPECT_LT((a.x - b.x).norm(), 1e-6 * a.x.norm());
  EXPECT_LT((a.P - b.P).norm(), 1e-8 * a.P.norm());
}

TEST(TrackFilter, TooLateIsRefusedWithReason) {
  const RunData r = make_run();
  const WhiteJerkModel model(0.5);
  const Imm pred(model);
  TrackFilter f(r.initial, pred, 1.0, 100);  // 1 s window
  for (const auto& d : r.dets) ASSERT_TRUE(f.fuse(d, pred, r.nav, nullptr));
  Detection old = r.dets[1];  // ~4 s older than the newest
  const Status s = f.fuse(old, pred, r.nav, nullptr);
  EXPECT_FALSE(s);
  EXPECT_NE(s.reason.find("older than the track's history"), std::string::npos);
}

TEST(TrackFilter, OutOfOrderEqualsInOrderWithTwoModes) {
  // The IMM cycle depends only on the posterior before a detection, so re-running the later
  // detections in time order after a late one gives the in-order modes and probabilities.
  const RunData r = make_run();
  const SingerModel quiet(2.0, 0.5);
  const WhiteJerkModel turn(1.0);
  const Imm imm({&quiet, &turn}, {30.0, 10.0}, {0.5, 0.5});
  TrackFilter in_order(r.initial, imm, 10.0, 100), late(r.initial, imm, 10.0, 100);
  for (const auto& d : r.dets) ASSERT_TRUE(in_order.fuse(d, imm, r.nav, nullptr));
  const std::vector<Detection> shuffled = late_order(r.dets);
  for (const auto& d : shuffled) ASSERT_TRUE(late.fuse(d, imm, r.nav, nullptr));
  const ImmState& a = in_order.imm_state();
  const ImmState& b = late.imm_state();
  ASSERT_EQ(a.modes.size(), 2u);
  EXPECT_LT((a.combined.x - b.combined.x).norm(), 1e-6 * a.combined.x.norm());
  EXPECT_LT((a.combined.P - b.combined.P).norm(), 1e-8 * a.combined.P.norm());
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_NEAR(a.mu[j], b.mu[j], 1e-9);
    EXPECT_LT((a.modes[j].x - b.modes[j].x).norm(), 1e-6 * a.modes[j].x.norm());
  }
}
