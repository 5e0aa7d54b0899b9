// The runtime over real DDS in one process: header stamping, counters, health heartbeat.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <functional>
#include <optional>
#include <thread>

#include "dsaa/runtime/service.hpp"
#include "dsaa_msgs/Health.h"
#include "dsaa_msgs/HealthPubSubTypes.h"
#include "dsaa_msgs/Navigation.h"
#include "dsaa_msgs/NavigationPubSubTypes.h"

using namespace dsaa;
using namespace std::chrono_literals;

namespace {
std::string write_config(const std::string& name, int domain) {
  const std::string path = ::testing::TempDir() + "/" + name + ".yaml";
  std::ofstream(path) << "service: {name: " << name << "}\ndds: {domain_id: " << domain
                      << ", qos_file: " << DSAA_DEPLOY_DIR << "/qos/dsaa_qos.xml, identity: harness}\nhealth: {period_s: 0.2}\n";
  return path;
}
int test_domain() { return 100 + static_cast<int>(getpid() % 100); }

/// Sets an environment variable for a scope and restores what was there (set or not) on the way
/// out, failed assertion included: the switches tested here (DSAA_DDS_SECURITY, ...) may be set by
/// whoever runs the suite.
class ScopedEnv {
 public:
  explicit ScopedEnv(std::string name) : name_(std::move(name)) {
    if (const char* v = std::getenv(name_.c_str())) old_ = v;
  }
  ScopedEnv(std::string name, const std::string& value) : ScopedEnv(std::move(name)) { set(value); }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;
  ~ScopedEnv() {
    if (old_) setenv(name_.c_str(), old_->c_str(), 1);
    else unsetenv(name_.c_str());
  }
  void set(const std::string& value) { setenv(name_.c_str(), value.c_str(), 1); }
  void unset() { unsetenv(name_.c_str()); }

 private:
  std::string name_;
  std::optional<std::string> old_;
};
}  // namespace

TEST(RuntimeDds, WriterStampsHeaderAndReaderCounts) {
  runtime::Options o;
  o.config_path = write_config("rt_pub", test_domain());
  runtime::Service pub("rt_pub", o);
  o.config_path = write_config("rt_sub", test_domain());
  runtime::Service sub("rt_sub", o);

  std::mutex m;
  std::vector<msg::NavState> got;
  auto r = sub.reader<msg::NavStatePubSubType>("dsaa/nav/state", "sensor_fast", [&](const msg::NavState& s, const runtime::SampleMeta&) {
    std::lock_guard<std::mutex> l(m);
    got.push_back(s);
  });
  auto w = pub.writer<msg::NavStatePubSubType>("dsaa/nav/state", "sensor_fast");
  // Best effort: both sides must have matched, or the first samples are (rightly) dropped.
  for (int i = 0; i < 300 && (w->matched_readers() == 0 || r->matched_writers() == 0); ++i) std::this_thread::sleep_for(10ms);
  ASSERT_GT(r->matched_writers(), 0);
  ASSERT_GT(w->matched_readers(), 0);
  for (int i = 0; i < 5; ++i) {
    msg::NavState s;
    s.header().sample_time_ns(1000 + i);
    s.heading_rad(0.5);
    w->publish(s);
    std::this_thread::sleep_for(20ms);
  }
  for (int i = 0; i < 100; ++i) {
    {
      std::lock_guard<std::mutex> l(m);
      if (got.size() == 5) break;
    }
    std::this_thread::sleep_for(10ms);
  }
  std::lock_guard<std::mutex> l(m);
  ASSERT_EQ(got.size(), 5u);
  EXPECT_EQ(got[0].header().seq(), 1u);
  EXPECT_EQ(got[4].header().seq(), 5u);
  EXPECT_EQ(got[2].header().sample_time_ns(), 1002);
  EXPECT_EQ(got[0].header().source(), "rt_pub");
  EXPECT_GT(got[0].header().publish_time_ns(), 1600000000LL * 1000000000LL);
  EXPECT_EQ(pub.counters().get("out.nav.state"), 5u);
  EXPECT_EQ(sub.counters().get("in.nav.state"), 5u);
}

TEST(RuntimeDds, HealthHeartbeatCarriesStateCountersAndResources) {
  runtime::Options o;
  o.config_path = write_config("rt_health", test_domain() + 1);
  runtime::Service svc("rt_health", o);
  o.config_path = write_config("rt_monitor", test_domain() + 1);
  runtime::Service mon("rt_monitor", o);
  std::mutex m;
  std::optional<msg::Health> last;
  auto r = mon.reader<msg::HealthPubSubType>("dsaa/health", "health", [&](const msg::Health& h, const runtime::SampleMeta&) {
    if (h.service() != "rt_health") return;
    std::lock_guard<std::mutex> l(m);
    last = h;
  });
  svc.counters().add("err.test", 3);
  svc.counters().set("link_up", 1);
  svc.set_state(runtime::State::Degraded, "radar link down");
  for (int i = 0; i < 300; ++i) {
    {
      std::lock_guard<std::mutex> l(m);
      if (last && last->state() == msg::SERVICE_DEGRADED && !last->counters().empty()) break;
    }
    std::this_thread::sleep_for(10ms);
  }
  std::lock_guard<std::mutex> l(m);
  ASSERT_TRUE(last);
  EXPECT_EQ(last->state(), msg::SERVICE_DEGRADED);
  EXPECT_EQ(last->message(), "radar link down");
  EXPECT_EQ(last->pid(), static_cast<uint32_t>(getpid()));
  EXPECT_GT(last->rss_bytes(), 1000000u);
  bool found = false;
  for (const auto& c : last->counters())
    if (c.name() == "err.test") found = c.value() == 3;
  EXPECT_TRUE(found);
}

TEST(RuntimeDds, UnknownProfileIsAClearError) {
  runtime::Options o;
  o.config_path = write_config("rt_bad", test_domain() + 2);
  runtime::Service svc("rt_bad", o);
  try {
    svc.writer<msg::NavStatePubSubType>("dsaa/nav/state", "no_such_profile");
    FAIL();
  } catch (const runtime::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("QoS profile 'no_such_profile'"), std::string::npos);
  }
}

TEST(RuntimeDds, SetOverridesTheConfigFile) {
  const std::string path = write_config("rt_set", test_domain() + 3);
  const char* argv[] = {"svc", "--config", path.c_str(), "--set", "service.name=rt_renamed", "--set", "extra.mode=advisory"};
  const runtime::Options o = runtime::parse_options(7, const_cast<char**>(argv), "svc");
  ASSERT_EQ(o.overrides.size(), 2u);
  runtime::Service svc("rt_set", o);
  EXPECT_EQ(svc.name(), "rt_renamed");
  EXPECT_EQ(svc.config().child("extra").get<std::string>("mode"), "advisory");
  const char* bad[] = {"svc", "--config", path.c_str(), "--set", "novalue"};
  try {
    runtime::parse_options(5, const_cast<char**>(bad), "svc");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--set needs KEY=VALUE (got 'novalue')");
  }
}

// Issue 12: a participant never sends on an interface its profile does not list.
namespace {
const std::string kQos = std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml";
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const runtime::DdsError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(RuntimeTransports, DefaultProfileIsLoopbackUdpSharedMemoryOptIn) {
  runtime::Participant p("rt_default", test_domain(), kQos);
  EXPECT_EQ(p.transports(), "UDPv4 on 127.0.0.1");
  runtime::Participant q("rt_named", test_domain(), kQos, "dsaa_participant");
  EXPECT_EQ(q.transports(), "UDPv4 on 127.0.0.1");
  runtime::Participant s("rt_shm", test_domain(), kQos, "dsaa_participant_shm");
  EXPECT_EQ(s.transports(), "SHM, UDPv4 on 127.0.0.1");
}

TEST(RuntimeTransports, UdpProfileNeedsItsInterfacesNamed) {
  const std::string e = error_of([] { runtime::Participant p("rt_udp", test_domain(), kQos, "dsaa_participant_udp"); });
  EXPECT_NE(e.find("without an interface whitelist"), std::string::npos) << e;
  EXPECT_NE(e.find("dds.interfaces"), std::string::npos) << e;
  // Names resolve to their IPv4 addresses (Fast DDS 2.9 whitelists take addresses only).
  runtime::Participant named("rt_udp_lo", test_domain(), kQos, "dsaa_participant_udp", {"lo"});
  EXPECT_EQ(named.transports().rfind("UDPv4 on 127.0.0.1", 0), 0u) << named.transports();
  runtime::Participant addr("rt_udp_addr", test_domain(), kQos, "dsaa_participant_udp", {"127.0.0.1"});
  EXPECT_EQ(addr.transports(), "UDPv4 on 127.0.0.1");
}

TEST(RuntimeTransports, DiscoveryServersFromTheEnvironment) {
  // DSAA_DISCOVERY_SERVERS makes the participant a client of those servers (networks without
  // multicast; the exchange itself: test_netns_split, DiscoveryServerWithoutMulticast).
  ScopedEnv env("DSAA_DISCOVERY_SERVERS", "127.0.0.1:11811;;127.0.0.1:11813");
  {
    runtime::Participant p("rt_ds", test_domain(), kQos, "dsaa_participant_udp", {"lo"});
    EXPECT_NE(p.transports().find("discovery servers 0@127.0.0.1:11811, 2@127.0.0.1:11813"), std::string::npos) << p.transports();
  }
  for (const char* bad : {"127.0.0.1", "127.0.0.1:0", "localhost:11811", "127.0.0.1:11811x", ";"}) {
    env.set(bad);
    const std::string e = error_of([] { runtime::Participant p("rt_ds_bad", test_domain(), kQos, "dsaa_participant_udp", {"lo"}); });
    EXPECT_NE(e.find("DSAA_DISCOVERY_SERVERS"), std::string::npos) << bad << ": " << e;
  }
}

TEST(RuntimeTransports, BadInterfacesAreNamedInTheError) {
  EXPECT_NE(error_of([] { runtime::Participant p("rt_x", test_domain(), kQos, "dsaa_participant_udp", {"nosuch0"}); })
                .find("no network interface 'nosuch0'"),
            std::string::npos);
}

TEST(RuntimeTransports, BuiltinTransportsAreRefused) {
  // A profile as Fast DDS has it by default: built-in SHM + UDP on every interface.
  const std::string xml = ::testing::TempDir() + "/rt_builtin.xml";
  std::ofstream(xml) << "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
                        "<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\"><profiles>"
                        "<participant profile_name=\"rt_everywhere\"><rtps/></participant></profiles></dds>\n";
  const std::string e = error_of([&] { runtime::Participant p("rt_b", test_domain(), xml, "rt_everywhere"); });
  EXPECT_NE(e.find("built-in transports"), std::string::npos) << e;
}

TEST(RuntimeTransports, ServiceTakesInterfacesFromConfigAndEnvironment) {
  const std::string path = ::testing::TempDir() + "/rt_ifaces.yaml";
  std::ofstream(path) << "service: {name: rt_ifaces}\ndds: {domain_id: " << test_domain() << ", qos_file: " << kQos
                      << ", participant_profile: dsaa_participant_udp, interfaces: [lo], identity: harness}\n";
  runtime::Options o;
  o.config_path = path;
  {
    runtime::Service s("rt_ifaces", o);
    EXPECT_EQ(s.dds().transports().rfind("UDPv4 on 127.0.0.1", 0), 0u) << s.dds().transports();
  }
  {
    ScopedEnv env("DSAA_DDS_INTERFACES", "127.0.0.1");
    runtime::Service s("rt_ifaces", o);
    EXPECT_EQ(s.dds().transports(), "UDPv4 on 127.0.0.1");
  }
  std::ofstream(path) << "service: {name: rt_ifaces}\ndds: {domain_id: " << test_domain() << ", qos_file: " << kQos
                      << ", interface: [lo]}\n";
  EXPECT_THROW(runtime::Service("rt_ifaces", o), std::exception);  // a misspelt key is refused
}

TEST(RuntimeSecurity, ConfigAndEnvironmentChooseIt) {
  const std::string path = ::testing::TempDir() + "/rt_sec.yaml";
  runtime::Options o;
  o.config_path = path;
  ScopedEnv env("DSAA_DDS_SECURITY");
  env.unset();
  auto write = [&](const std::string& dds_extra) {
    std::ofstream(path) << "service: {name: rt_sec}\ndds: {domain_id: " << test_domain() + 4 << ", qos_file: " << kQos << dds_extra
                        << "}\n";
  };
  write(", identity: harness");
  {
    runtime::Service s("rt_sec", o);
    EXPECT_EQ(s.dds().security_summary(), "unsecured");  // off by default
  }
  write(", security: true, identity: harness");
  {
    runtime::Service s("rt_sec", o);
    EXPECT_EQ(s.dds().security_summary(), "secured as dsaa.harness");
  }
  write(", security: false");
  {
    runtime::Service s("rt_sec", o);
    EXPECT_EQ(s.dds().security_summary(), "unsecured");
  }
  // The environment's switch wins over the config's either way.
  env.set("on");
  write(", security: false, identity: harness");
  {
    runtime::Service s("rt_sec", o);
    EXPECT_EQ(s.dds().security_summary(), "secured as dsaa.harness");
  }
  env.set("off");
  write(", identity: no_such_identity");
  {
    runtime::Service s("rt_sec", o);
    EXPECT_EQ(s.dds().security_summary(), "unsecured");
  }
  env.set("maybe");
  try {
    runtime::Service s("rt_sec", o);
    ADD_FAILURE() << "DSAA_DDS_SECURITY=maybe accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("DSAA_DDS_SECURITY must be on or off (got 'maybe')"), std::string::npos) << e.what();
  }
  env.unset();
  // Secured, the identity is the service's kind unless dds.identity says otherwise: there is
  // no identity "rt_sec", and the error names the missing file.
  write(", security: true");
  try {
    runtime::Service s("rt_sec", o);
    ADD_FAILURE() << "an identity without credentials was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("rt_sec/cert.pem is missing"), std::string::npos) << e.what();
  }
  write(", security: maybe");
  EXPECT_THROW(runtime::Service("rt_sec", o), std::exception);
}

// A remote participant as the peer watch records it (the join-check tests below).
static runtime::PeerState make_peer(const std::string& name, const std::string& subject, double discovered, double authenticated = -1,
                             bool refused = false) {
  runtime::PeerState p;
  p.name = name;
  p.subject = subject;
  p.discovered_s = discovered;
  p.authenticated_s = authenticated;
  p.refused = refused;
  return p;
}

// The peers a secured service reports as stuck (dds.unauthenticated_peers): an identity,
// unauthenticated after_s after discovery, not refused, and not the GUID a rejoined peer left
// behind (a newer participant of the same name and subject has authenticated).
TEST(RuntimeSecurity, StuckPeersLeaveOutWhatARejoinLeftBehind) {
  auto peer = [](const std::string& guid, const std::string& name, double discovered, double authenticated = -1,
                 bool refused = false, const std::string& subject = "CN=dsaa.navigation") {
    auto p = make_peer(name, subject, discovered, authenticated, refused);
    p.guid = guid;
    return p;
  };
  const double now = 100, after = 10;
  auto guids = [](const std::vector<runtime::PeerState>& v) {
    std::string s;
    for (const auto& p : v) s += p.guid + " ";
    return s;
  };
  // Stuck: old enough, unauthenticated. Not stuck: too recent, authenticated, refused, no identity.
  EXPECT_EQ(guids(runtime::stuck_peers({peer("a", "nav1", 85), peer("b", "nav2", 95), peer("c", "nav3", 80, 81),
                                        peer("d", "nav4", 80, -1, true), peer("e", "tool", 80, -1, false, "")},
                                       now, after)),
            "a ");
  // nav2's old GUID, left behind by its rejoin, is superseded by its authenticated new one...
  EXPECT_EQ(guids(runtime::stuck_peers({peer("old", "nav2", 80), peer("new", "nav2", 86, 88)}, now, after)), "");
  // ... but not by an older one, an unauthenticated one, or another service's.
  EXPECT_EQ(guids(runtime::stuck_peers({peer("old", "nav2", 80), peer("new", "nav2", 70, 71)}, now, after)), "old ");
  EXPECT_EQ(guids(runtime::stuck_peers({peer("old", "nav2", 80), peer("new", "nav2", 95)}, now, after)), "old ");
  EXPECT_EQ(guids(runtime::stuck_peers({peer("old", "nav2", 80), peer("x", "nav3", 86, 88)}, now, after)), "old ");
}

// The join check's decision (docs/security.md, "Start-up"): wait for every peer with an
// identity the plugin accepts, make the participant anew for one unauthenticated kJoinStuckS
// after its discovery, never wait for a peer without DDS Security or one the plugin refused.
TEST(RuntimeSecurity, JoinDecisionWaitsForIdentitiesAndRejoinsForStuckOnes) {
  using runtime::JoinDecision;
  using runtime::Participant;
  auto peer = [](auto&&... a) { return make_peer(a...); };
  const double t0 = 100;
  // Nobody yet: done once one announcement period has passed, not before.
  EXPECT_EQ(runtime::join_decision({}, t0 + 0.5, t0).kind, JoinDecision::Wait);
  EXPECT_EQ(runtime::join_decision({}, t0 + Participant::kJoinMinS, t0).kind, JoinDecision::Done);
  // A peer whose handshake is under way is waited for; once authenticated, done.
  std::vector<runtime::PeerState> peers = {peer("fusion", "CN=dsaa.fusion", t0 + 0.2),
                                           peer("radar", "CN=dsaa.radar", t0 + 0.1, t0 + 0.6)};
  auto d = runtime::join_decision(peers, t0 + 2, t0);
  EXPECT_EQ(d.kind, JoinDecision::Wait);
  EXPECT_EQ(d.authenticated, 1);
  peers[0].authenticated_s = t0 + 2.5;
  d = runtime::join_decision(peers, t0 + 3, t0);
  EXPECT_EQ(d.kind, JoinDecision::Done);
  EXPECT_EQ(d.authenticated, 2);
  // Still unauthenticated kJoinStuckS after its discovery and after the last handshake that
  // completed (radar's, at t0 + 0.6): make the participant anew, naming it.
  peers[0].authenticated_s = -1;
  d = runtime::join_decision(peers, t0 + 0.6 + Participant::kJoinStuckS - 0.01, t0);
  EXPECT_EQ(d.kind, JoinDecision::Wait);
  d = runtime::join_decision(peers, t0 + 0.6 + Participant::kJoinStuckS, t0);
  ASSERT_EQ(d.kind, JoinDecision::Rejoin);
  ASSERT_EQ(d.stuck.size(), 1u);
  EXPECT_EQ(d.stuck[0].name, "fusion");
  // ... unless handshakes are still completing: a participant short of CPU is left to finish.
  peers.push_back(peer("camera", "CN=dsaa.camera", t0 + 0.3, t0 + 0.6 + Participant::kJoinStuckS - 1));
  d = runtime::join_decision(peers, t0 + 0.6 + Participant::kJoinStuckS, t0);
  EXPECT_EQ(d.kind, JoinDecision::Wait);
  d = runtime::join_decision(peers, t0 + 0.6 + 2 * Participant::kJoinStuckS - 1, t0);
  ASSERT_EQ(d.kind, JoinDecision::Rejoin);
  // A participant without DDS Security (no identity token, e.g. Cyclone) or one the plugin
  // refused (another CA) never authenticates, by design: not waited for, never a rejoin.
  peers = {peer("cyclone", "", t0), peer("intruder", "CN=dsaa.harness", t0, -1, true),
           peer("radar", "CN=dsaa.radar", t0, t0 + 0.5)};
  d = runtime::join_decision(peers, t0 + 30, t0);
  EXPECT_EQ(d.kind, JoinDecision::Done);
  EXPECT_EQ(d.authenticated, 1);
}

// Two secured participants in one process, and an unsecured one: the second secured one's join
// check sees the first authenticated, does not wait for the unsecured one, and reports it.
TEST(RuntimeSecurity, JoinCheckSeesItsPeersAuthenticated) {
  const int domain = test_domain() + 5;
  const std::string qos = std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml";
  runtime::DdsSecurity sec = runtime::security_from_env("harness");
  sec.enabled = true;
  runtime::Participant plain("rt_plain", domain, qos);
  EXPECT_EQ(plain.join_report().join_s, 0);  // unsecured: no check
  runtime::Participant a("rt_a", domain, qos, "", {}, sec);
  EXPECT_TRUE(a.join_report().complete);
  EXPECT_GE(a.join_report().join_s, runtime::Participant::kJoinMinS);
  const auto t = std::chrono::steady_clock::now();
  runtime::Participant b("rt_b", domain, qos, "", {}, sec);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  const auto& j = b.join_report();
  EXPECT_TRUE(j.complete);
  EXPECT_EQ(j.peers, 1) << "rt_a authenticated";
  EXPECT_EQ(j.rejoins, 0);
  EXPECT_LT(took, runtime::Participant::kJoinStuckS) << "waited for the unsecured participant?";
  bool saw_a = false, saw_plain = false;
  for (const auto& p : b.peers()) {
    if (p.name == "rt_a") {
      saw_a = true;
      EXPECT_TRUE(p.authenticated());
      EXPECT_NE(p.subject.find("CN=dsaa.harness"), std::string::npos) << p.subject;
    }
    if (p.name == "rt_plain") {
      saw_plain = true;
      EXPECT_TRUE(p.subject.empty());
      EXPECT_FALSE(p.authenticated());
    }
  }
  EXPECT_TRUE(saw_a);
  EXPECT_TRUE(saw_plain);
  EXPECT_TRUE(b.unauthenticated_peers(0).empty());
  // The first sees the second authenticated as well, within a bound.
  bool a_saw_b = false;
  for (int i = 0; i < 100 && !a_saw_b; ++i) {
    for (const auto& p : a.peers()) a_saw_b |= p.name == "rt_b" && p.authenticated();
    if (!a_saw_b) std::this_thread::sleep_for(50ms);
  }
  EXPECT_TRUE(a_saw_b);
}

// The teardown net (Service::outputs_complete, docs/reliability.md "Fast DDS teardown"): an
// abort once the outputs are complete ends the process with status 0 and a notice; an abort
// before stays an abort. Each case runs run_service in a re-executed child (threadsafe death
// test), as a service's main does.
namespace {
int run_and_abort(const std::string& path, bool complete_first) {
  const char* argv[] = {"svc", "--config", path.c_str()};
  return runtime::run_service(3, const_cast<char**>(argv), "rt_abort", [complete_first](runtime::Service& s) {
    s.set_state(runtime::State::Running);
    if (complete_first) s.outputs_complete();
    std::abort();
  });
}
}  // namespace

TEST(RuntimeTeardownNet, AbortAfterOutputsCompleteExitsZeroWithANotice) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const std::string path = write_config("rt_abort", test_domain() + 7);
  EXPECT_EXIT(run_and_abort(path, true), ::testing::ExitedWithCode(0),
              "rt_abort: notice: Fast DDS aborted in its participant teardown after the service had closed its outputs");
}

TEST(RuntimeTeardownNet, AbortBeforeOutputsCompleteStaysAnAbort) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const std::string path = write_config("rt_abort2", test_domain() + 8);
  EXPECT_EXIT(run_and_abort(path, false), ::testing::KilledBySignal(SIGABRT), "");
}
