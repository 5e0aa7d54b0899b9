// Issue 5, "Done when": scenario, navigation, radar_sim, radar and fusion as separate
// processes produce a firm track on the intruder and publish EO requests for it.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <mutex>

#include "dsaa/core/frames.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/runtime/participant.hpp"
#include "dsaa/testing/harness.hpp"
#include "dsaa_msgs/Eo.h"
#include "dsaa_msgs/Health.h"
#include "dsaa_msgs/HealthPubSubTypes.h"
#include "dsaa_msgs/EoPubSubTypes.h"
#include "dsaa_msgs/Sim.h"
#include "dsaa_msgs/SimPubSubTypes.h"
#include "dsaa_msgs/Tracks.h"
#include "dsaa_msgs/TracksPubSubTypes.h"

using namespace dsaa;
using namespace std::chrono_literals;

namespace {
core::Vec3 v(const msg::Vector3& x) { return {x.x(), x.y(), x.z()}; }

struct Probe {
  std::mutex m;
  std::deque<msg::SimTruth> truth;
  std::vector<msg::TrackList> lists;
  std::vector<msg::EoRequest> requests;

  const msg::SimTruth* truth_at(int64_t t_ns) {
    const msg::SimTruth* best = nullptr;
    int64_t best_d = INT64_MAX;
    for (const auto& t : truth) {
      const int64_t d = std::llabs(t.header().sample_time_ns() - t_ns);
      if (d < best_d) {
        best_d = d;
        best = &t;
      }
    }
    return best_d < 100'000'000 ? best : nullptr;
  }
};

/// Truth relative position (NED) and BRF range/azimuth/elevation of the first intruder.
bool truth_relative(const msg::SimTruth& t, core::Vec3& rel, core::Rae& rae) {
  if (t.intruders().empty()) return false;
  const auto& o = t.ownship();
  rel = v(t.intruders()[0].position_ned_m()) - v(o.position_ned_m());
  rae = core::cartesian_to_rae(core::m321(o.heading_rad(), o.pitch_rad(), o.roll_rad()) * rel);
  return true;
}
}  // namespace

TEST(FusionChain, FirmTrackOnTheIntruderAndEoRequests) {
  const std::string dir = itest::scratch_dir("fusion_chain");
  const int domain = itest::unique_domain(55);
  const int port = itest::unique_port(55);
  const auto scen = itest::patched_config("scenario", dir, {{"scenario.encounter", "chasing"}, {"scenario.time_scale", "2.0"},
                                                              {"scenario.start_delay_s", "2.0"}, {"scenario.exit_when_finished", "false"}});
  const auto nav = itest::patched_config("navigation", dir);
  const auto rsim = itest::patched_config("radar_sim", dir, {{"radar_sim.listen_port", std::to_string(port)}, {"radar_sim.seed", "5"}});
  const auto rad = itest::patched_config("radar", dir, {{"radar.port", std::to_string(port)}});
  const auto fus = itest::patched_config("fusion", dir, {{"log.level", "debug"}});

  runtime::Participant probe_dds("probe", domain, std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml", "dsaa_participant", {},
                                 runtime::security_from_env("harness"));
  Probe p;
  auto tr = probe_dds.reader<msg::SimTruthPubSubType>("dsaa/sim/truth", "truth", [&](const msg::SimTruth& t, const runtime::SampleMeta&) {
    std::lock_guard<std::mutex> l(p.m);
    p.truth.push_back(t);
    if (p.truth.size() > 5000) p.truth.pop_front();
  });
  auto tl = probe_dds.reader<msg::TrackListPubSubType>("dsaa/tracks", "state_reliable", [&](const msg::TrackList& t, const runtime::SampleMeta&) {
    std::lock_guard<std::mutex> l(p.m);
    p.lists.push_back(t);
  });
  auto rq = probe_dds.reader<msg::EoRequestPubSubType>("dsaa/eo/requests", "event_reliable", [&](const msg::EoRequest& r, const runtime::SampleMeta&) {
    std::lock_guard<std::mutex> l(p.m);
    p.requests.push_back(r);
  });

  std::vector<msg::Health> fusion_health;
  auto hr = probe_dds.reader<msg::HealthPubSubType>("dsaa/health", "health", [&](const msg::Health& h, const runtime::SampleMeta&) {
    if (std::string(h.service()) != "fusion") return;
    std::lock_guard<std::mutex> l(p.m);
    fusion_health.push_back(h);
  });
  auto p_fusion = itest::start_service("fusion", fus, domain, dir);
  auto p_radar = itest::start_service("radar", rad, domain, dir);
  auto p_rsim = itest::start_service("radar_sim", rsim, domain, dir);
  auto p_nav = itest::start_service("navigation", nav, domain, dir);
  auto p_scen = itest::start_service("scenario", scen, domain, dir);

  // Firm after 3 radar scans (3 s of scenario time); wait for 20 EO requests on a firm track.
  uint32_t firm_id = 0;
  const bool done = itest::wait_until([&] {
    std::lock_guard<std::mutex> l(p.m);
    if (firm_id == 0)
      for (const auto& list : p.lists)
        for (const auto& t : list.tracks())
          if (t.status() == msg::TRACK_FIRM) firm_id = t.track_id();
    if (firm_id == 0) return false;
    return std::count_if(p.requests.begin(), p.requests.end(), [&](const msg::EoRequest& r) { return r.track_id() == firm_id; }) >= 20;
  }, 90s);
  const std::string logs = "fusion log:\n" + itest::tail(dir + "/fusion.log") + "radar log:\n" + itest::tail(dir + "/radar.log");
  ASSERT_TRUE(p_fusion.running()) << logs;
  ASSERT_TRUE(done) << "firm track " << firm_id << "\n" << logs;
  // No eo_detection in this chain: fusion flags its EO requests going unanswered (DEGRADED,
  // naming the cause) within eo_answer_timeout_s (2 s) plus a health period, and keeps tracking.
  std::string message;
  const bool flagged = itest::wait_until([&] {
    std::lock_guard<std::mutex> l(p.m);
    for (const auto& h : fusion_health)
      if (h.state() == msg::SERVICE_DEGRADED && std::string(h.message()).find("EO not answering") != std::string::npos) {
        message = h.message();
        return true;
      }
    return false;
  }, 15s);
  EXPECT_TRUE(flagged) << "fusion never flagged the missing EO answers\n" << logs;
  EXPECT_TRUE(p_fusion.running());

  std::lock_guard<std::mutex> l(p.m);
  // The firm track sits on the intruder: position within 4 sigma (+ 30 m for the truth
  // sampling) of truth in the latest track lists.
  int checked = 0;
  for (auto it = p.lists.rbegin(); it != p.lists.rend() && checked < 20; ++it) {
    const msg::SimTruth* t = p.truth_at(it->header().sample_time_ns());
    core::Vec3 rel;
    core::Rae rae;
    if (!t || !truth_relative(*t, rel, rae)) continue;
    for (const auto& trk : it->tracks()) {
      if (trk.track_id() != firm_id || trk.status() == msg::TRACK_DELETED) continue;
      const core::Vec3 est(trk.state_ned()[0], trk.state_ned()[1], trk.state_ned()[2]);
      const double sigma = std::sqrt(trk.covariance_ned()[0] + trk.covariance_ned()[10] + trk.covariance_ned()[20]);
      EXPECT_LT((est - rel).norm(), 4 * sigma + 30) << "track " << firm_id << " vs truth, sigma " << sigma;
      EXPECT_NE(trk.sensors() & msg::SENSOR_RADAR, 0);
      ++checked;
    }
  }
  EXPECT_GE(checked, 10);
  // EO requests for it: predicted range/azimuth/elevation near truth at their time.
  int cues = 0;
  int64_t prev_ns = 0;
  double min_dt_s = 1e9;
  for (const auto& r : p.requests) {
    if (r.track_id() != firm_id) continue;
    const msg::SimTruth* t = p.truth_at(r.header().sample_time_ns());
    core::Vec3 rel;
    core::Rae rae;
    if (!t || !truth_relative(*t, rel, rae)) continue;
    EXPECT_NEAR(r.range_m(), rae.range_m, 4 * r.range_sigma_m() + 30);
    EXPECT_NEAR(core::angle_diff(r.azimuth_rad(), rae.azimuth_rad), 0, 4 * r.azimuth_sigma_rad() + core::deg_to_rad(0.5));
    EXPECT_NEAR(r.elevation_rad(), rae.elevation_rad, 4 * r.elevation_sigma_rad() + core::deg_to_rad(0.5));
    EXPECT_GT(r.azimuth_sigma_rad(), 0);
    if (prev_ns) min_dt_s = std::min(min_dt_s, core::ns_to_s(r.header().sample_time_ns() - prev_ns));
    prev_ns = r.header().sample_time_ns();
    ++cues;
  }
  EXPECT_GE(cues, 20);
  // 5 Hz per track in scenario time: requests at least ~0.19 s apart.
  EXPECT_GE(min_dt_s, 0.18);
  std::printf("firm track %u: %d track lists checked, %d EO requests (min spacing %.3f s)\n", firm_id, checked, cues, min_dt_s);
}
