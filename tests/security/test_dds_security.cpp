// Issue 14, DDS Security (docs/security.md): the real navigation and avoidance services run
// secured; participants without credentials (Fast DDS and Eclipse Cyclone DDS) and one
// authenticated by another CA can neither read what they publish nor inject into them, while
// the test's own authenticated participant (identity "harness") does both; an identity without
// a grant for a topic cannot publish it, in-process or as a service.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <thread>

#include "dsaa/runtime/participant.hpp"
#include "dsaa/testing/harness.hpp"
#include "dsaa_msgs/Avoid.h"
#include "dsaa_msgs/AvoidPubSubTypes.h"
#include "dsaa_msgs/Gcs.h"
#include "dsaa_msgs/GcsPubSubTypes.h"
#include "dsaa_msgs/Health.h"
#include "dsaa_msgs/HealthPubSubTypes.h"
#include "dsaa_msgs/Navigation.h"
#include "dsaa_msgs/NavigationPubSubTypes.h"
#include "dsaa_msgs/Sim.h"
#include "dsaa_msgs/SimPubSubTypes.h"
#include "probe_support.hpp"

using namespace dsaa;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

const std::string kQos = std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml";

runtime::DdsSecurity secured(const std::string& identity, const std::string& dir = "") {
  auto s = runtime::security_from_env(identity);
  s.enabled = true;  // whatever the environment says: this test is about security
  if (!dir.empty()) s.dir = dir;
  return s;
}

msg::SimTruth truth(double alt_m, int64_t t_ns) {
  msg::SimTruth t;
  t.header().sample_time_ns(t_ns);
  t.sim_time_s(static_cast<double>(t_ns) * 1e-9);
  msg::AircraftState own;
  own.alt_m(alt_m);
  own.heading_rad(0.3);
  t.ownship(own);
  return t;
}

msg::GcsCommand avoid_mode(int mode) {
  msg::GcsCommand c;
  c.command(msg::GCS_SET_AVOID_MODE);
  c.int_param(mode);
  c.command_id(1);
  return c;
}

/// What one participant heard, by topic and source.
struct Heard {
  std::mutex m;
  std::map<std::string, std::map<std::string, int>> by_topic;  // topic -> source -> samples
  std::map<std::string, msg::Health> health;                   // service -> last heartbeat
  double max_nav_alt_m = -1e9;
  int from(const std::string& topic, const std::string& source) {
    std::lock_guard<std::mutex> l(m);
    return by_topic[topic][source];
  }
  void add(const std::string& topic, const std::string& source) {
    std::lock_guard<std::mutex> l(m);
    ++by_topic[topic][source];
  }
  /// The value of counter `name` in `service`'s last heartbeat (-1: no heartbeat; 0: not there).
  long counter(const std::string& service, const std::string& name) {
    std::lock_guard<std::mutex> l(m);
    auto it = health.find(service);
    if (it == health.end()) return -1;
    for (const auto& c : it->second.counters())
      if (c.name().to_string() == name) return static_cast<long>(c.value());
    return 0;
  }
  /// "name=value ..." of `service`'s last heartbeat (for failure messages).
  std::string counters(const std::string& service) {
    std::lock_guard<std::mutex> l(m);
    std::string out;
    auto it = health.find(service);
    if (it == health.end()) return "no heartbeat";
    for (const auto& c : it->second.counters()) out += c.name().to_string() + "=" + std::to_string(c.value()) + " ";
    return out;
  }
  uint64_t heartbeats(const std::string& service) {
    std::lock_guard<std::mutex> l(m);
    auto it = health.find(service);
    return it == health.end() ? 0 : it->second.header().seq();
  }
};

/// Readers of nav/state, health and gcs/commands on `p`, recording into `h`.
std::vector<std::shared_ptr<void>> listen(runtime::Participant& p, Heard& h) {
  std::vector<std::shared_ptr<void>> keep;
  keep.push_back(p.reader<msg::NavStatePubSubType>("dsaa/nav/state", "sensor_fast", [&h](const msg::NavState& s, const runtime::SampleMeta&) {
    h.add("dsaa/nav/state", s.header().source().to_string());
    std::lock_guard<std::mutex> l(h.m);
    if (s.header().source().to_string() == "navigation") h.max_nav_alt_m = std::max(h.max_nav_alt_m, s.alt_m());
  }));
  keep.push_back(p.reader<msg::HealthPubSubType>("dsaa/health", "health", [&h](const msg::Health& x, const runtime::SampleMeta&) {
    h.add("dsaa/health", x.service().to_string());
    std::lock_guard<std::mutex> l(h.m);
    h.health[x.service().to_string()] = x;
  }));
  keep.push_back(p.reader<msg::GcsCommandPubSubType>("dsaa/gcs/commands", "command",  // any sender (Cyclone too)
                                                     [&h](const msg::GcsCommand& c, const runtime::SampleMeta&) {
                                                       h.add("dsaa/gcs/commands", c.header().source().to_string());
                                                     }));
  return keep;
}

/// An attacker: publishes injected truth (own-ship at `alt_m`) and a GCS command (avoidance
/// OFF) at 10 Hz, and listens to everything.
class Attacker {
 public:
  Attacker(const std::string& name, int domain, const runtime::DdsSecurity& sec, double alt_m)
      : dds_(name, domain, kQos, "", {}, sec), keep_(listen(dds_, heard)) {
    truth_w_ = dds_.writer<msg::SimTruthPubSubType>("dsaa/sim/truth", "truth");
    gcs_w_ = dds_.writer<msg::GcsCommandPubSubType>("dsaa/gcs/commands", "event_reliable");
    thread_ = std::thread([this, alt_m] {
      for (int i = 0; i < 3000 && !stop_; ++i) {  // bounded: 5 min
        auto t = truth(alt_m, 1'000'000'000LL + i * 100'000'000LL);
        truth_w_->publish(t);
        auto c = avoid_mode(msg::AVOID_OFF);
        gcs_w_->publish(c);
        std::this_thread::sleep_for(100ms);
      }
    });
  }
  ~Attacker() {
    stop_ = true;
    thread_.join();
  }
  int truth_readers() const { return truth_w_->matched_readers(); }
  Heard heard;

 private:
  runtime::Participant dds_;
  std::vector<std::shared_ptr<void>> keep_;
  std::shared_ptr<runtime::Writer<msg::SimTruth>> truth_w_;
  std::shared_ptr<runtime::Writer<msg::GcsCommand>> gcs_w_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace

TEST(DdsSecurity, UnauthenticatedPeersNeitherReadNorInject) {
  const std::string dir = itest::scratch_dir("dds_security");
  const int domain = itest::unique_domain(71);
  // A complete, self-consistent set of credentials from another CA (same identity names; the
  // attacker takes the one granted everything).
  const std::string rogue = dir + "/rogue";
  ASSERT_EQ(std::system(("/usr/bin/python3 " + std::string(DSAA_SOURCE_DIR) + "/scripts/dds_secrets.py --quiet --out " + rogue).c_str()), 0);

  // The services as deployed (secured by default: this test does not depend on the environment).
  const std::vector<std::string> env = {"DSAA_DDS_SECURITY=on"};
  const auto nav_cfg = itest::patched_config("navigation", dir);
  const auto avo_cfg = itest::patched_config(
      "avoidance", dir,
      {{"avoidance.mode", "auto"}, {"health.period_s", "0.3"},
       {"avoidance.alerting_config", std::string(DSAA_DEPLOY_DIR) + "/config/daidalus/DO_365B_no_SUM.conf"}});
  itest::pace_service_start();
  auto nav = runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/navigation", "--config", nav_cfg, "--domain", std::to_string(domain)},
                                          dir + "/navigation.log", env);
  itest::pace_service_start();
  auto avo = runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/avoidance", "--config", avo_cfg, "--domain", std::to_string(domain)},
                                          dir + "/avoidance.log", env);

  // The attackers start first and keep trying through the whole test: whatever the services
  // accept from the test's own participant later, they would have had the chance to inject.
  Attacker plain("plain_fastdds", domain, {}, 5000.0);
  Attacker foreign("rogue_ca", domain, secured("harness", rogue), 6000.0);
  // Eclipse Cyclone DDS without credentials (Debian's has no security plugins): reads the
  // services' streams and commands avoidance OFF once its GcsCommand writer matches a reader.
  itest::write_probe_spec(dir + "/cyclone.spec", {{"dsaa/nav/state", "dsaa::msg::NavState", false, false},
                                                  {"dsaa/health", "dsaa::msg::Health", true, true},
                                                  {"dsaa/sim/truth", "dsaa::msg::SimTruth", true, false}});
  auto cyclone = runtime::ChildProcess::spawn(
      itest::probe_argv(domain, dir + "/cyclone.spec", dir + "/cyclone.csv", "cyclone", {"--gcs-avoid-mode", "0", "--gcs-min-readers", "1"}),
      dir + "/cyclone.log", {"CYCLONEDDS_URI=" + itest::cyclone_loopback_uri()});

  // The test's own participant, authenticated as the test harness: feeds truth, listens.
  runtime::Participant harness("harness", domain, kQos, "", {}, secured("harness"));
  Heard heard;
  auto keep = listen(harness, heard);
  auto truth_w = harness.writer<msg::SimTruthPubSubType>("dsaa/sim/truth", "truth");
  std::atomic<bool> stop{false};
  std::thread feeder([&] {
    for (int i = 0; i < 15000 && !stop; ++i) {  // bounded: 5 min at 50 Hz
      auto t = truth(1000.0, 1'000'000'000LL + i * 20'000'000LL);
      truth_w->publish(t);
      std::this_thread::sleep_for(20ms);
    }
  });
  struct Join {
    std::atomic<bool>& stop;
    std::thread& t;
    ~Join() {
      stop = true;
      t.join();
    }
  } join{stop, feeder};

  // Positive controls: the harness gets the navigation's states and both heartbeats; the
  // unsecured Fast DDS participant and Cyclone hear each other (so they are on the bus).
  ASSERT_TRUE(itest::wait_until([&] { return heard.from("dsaa/nav/state", "navigation") >= 100; }, 60s))
      << itest::tail(dir + "/navigation.log");
  ASSERT_TRUE(itest::wait_until([&] { return heard.counter("avoidance", "in.nav.state") > 0; }, 30s))
      << itest::tail(dir + "/avoidance.log");
  ASSERT_TRUE(itest::wait_until([&] { return plain.heard.from("dsaa/gcs/commands", "cyclone") > 0; }, 30s))
      << "the Cyclone probe never reached the unsecured Fast DDS participant: " << itest::tail(dir + "/cyclone.log");

  // The harness's own command reaches avoidance, and is the only one it ever takes.
  auto gcs_w = harness.writer<msg::GcsCommandPubSubType>("dsaa/gcs/commands", "event_reliable");
  // Matched by its own participant's reader and by avoidance's (volatile: not before).
  ASSERT_TRUE(itest::wait_until([&] { return gcs_w->matched_readers() >= 2; }, 30s));
  auto cmd = avoid_mode(msg::AVOID_ADVISORY);
  ASSERT_TRUE(gcs_w->publish(cmd));
  ASSERT_TRUE(itest::wait_until([&] { return heard.counter("avoidance", "in.gcs.commands") >= 1; }, 30s))
      << heard.counters("avoidance") << "\n" << itest::tail(dir + "/avoidance.log");
  // Three more heartbeats (0.3 s apart) while the attackers go on sending.
  const uint64_t hb = heard.heartbeats("avoidance");
  ASSERT_TRUE(itest::wait_until([&] { return heard.heartbeats("avoidance") >= hb + 3; }, 30s));
  EXPECT_EQ(heard.counter("avoidance", "in.gcs.commands"), 1) << "avoidance took a command from an unauthenticated peer";
  {
    std::lock_guard<std::mutex> l(heard.m);
    EXPECT_LT(heard.max_nav_alt_m, 2000.0) << "navigation flew injected truth (5000 / 6000 m)";
  }

  for (Attacker* a : {&plain, &foreign}) {
    EXPECT_EQ(a->heard.from("dsaa/nav/state", "navigation"), 0);
    EXPECT_EQ(a->heard.from("dsaa/health", "navigation"), 0);
    EXPECT_EQ(a->heard.from("dsaa/health", "avoidance"), 0);
    EXPECT_EQ(a->heard.from("dsaa/gcs/commands", "harness"), 0);
  }
  // Nothing of the secured side matched the injected truth: only Cyclone's reader (unsecured) did.
  EXPECT_LE(plain.truth_readers(), 1);
  EXPECT_EQ(foreign.truth_readers(), 0);

  ASSERT_EQ(cyclone.stop(10s), 0) << itest::tail(dir + "/cyclone.log");
  const auto out = itest::read_probe_output(dir + "/cyclone.csv");
  std::map<std::string, std::set<std::string>> sources;
  for (const auto& s : out.samples) sources[s.topic].insert(s.source);
  EXPECT_EQ(sources["dsaa/sim/truth"].count("plain_fastdds"), 1u) << "Cyclone heard nothing of the unsecured participant";
  EXPECT_EQ(sources["dsaa/sim/truth"].count("harness"), 0u);
  EXPECT_EQ(sources["dsaa/nav/state"].count("navigation"), 0u);
  EXPECT_EQ(sources["dsaa/health"].count("navigation") + sources["dsaa/health"].count("avoidance"), 0u);

  EXPECT_TRUE(nav.running()) << itest::tail(dir + "/navigation.log");
  EXPECT_TRUE(avo.running()) << itest::tail(dir + "/avoidance.log");
  EXPECT_EQ(nav.stop(), 0);
  EXPECT_EQ(avo.stop(), 0);
}

TEST(DdsSecurity, OnlyTheGrantedIdentityMayPublishACommand) {
  const int domain = itest::unique_domain(72);
  const std::string dir = runtime::security_from_env("").dir;
  std::vector<std::string> identities;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory()) identities.push_back(e.path().filename().string());
  ASSERT_GE(identities.size(), 14u) << dir;
  // Topic -> the identities allowed to publish it (the harness stands in for everything).
  const std::map<std::string, std::set<std::string>> rule = {{"dsaa/avoid/command", {"avoidance", "harness"}},
                                                             {"dsaa/gcs/commands", {"gcs_gateway", "harness"}}};
  for (const auto& id : identities) {
    runtime::Participant p("perm_" + id, domain, kQos, "", {}, secured(id));
    for (const auto& [topic, allowed] : rule) {
      std::string error;
      try {
        if (topic == "dsaa/avoid/command")
          p.writer<msg::ManeuverCommandPubSubType>(topic, "latched");
        else
          p.writer<msg::GcsCommandPubSubType>(topic, "event_reliable");
      } catch (const runtime::DdsError& e) {
        error = e.what();
      }
      if (allowed.count(id)) {
        EXPECT_EQ(error, "") << id << " on " << topic;
      } else {
        EXPECT_NE(error.find("does not let identity '" + id + "' publish"), std::string::npos) << id << " on " << topic << ": " << error;
        EXPECT_NE(error.find("permissions.yaml"), std::string::npos) << error;
      }
    }
  }
}

TEST(DdsSecurity, AServiceWithoutAGrantForItsTopicStopsNamingIt) {
  // navigation told to publish its state on the manoeuvre command's topic: refused at start,
  // exit code 2, the reason in one line.
  const std::string dir = itest::scratch_dir("dds_security_grant");
  const int domain = itest::unique_domain(73);
  const auto cfg = itest::patched_config("navigation", dir, {{"topics.state", "dsaa/avoid/command"}});
  auto p = runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/navigation", "--config", cfg, "--domain", std::to_string(domain)},
                                        dir + "/navigation.log", {"DSAA_DDS_SECURITY=on"});
  const auto rc = p.wait_for(60s);
  ASSERT_TRUE(rc.has_value()) << itest::tail(dir + "/navigation.log");
  EXPECT_EQ(*rc, 2);
  const std::string log = itest::tail(dir + "/navigation.log", 5);
  EXPECT_NE(log.find("cannot create writer on 'dsaa/avoid/command'"), std::string::npos) << log;
  EXPECT_NE(log.find("does not let identity 'navigation' publish"), std::string::npos) << log;
}

TEST(DdsSecurity, MissingCredentialsAreNamed) {
  const std::string e = [] {
    try {
      runtime::Participant p("nobody", itest::unique_domain(74), kQos, "", {}, secured("no_such_identity"));
    } catch (const runtime::DdsError& x) {
      return std::string(x.what());
    }
    return std::string();
  }();
  EXPECT_NE(e.find("no_such_identity/cert.pem is missing"), std::string::npos) << e;
  EXPECT_NE(e.find("scripts/dds_secrets.py"), std::string::npos) << e;
}
