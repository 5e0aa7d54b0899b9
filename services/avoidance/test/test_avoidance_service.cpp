// The avoidance service as a process over real DDS: a head-on track makes it publish threats
// and an active manoeuvre command; GCS_SET_AVOID_MODE off makes the command inactive.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <mutex>
#include <thread>

#include "dsaa/runtime/msg_convert.hpp"
#include "dsaa/runtime/process.hpp"
#include "dsaa/runtime/service.hpp"
#include "dsaa_msgs/Avoid.h"
#include "dsaa_msgs/AvoidPubSubTypes.h"
#include "dsaa_msgs/Gcs.h"
#include "dsaa_msgs/GcsPubSubTypes.h"
#include "dsaa_msgs/Navigation.h"
#include "dsaa_msgs/NavigationPubSubTypes.h"
#include "dsaa_msgs/Tracks.h"
#include "dsaa_msgs/TracksPubSubTypes.h"

using namespace dsaa;
using namespace std::chrono_literals;

namespace {

int test_domain() { return 150 + static_cast<int>(getpid() % 80); }

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(AvoidanceService, HeadOnTrackGivesThreatAndCommand) {
  const int domain = test_domain();
  const std::string qos = std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml";
  const std::string svc_cfg = write_file(
      "avoidance_test.yaml",
      "service: {name: avoidance}\ndds: {domain_id: " + std::to_string(domain) +
          ", qos_file: " + qos + "}\nhealth: {period_s: 0.5}\navoidance:\n  rate_hz: 10\n"
          "  mode: auto\n  stale_after_s: 2.0\n  stale_release_s: 1.5\n  alerting_config: " + std::string(DSAA_DEPLOY_DIR) +
          "/config/daidalus/DO_365B_no_SUM.conf\n");
  auto child = runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/avoidance", "--config", svc_cfg},
                                            ::testing::TempDir() + "/avoidance_test.log");

  runtime::Options o;
  o.config_path = write_file("avoidance_peer.yaml", "service: {name: avoid_peer}\ndds: {domain_id: " +
                                                        std::to_string(domain) + ", qos_file: " + qos + ", identity: harness}\n");
  runtime::Service peer("avoid_peer", o);
  std::mutex m;
  std::vector<msg::ThreatList> threats;
  std::vector<msg::ManeuverCommand> commands;
  auto tr = peer.reader<msg::ThreatListPubSubType>("dsaa/avoid/threats", "state_reliable",
                                                   [&](const msg::ThreatList& t, const runtime::SampleMeta&) {
                                                     std::lock_guard<std::mutex> l(m);
                                                     threats.push_back(t);
                                                   });
  auto cr = peer.reader<msg::ManeuverCommandPubSubType>("dsaa/avoid/command", "latched",
                                                        [&](const msg::ManeuverCommand& c, const runtime::SampleMeta&) {
                                                          std::lock_guard<std::mutex> l(m);
                                                          commands.push_back(c);
                                                        });
  auto nav_w = peer.writer<msg::NavStatePubSubType>("dsaa/nav/state", "sensor_fast");
  auto tracks_w = peer.writer<msg::TrackListPubSubType>("dsaa/tracks", "state_reliable");
  auto gcs_w = peer.writer<msg::GcsCommandPubSubType>("dsaa/gcs/commands", "event_reliable");
  for (int i = 0; i < 500 && (nav_w->matched_readers() == 0 || tracks_w->matched_readers() == 0 ||
                              tr->matched_writers() == 0 || cr->matched_writers() == 0);
       ++i)
    std::this_thread::sleep_for(10ms);
  ASSERT_GT(tracks_w->matched_readers(), 0) << "avoidance service did not come up";

  // Own-ship north at 50 m/s; intruder 5 km ahead, co-altitude, closing at 100 m/s (relative).
  auto publish_nav = [&](int k) {
    const int64_t t_ns = 1000000000LL + k * 100000000LL;
    msg::NavState n;
    n.header().sample_time_ns(t_ns);
    n.valid(true);
    n.position_ned_m(runtime::to_msg(50.0 * k * 0.1, 0, -1000));
    n.velocity_ned_mps(runtime::to_msg(50, 0, 0));
    nav_w->publish(n);
    return t_ns;
  };
  auto publish_step = [&](int k) {
    const int64_t t_ns = publish_nav(k);
    msg::TrackList tl;
    tl.header().sample_time_ns(t_ns);
    msg::Track t;
    t.track_id(42);
    t.status(msg::TRACK_FIRM);
    std::array<double, 9> x{};
    x[0] = 5000.0 - 100.0 * k * 0.1;
    x[3] = -100.0;
    t.state_ned(x);
    std::array<double, 81> p{};
    for (int d = 0; d < 6; ++d) p[d * 9 + d] = d < 3 ? 25.0 : 1.0;
    t.covariance_ned(p);
    tl.tracks().push_back(t);
    tracks_w->publish(tl);
  };
  bool active = false;
  int64_t active_sample_ns = 0;
  for (int k = 0; k < 60 && !active; ++k) {
    publish_step(k);
    std::this_thread::sleep_for(100ms);
    std::lock_guard<std::mutex> l(m);
    for (const auto& c : commands)
      if (c.active() && !active) {
        active = true;
        active_sample_ns = c.header().sample_time_ns();
      }
  }
  ASSERT_TRUE(active) << "no active manoeuvre command";
  // The threat list of the same tick travels on its own topic: it may land after the command.
  // Wait (bounded) for it and check the threat that caused the command, not whichever came last.
  auto same_tick = [&]() -> const msg::ThreatList* {
    for (const auto& t : threats)
      if (t.header().sample_time_ns() == active_sample_ns) return &t;
    return nullptr;
  };
  for (int i = 0; i < 200; ++i) {
    {
      std::lock_guard<std::mutex> l(m);
      if (same_tick()) break;
    }
    std::this_thread::sleep_for(10ms);
  }
  {
    std::lock_guard<std::mutex> l(m);
    ASSERT_NE(same_tick(), nullptr) << "no threat list for the tick that commanded the escape";
    const auto& last = *same_tick();
    ASSERT_EQ(last.threats().size(), 1u);
    EXPECT_EQ(last.threats()[0].track_id(), 42u);
    EXPECT_GE(last.max_alert_level(), 2);
    EXPECT_EQ(std::string(last.threats()[0].alerter()), "DWC_Non_Coop");
    EXPECT_GT(last.threats()[0].dcpa_sigma_m(), 0.0);  // covariance propagated
    const auto& c = commands.back();
    EXPECT_EQ(c.mode(), msg::AVOID_AUTO);
    EXPECT_EQ(c.track_id(), 42u);
    EXPECT_GT(std::abs(std::remainder(c.demanded_track_rad(), 2 * M_PI)), 0.01);  // a turn
    EXPECT_GE(c.demanded_speed_mps(), 25.0);
    EXPECT_LE(c.demanded_speed_mps(), 80.0);
  }
  // The radar loses the track (empty track lists): the threat is dead-reckoned, still listed
  // and alerting, and the escape is held, not released towards it.
  std::size_t threats_before = 0, commands_before = 0;
  {
    std::lock_guard<std::mutex> l(m);
    threats_before = threats.size();
    commands_before = commands.size();
  }
  for (int k = 60; k < 75; ++k) {
    msg::TrackList empty;
    empty.header().sample_time_ns(publish_nav(k));
    tracks_w->publish(empty);
    std::this_thread::sleep_for(100ms);
  }
  {
    std::lock_guard<std::mutex> l(m);
    ASSERT_GT(threats.size(), threats_before + 5) << "no threat lists while the track was lost";
    for (std::size_t i = threats_before + 2; i < threats.size(); ++i) {
      ASSERT_EQ(threats[i].threats().size(), 1u) << "the lost threat was dropped";
      EXPECT_EQ(threats[i].threats()[0].track_id(), 42u);
      EXPECT_GE(threats[i].max_alert_level(), 2);
    }
    for (std::size_t i = commands_before; i < commands.size(); ++i)
      EXPECT_TRUE(commands[i].active()) << "escape released while the threat was only lost: " << commands[i].reason();
  }
  // GCS switches avoidance off: the command becomes inactive with mode OFF.
  msg::GcsCommand g;
  g.command(msg::GCS_SET_AVOID_MODE);
  g.int_param(msg::AVOID_OFF);
  gcs_w->publish(g);
  bool off = false;
  for (int k = 75; k < 115 && !off; ++k) {
    publish_step(k);
    std::this_thread::sleep_for(100ms);
    std::lock_guard<std::mutex> l(m);
    const auto& c = commands.back();
    off = !c.active() && c.mode() == msg::AVOID_OFF;
  }
  EXPECT_TRUE(off);
  // Back to AUTO with the threat: the escape is active again. Then the tracks stop altogether
  // (a dead fusion; navigation goes on): the escape is held for stale_release_s after the
  // inputs went stale (stale_after_s), then released by an inactive command naming the cause.
  g.int_param(msg::AVOID_AUTO);
  gcs_w->publish(g);
  bool again = false;
  int k = 115;
  for (; k < 175 && !again; ++k) {
    publish_step(k);
    std::this_thread::sleep_for(100ms);
    std::lock_guard<std::mutex> l(m);
    again = commands.back().active() && commands.back().mode() == msg::AVOID_AUTO;
  }
  ASSERT_TRUE(again) << "no active command after AUTO again";
  const auto stopped = std::chrono::steady_clock::now();
  bool released = false;
  std::string reason;
  for (int j = 0; j < 100 && !released; ++j, ++k) {  // bounded: 10 s of navigation only
    publish_nav(k);
    std::this_thread::sleep_for(100ms);
    std::lock_guard<std::mutex> l(m);
    released = !commands.back().active();
    reason = commands.back().reason();
  }
  const double after_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - stopped).count();
  ASSERT_TRUE(released) << "the escape was never released on stale tracks";
  EXPECT_NE(reason.find("tracks stale"), std::string::npos) << reason;
  EXPECT_GE(after_s, 2.0 + 1.5 - 0.3) << "released before stale_after_s + stale_release_s";
  EXPECT_LE(after_s, 2.0 + 1.5 + 2.0) << "released late";
  EXPECT_EQ(child.stop(), 0);
}
