// Per-core parity (issue 16): tracks and navigation -> avoid::Intruder, own-ship kinematics and
// the nominal-path memory, through the avoidance service (subscribe -> convert -> call ->
// publish) and through the batch chain's path (pipeline::track_inputs, avoid::own_kinematics,
// avoid::intruders_from_tracks, avoid::AvoidanceStep), fed the same tracker reports and
// navigation states, with `avoidance.min_track_status: firm`. Every threat list and manoeuvre
// command of the service equals the batch's decision for the same cycle to the bit.
//
// Samples on the two topics arrive in any order: the service decides on the newest navigation
// state it has when a new track list comes, which is this cycle's or an earlier one. The test
// runs the batch's cycle with each candidate on a copy of the batch state and keeps the one that
// matches; a mismatch with all of them fails.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <mutex>
#include <optional>

#include "dsaa/avoid/avoidance_inputs.hpp"
#include "dsaa/config/config.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/pipeline/pipeline.hpp"
#include "dsaa/runtime/msg_convert.hpp"
#include "dsaa/runtime/participant.hpp"
#include "dsaa/runtime/sensor_convert.hpp"
#include "dsaa/testing/harness.hpp"
#include "dsaa_msgs/Avoid.h"
#include "dsaa_msgs/AvoidPubSubTypes.h"
#include "dsaa_msgs/Navigation.h"
#include "dsaa_msgs/NavigationPubSubTypes.h"
#include "dsaa_msgs/Tracks.h"
#include "dsaa_msgs/TracksPubSubTypes.h"

using namespace dsaa;
using namespace std::chrono_literals;

namespace {

constexpr int kSteps = 40;
constexpr int64_t kStepNs = 1'500'000'000;  // one decision per 1.5 simulated seconds
// The time of step k (from 1 s: a track list at time 0 reads as "none yet" to the service).
int64_t step_ns(int k) { return (k + 1) * kStepNs; }

// The own-ship: north at 40 m/s, 1000 m up, climbing gently, wings level.
struct Own {
  core::Vec3 p, v;
  double heading, pitch, roll;
};
Own own_at(int k) {
  const double t = core::ns_to_s(step_ns(k));
  return {core::Vec3(40.0 * t, 2.0 * t, -1000.0 - 0.5 * t), core::Vec3(40, 2, -0.5), std::atan2(2.0, 40.0), 0.01, 0.0};
}

// Tracker reports at step k, relative to the own-ship: a FIRM head-on intruder (6 km at 80 m/s
// closing), a COASTING one converging from the east (avoided only if coasting tracks count), a
// TENTATIVE one (never avoided).
std::vector<tracking::TrackReport> reports_at(int k) {
  const double t = core::ns_to_s(step_ns(k));
  auto report = [&](uint32_t id, tracking::TrackStatus st, core::Vec3 p, core::Vec3 v, double sigma_m) {
    tracking::TrackReport r;
    r.id = id;
    r.status = st;
    r.state.x.setZero();
    r.state.x.segment<3>(0) = p;
    r.state.x.segment<3>(3) = v;
    r.state.P.setZero();
    for (int i = 0; i < 3; ++i) {
      r.state.P(i, i) = sigma_m * sigma_m * (1.0 + 0.1 * i);
      r.state.P(i + 3, i + 3) = 4.0;
      r.state.P(i + 6, i + 6) = 1.0;
      r.state.P(i, i + 3) = r.state.P(i + 3, i) = 2.0;  // a position-velocity correlation
    }
    return r;
  };
  return {report(7, tracking::TrackStatus::Firm, {6000 - 80 * t, 30, -20 + 0.5 * t}, {-80, 0, 0.5}, 25 + 0.5 * k),
          report(8, tracking::TrackStatus::Coasting, {2100 - 35 * t, 2700 - 45 * t, -10}, {-35, -45, 0}, 60),
          report(9, tracking::TrackStatus::Tentative, {600, -400, 0}, {-40, -2, 0.5}, 80)};
}

// The ground under the own-ship the navigation state carries: 100 m below it, under the escape's
// 150 m terrain floor, so no escape may descend (service and batch alike).
constexpr double kGroundAltM = 900;

msg::NavState nav_msg(int k) {
  const Own o = own_at(k);
  msg::NavState n;
  n.header().sample_time_ns(step_ns(k));
  n.valid(true);
  n.position_ned_m(runtime::to_msg(o.p));
  n.velocity_ned_mps(runtime::to_msg(o.v));
  n.alt_m(-o.p.z());
  n.ground_alt_m(kGroundAltM);
  n.heading_rad(o.heading);
  n.pitch_rad(o.pitch);
  n.roll_rad(o.roll);
  return n;
}


// The reports on dsaa/tracks as fusion publishes them (runtime::track_to_msg).
msg::TrackList tracks_msg(int k) {
  msg::TrackList l;
  l.header().sample_time_ns(step_ns(k));
  for (const auto& r : reports_at(k)) l.tracks().push_back(runtime::track_to_msg(r));
  return l;
}

// The batch path: one decision cycle of step k on navigation step `nav_k`.
avoid::Decision batch_cycle(avoid::AvoidanceStep& step, int k, int nav_k, bool coasting_ok) {
  const Own o = own_at(nav_k);
  const auto own = avoid::own_kinematics(core::ns_to_s(step_ns(nav_k)), o.p, o.v, o.heading, o.pitch, o.roll);
  const auto in = avoid::intruders_from_tracks(own, pipeline::track_inputs(reports_at(k)), coasting_ok);
  return step.update(core::ns_to_s(step_ns(k)), own, avoid::height_above_ground(-o.p.z(), kGroundAltM), in.intruders);
}

// Whether the service's threat list is the batch decision's, field by field (exactly: the
// same doubles through the same functions; NaN equals NaN).
bool same(const msg::ThreatList& s, const avoid::Decision& d, std::string* why) {
  auto eq = [](double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; };
  auto fail = [&](const std::string& w) {
    if (why) *why = w;
    return false;
  };
  if (s.max_alert_level() != d.max_alert_level) return fail("max alert level " + std::to_string(s.max_alert_level()) + " vs " + std::to_string(d.max_alert_level));
  if (s.threats().size() != d.threats.size()) return fail("threats " + std::to_string(s.threats().size()) + " vs " + std::to_string(d.threats.size()));
  for (std::size_t i = 0; i < d.threats.size(); ++i) {
    const msg::Threat& m = s.threats()[i];
    const avoid::ThreatAssessment& a = d.threats[i].assessment;
    const std::string n = "threat " + std::to_string(i) + ": ";
    if (m.track_id() != d.threats[i].id) return fail(n + "track id");
    if (m.alert_level() != a.alert_level) return fail(n + "alert level");
    if (m.alerter() != a.alerter.substr(0, 32)) return fail(n + "alerter");
    if (!eq(m.time_to_violation_s(), a.time_to_violation_s.value_or(core::kNaN))) return fail(n + "time to violation");
    if (!eq(m.hsep_m(), a.hsep_m) || !eq(m.vsep_m(), a.cpa.vsep_m)) return fail(n + "separation");
    if (!eq(m.tcpa_s(), a.tcpa_s) || !eq(m.dcpa_m(), a.dcpa_m) || !eq(m.vcpa_m(), a.cpa.vcpa_m)) return fail(n + "CPA");
    if (!eq(m.hmd_m(), a.hmd_m) || !eq(m.vmd_m(), a.vmd_m)) return fail(n + "miss distances");
    if (!eq(m.dcpa_sigma_m(), a.cpa.dcpa_sigma_m)) return fail(n + "dcpa sigma");
  }
  return true;
}

}  // namespace

// The service instance's name: its samples' header source (a test of another session may share
// the DDS domain).
const std::string kName = "avoidance_parity";

TEST(AvoidanceParity, ServiceAndBatchDecideAlikeOnTheSameTracksAndNavigation) {
  const std::string dir = itest::scratch_dir("avoidance_parity");
  const int domain = itest::unique_domain(61);
  const std::string deploy_cfg = std::string(DSAA_DEPLOY_DIR) + "/config/";
  const auto cfg_path = itest::patched_config(
      "avoidance", dir,
      {{"avoidance.mode", "auto"},
       {"avoidance.min_track_status", "firm"},
       {"avoidance.stale_after_s", "5.0"},  // a loaded machine may take seconds between two steps
       {"avoidance.alerting_config", deploy_cfg + "daidalus/DO_365B_no_SUM.conf"}});
  // The batch path reads the same file with the same loader.
  const avoid::AvoidanceServiceConfig cfg =
      avoid::load_avoidance_service_config(config::Config::load_file(cfg_path).child("avoidance"));
  ASSERT_FALSE(cfg.coasting_ok);
  const avoid::DaidalusConfig alerting = avoid::load_alerting_config(cfg.alerting_config_path);

  runtime::Participant probe("probe", domain, std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml", "dsaa_participant", {},
                             runtime::security_from_env("harness"));
  std::mutex m;
  std::map<int64_t, msg::ThreatList> threats;
  std::map<int64_t, msg::ManeuverCommand> commands;
  auto tr = probe.reader<msg::ThreatListPubSubType>("dsaa/avoid/threats", "state_reliable",
                                                    [&](const msg::ThreatList& t, const runtime::SampleMeta&) {
                                                      if (t.header().source() != kName) return;  // another test's on this domain
                                                      std::lock_guard<std::mutex> l(m);
                                                      threats[t.header().sample_time_ns()] = t;
                                                    });
  auto cr = probe.reader<msg::ManeuverCommandPubSubType>("dsaa/avoid/command", "latched",
                                                         [&](const msg::ManeuverCommand& c, const runtime::SampleMeta&) {
                                                           if (c.header().source() != kName) return;
                                                           std::lock_guard<std::mutex> l(m);
                                                           commands[c.header().sample_time_ns()] = c;
                                                         });
  auto nav_w = probe.writer<msg::NavStatePubSubType>("dsaa/nav/state", "sensor_fast");
  auto tracks_w = probe.writer<msg::TrackListPubSubType>("dsaa/tracks", "state_reliable");
  auto svc = itest::start_service("avoidance", cfg_path, domain, dir, kName);

  // The batch chain's avoidance (the nominal-path memory in it), on the navigation steps the
  // service decided on; the same with coasting tracks allowed (the default).
  avoid::AvoidanceStep batch(alerting, cfg.limits, cfg.decision), batch_coasting(alerting, cfg.limits, cfg.decision);
  std::vector<int> nav_of;  // the navigation step the service decided step k on
  std::vector<avoid::Decision> decided;
  int active_cycles = 0, alerting_cycles = 0, coasting_avoided_by_default = 0;
  for (int k = 0; k < kSteps; ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    const int64_t t_ns = step_ns(k);
    msg::NavState nav = nav_msg(k);
    msg::TrackList tracks = tracks_msg(k);
    // Navigation first, then the tracks; both again every 50 ms until the decision is heard (a
    // sample lost before the match or by the best-effort navigation reader is sent again; the
    // service takes one decision per track list time).
    auto heard = [&] {
      std::lock_guard<std::mutex> l(m);
      return threats.count(t_ns) > 0;
    };
    const bool ok = itest::wait_until([&] {
      if (heard()) return true;
      nav_w->publish(nav);
      tracks_w->publish(tracks);
      std::this_thread::sleep_for(50ms);
      return heard();
    }, k == 0 ? 60s : 20s);
    ASSERT_TRUE(ok) << "no threat list for t " << t_ns << " ns\n" << itest::tail(dir + "/" + kName + ".log");
    msg::ThreatList got;
    {
      std::lock_guard<std::mutex> l(m);
      got = threats.at(t_ns);
    }
    // The navigation it used: this step's or an earlier one since the last step's.
    std::optional<avoid::Decision> match;
    std::string why;
    const int from = nav_of.empty() ? 0 : nav_of.back();
    for (int j = k; j >= from && !match; --j) {
      avoid::AvoidanceStep trial = batch;
      const avoid::Decision d = batch_cycle(trial, k, j, cfg.coasting_ok);
      std::string w;
      if (same(got, d, &w)) {
        match = d;
        batch = trial;
        nav_of.push_back(j);
      } else if (j == k) {
        why = w;
      }
    }
    ASSERT_TRUE(match) << "the service's threat list differs from the batch's decision on every candidate navigation: " << why;
    EXPECT_LE(k - nav_of.back(), 1) << "the service decided on navigation " << (k - nav_of.back()) << " steps old";
    for (const auto& th : got.threats()) EXPECT_EQ(th.track_id(), 7u) << "only the FIRM track is avoided (min_track_status: firm)";
    decided.push_back(*match);
    active_cycles += match->active ? 1 : 0;
    alerting_cycles += match->max_alert_level > 0 ? 1 : 0;
    // The same inputs with coasting tracks allowed: the coasting intruder counts, so the key is
    // what made the difference.
    for (const auto& th : batch_cycle(batch_coasting, k, nav_of.back(), true).threats)
      coasting_avoided_by_default += th.id == 8 ? 1 : 0;
  }

  // Every command the service published is the batch's decision at that cycle (published on a
  // change; mode auto: active as decided).
  std::map<int64_t, msg::ManeuverCommand> cmds;
  ASSERT_TRUE(itest::wait_until([&] {
    std::lock_guard<std::mutex> l(m);
    return !commands.empty();
  }, 10s)) << itest::tail(dir + "/" + kName + ".log");
  {
    std::lock_guard<std::mutex> l(m);
    cmds = commands;
  }
  int compared = 0;
  for (const auto& [t_ns, c] : cmds) {
    const int k = static_cast<int>(t_ns / kStepNs) - 1;
    ASSERT_GE(k, 0);
    ASSERT_LT(k, static_cast<int>(decided.size()));
    const avoid::Decision& d = decided[std::size_t(k)];
    SCOPED_TRACE("command at step " + std::to_string(k));
    EXPECT_EQ(c.active(), d.active);
    EXPECT_EQ(c.alert_level(), d.max_alert_level);
    EXPECT_EQ(c.track_id(), static_cast<uint32_t>(d.cause_id));
    EXPECT_EQ(c.demanded_speed_mps(), d.reference.speed_mps);
    EXPECT_EQ(c.demanded_flight_path_rad(), d.reference.flight_path_rad);
    EXPECT_EQ(c.demanded_track_rad(), core::wrap_two_pi(d.reference.track_rad));
    EXPECT_EQ(c.reason(), d.reason.substr(0, 96));
    ++compared;
  }
  std::printf("avoidance parity: %d cycles equal (%d alerting, %d with an active escape), %d commands equal; batch "
              "with coasting tracks: the coasting intruder a threat in %d cycles\n",
              kSteps, alerting_cycles, active_cycles, compared, coasting_avoided_by_default);
  EXPECT_LT(alerting_cycles, kSteps) << "the encounter should begin quiet";
  EXPECT_GT(active_cycles, 0) << "the encounter should make an escape: the test compares decisions, not only quiet cycles";
  EXPECT_GE(compared, 2);
  EXPECT_GT(coasting_avoided_by_default, 0) << "the coasting intruder should be a threat when coasting tracks count";
  EXPECT_TRUE(svc.running()) << itest::tail(dir + "/" + kName + ".log");
}
