// Issue 2, "Done when": scenario, navigation, radar_sim and radar as separate processes; a DDS
// subscriber checks that the plot errors against truth match the configured statistics (mean
// near zero, sigma within 20 %) and that navigation state arrives at its rate.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <mutex>

#include "dsaa/core/frames.hpp"
#include "dsaa/core/stats.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/runtime/participant.hpp"
#include "dsaa/testing/harness.hpp"
#include "dsaa_msgs/Navigation.h"
#include "dsaa_msgs/NavigationPubSubTypes.h"
#include "dsaa_msgs/Radar.h"
#include "dsaa_msgs/RadarPubSubTypes.h"
#include "dsaa_msgs/Sim.h"
#include "dsaa_msgs/SimPubSubTypes.h"

using namespace dsaa;
using namespace std::chrono_literals;

namespace {
core::Vec3 v(const msg::Vector3& x) { return {x.x(), x.y(), x.z()}; }
}

TEST(RadarChain, PlotStatisticsAndNavRate) {
  const std::string dir = itest::scratch_dir("radar_chain");
  const int domain = itest::unique_domain(11);
  const int port = itest::unique_port(11);
  const double az_sigma_deg = 1.7, el_sigma_deg = 1.7, range_noise_m = 5.0, cell_m = 20.0;
  const auto scen = itest::patched_config("scenario", dir, {{"scenario.encounter", "chasing"}, {"scenario.time_scale", "3.0"},
                                                              {"scenario.start_delay_s", "2.0"}, {"scenario.exit_when_finished", "false"}});
  const auto nav = itest::patched_config("navigation", dir);
  const auto rsim = itest::patched_config("radar_sim", dir, {{"radar_sim.listen_port", std::to_string(port)},
                                                               {"radar_sim.model.clutter_plots_per_scan", "0.0"}, {"radar_sim.seed", "3"}});
  const auto rad = itest::patched_config("radar", dir, {{"radar.port", std::to_string(port)}});

  runtime::Participant probe("probe", domain, std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml", "dsaa_participant", {},
                             runtime::security_from_env("harness"));
  std::mutex m;
  std::deque<msg::SimTruth> truth;
  std::vector<msg::RadarScan> scans;
  std::vector<int64_t> nav_rx_ns;
  auto tr = probe.reader<msg::SimTruthPubSubType>("dsaa/sim/truth", "truth", [&](const msg::SimTruth& t, const runtime::SampleMeta&) {
    std::lock_guard<std::mutex> l(m);
    truth.push_back(t);
  });
  auto rr = probe.reader<msg::RadarScanPubSubType>("dsaa/radar/plots", "event_reliable", [&](const msg::RadarScan& s, const runtime::SampleMeta&) {
    std::lock_guard<std::mutex> l(m);
    scans.push_back(s);
  });
  auto nr = probe.reader<msg::NavStatePubSubType>("dsaa/nav/state", "sensor_fast", [&](const msg::NavState&, const runtime::SampleMeta& meta) {
    std::lock_guard<std::mutex> l(m);
    nav_rx_ns.push_back(meta.reception_timestamp_ns);
  });

  auto p_radar = itest::start_service("radar", rad, domain, dir);
  auto p_rsim = itest::start_service("radar_sim", rsim, domain, dir);
  auto p_nav = itest::start_service("navigation", nav, domain, dir);
  auto p_scen = itest::start_service("scenario", scen, domain, dir);

  // 120 s of chasing at time scale 3: ~40 s of wall time; collect 30 s of it.
  size_t n_plots = 0;
  itest::wait_until([&] {
    std::lock_guard<std::mutex> l(m);
    n_plots = 0;
    for (const auto& s : scans) n_plots += s.plots().size();
    return n_plots >= 110;
  }, 60s);
  ASSERT_TRUE(p_radar.running()) << itest::tail(dir + "/radar.log");
  ASSERT_TRUE(p_rsim.running()) << itest::tail(dir + "/radar_sim.log");

  std::lock_guard<std::mutex> l(m);
  ASSERT_GE(n_plots, 110u) << "radar log:\n" << itest::tail(dir + "/radar.log") << "radar_sim log:\n" << itest::tail(dir + "/radar_sim.log");
  // Truth at a plot's time: nearest truth sample (50 Hz truth at time scale 3 = 60 ms steps;
  // the geometry changes by < 0.01 deg over that).
  auto truth_at = [&](int64_t t_ns) -> const msg::SimTruth* {
    const msg::SimTruth* best = nullptr;
    int64_t best_d = INT64_MAX;
    for (const auto& t : truth) {
      const int64_t d = std::llabs(t.header().sample_time_ns() - t_ns);
      if (d < best_d) {
        best_d = d;
        best = &t;
      }
    }
    return best_d < 100000000 ? best : nullptr;
  };
  core::RunningStats e_r, e_az, e_el;
  double declared_range_sigma = 0;
  for (const auto& s : scans)
    for (const auto& p : s.plots()) {
      const msg::SimTruth* t = truth_at(p.sample_time_ns());
      if (!t || t->intruders().empty()) continue;
      const auto& o = t->ownship();
      const core::Vec3 rel = v(t->intruders()[0].position_ned_m()) - v(o.position_ned_m());
      const core::Rae truth_rae = core::cartesian_to_rae(core::m321(o.heading_rad(), o.pitch_rad(), o.roll_rad()) * rel);
      e_r.add(p.range_m() - truth_rae.range_m);
      e_az.add(core::angle_diff(p.azimuth_rad(), truth_rae.azimuth_rad));
      e_el.add(p.elevation_rad() - truth_rae.elevation_rad);
      declared_range_sigma = p.range_sigma_m();
    }
  ASSERT_GE(e_az.count(), 110u);
  const double n = static_cast<double>(e_az.count());
  const double az_s = core::deg_to_rad(az_sigma_deg), el_s = core::deg_to_rad(el_sigma_deg);
  const double r_s = std::sqrt(range_noise_m * range_noise_m + cell_m * cell_m / 12.0);
  EXPECT_NEAR(declared_range_sigma, r_s, 1e-6);
  // Means: within 3 standard errors of zero.
  EXPECT_NEAR(e_az.mean(), 0.0, 3 * az_s / std::sqrt(n));
  EXPECT_NEAR(e_el.mean(), 0.0, 3 * el_s / std::sqrt(n));
  EXPECT_NEAR(e_r.mean(), 0.0, 3 * r_s / std::sqrt(n));
  // Sigmas within 20 % of the configured figures.
  EXPECT_NEAR(e_az.stddev() / az_s, 1.0, 0.2) << "az sigma " << core::rad_to_deg(e_az.stddev()) << " deg";
  EXPECT_NEAR(e_el.stddev() / el_s, 1.0, 0.2) << "el sigma " << core::rad_to_deg(e_el.stddev()) << " deg";
  EXPECT_NEAR(e_r.stddev() / r_s, 1.0, 0.2) << "range sigma " << e_r.stddev() << " m";
  // Navigation at 50 Hz over the last 10 s of reception.
  ASSERT_GT(nav_rx_ns.size(), 500u);
  const int64_t t_end = nav_rx_ns.back(), t_start = t_end - 10'000'000'000LL;
  const auto in_window = std::count_if(nav_rx_ns.begin(), nav_rx_ns.end(), [&](int64_t t) { return t > t_start; });
  EXPECT_NEAR(static_cast<double>(in_window) / 10.0, 50.0, 5.0);
  std::printf("plots %zu: range err mean %.2f sd %.2f m (expected %.2f); az mean %.3f sd %.3f deg; el mean %.3f sd %.3f deg; nav %.1f Hz\n",
              e_az.count(), e_r.mean(), e_r.stddev(), r_s, core::rad_to_deg(e_az.mean()), core::rad_to_deg(e_az.stddev()),
              core::rad_to_deg(e_el.mean()), core::rad_to_deg(e_el.stddev()), static_cast<double>(in_window) / 10.0);
}
