// The same topology across two hosts: network namespaces stand in for the simulation box and
// the RTT box, joined by a veth pair, with the UDP-only participant profile so every sample
// really crosses the link; each box names its link in dds.interfaces, as the profile requires.
// scenario + navigation run in "sim"; radar_sim + radar and a probe in "rtt". The probe must
// receive navigation state (crossing the link) and radar plots made from truth (truth crosses
// the link to radar_sim, plots come back over DDS locally).
// The same again on a link without multicast (multicast off on both veths, no multicast route),
// discovering through the Fast DDS discovery server of deploy/qos/dsaa_discovery_server.xml on
// the RTT box, every participant its client by DSAA_DISCOVERY_SERVERS (docs/deployment.md).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <memory>
#include <mutex>
#include <thread>

#include "dsaa/runtime/participant.hpp"
#include "dsaa/testing/harness.hpp"
#include "dsaa/testing/netns.hpp"
#include "dsaa_msgs/Navigation.h"
#include "dsaa_msgs/NavigationPubSubTypes.h"
#include "dsaa_msgs/Radar.h"
#include "dsaa_msgs/RadarPubSubTypes.h"

using namespace dsaa;
using namespace std::chrono_literals;

namespace {

std::string g_self;

// Probe mode: count nav states and radar plots for up to 40 s; exit 0 once both arrived.
int probe(int domain, const std::string& interface) {
  runtime::Participant p("probe", domain, std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml", "dsaa_participant_udp", {interface},
                         runtime::security_from_env("harness"));
  std::atomic<int> nav{0}, plots{0};
  auto a = p.reader<msg::NavStatePubSubType>("dsaa/nav/state", "sensor_fast", [&](const msg::NavState&, const runtime::SampleMeta&) { ++nav; });
  auto b = p.reader<msg::RadarScanPubSubType>("dsaa/radar/plots", "event_reliable", [&](const msg::RadarScan& s, const runtime::SampleMeta&) {
    plots += static_cast<int>(s.plots().size());
  });
  for (int i = 0; i < 400 && (nav < 100 || plots < 3); ++i) std::this_thread::sleep_for(100ms);
  std::printf("probe: nav %d plots %d\n", nav.load(), plots.load());
  return nav >= 100 && plots >= 3 ? 0 : 1;
}

class Netns : public ::testing::Test {
 protected:
  void SetUp() override {
    if (geteuid() != 0) GTEST_SKIP() << "needs root for ip netns";
    id_ = std::to_string(getpid() % 100000);
    try {
      sim_ = std::make_unique<itest::NetNamespace>("dsaa_sim_" + id_);
    } catch (const std::exception& e) {
      GTEST_SKIP() << "ip netns unavailable on this machine: " << e.what();
    }
    rtt_ = std::make_unique<itest::NetNamespace>("dsaa_rtt_" + id_);
    itest::link_namespaces({sim_.get(), sim_dev(), "10.213.7.1/24"}, {rtt_.get(), rtt_dev(), "10.213.7.2/24"});
  }
  std::string sim_dev() const { return "vs" + id_; }
  std::string rtt_dev() const { return "vr" + id_; }
  runtime::ChildProcess in_ns(const itest::NetNamespace& ns, const std::string& binary, const std::string& config, int domain,
                              const std::string& dir, const std::vector<std::string>& env = {}) {
    itest::pace_service_start();
    return runtime::ChildProcess::spawn(
        ns.exec({std::string(DSAA_BIN_DIR) + "/" + binary, "--config", config, "--domain", std::to_string(domain)}),
        dir + "/" + binary + ".log", env);
  }
  // scenario + navigation on the sim box, radar_sim + radar + the probe on the RTT box; the
  // probe must hear navigation state across the link and radar plots made from truth.
  void run_split(const std::string& dir, const std::vector<std::string>& env) {
    const int domain = itest::unique_domain(31);
    // Each box's services on its own end of the link.
    auto on = [&](const std::string& dev, std::map<std::string, std::string> m) {
      m["dds.participant_profile"] = "dsaa_participant_udp";
      m["dds.interfaces"] = "[" + dev + "]";
      return m;
    };
    const auto scen = itest::patched_config("scenario", dir, on(sim_dev(), {{"scenario.encounter", "chasing"}, {"scenario.exit_when_finished", "false"}}));
    const auto nav = itest::patched_config("navigation", dir, on(sim_dev(), {}));
    const auto rsim = itest::patched_config("radar_sim", dir, on(rtt_dev(), {}));
    const auto rad = itest::patched_config("radar", dir, on(rtt_dev(), {}));
    auto p1 = in_ns(*rtt_, "radar", rad, domain, dir, env);
    auto p2 = in_ns(*rtt_, "radar_sim", rsim, domain, dir, env);
    auto p3 = in_ns(*sim_, "navigation", nav, domain, dir, env);
    auto p4 = in_ns(*sim_, "scenario", scen, domain, dir, env);
    auto pr = runtime::ChildProcess::spawn(rtt_->exec({g_self, "--probe", std::to_string(domain), rtt_dev()}), dir + "/probe.log", env);
    const auto rc = pr.wait_for(60s);
    ASSERT_TRUE(rc.has_value()) << "probe did not finish";
    EXPECT_EQ(*rc, 0) << itest::tail(dir + "/probe.log") << "radar_sim:\n" << itest::tail(dir + "/radar_sim.log")
                      << "navigation:\n" << itest::tail(dir + "/navigation.log");
    std::printf("%s", itest::tail(dir + "/probe.log", 3).c_str());
  }
  std::string id_;
  std::unique_ptr<itest::NetNamespace> sim_, rtt_;
};

TEST_F(Netns, SimAndRttBoxesTalkOverTheLink) { run_split(itest::scratch_dir("netns"), {}); }

// A network without multicast: SPDP multicast cannot leave either box, so the participants
// find each other only through the discovery server the RTT box runs.
TEST_F(Netns, DiscoveryServerWithoutMulticast) {
  const std::string dir = itest::scratch_dir("netns_ds");
  for (const auto* end : {sim_.get(), rtt_.get()}) {
    const std::string dev = end == sim_.get() ? sim_dev() : rtt_dev();
    ASSERT_EQ(itest::sh("ip -n " + end->name() + " route del 224.0.0.0/4 dev " + dev), 0);
    ASSERT_EQ(itest::sh("ip -n " + end->name() + " link set " + dev + " multicast off"), 0);
    // The condition the test is about: no route for the SPDP multicast group.
    ASSERT_NE(itest::sh("ip -n " + end->name() + " route get 239.255.0.1"), 0) << end->name() << " still routes multicast";
  }
  // The shipped server configuration, with the RTT box's address for the template's 10.0.0.2.
  std::stringstream xml;
  xml << std::ifstream(std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_discovery_server.xml").rdbuf();
  std::string text = xml.str();
  for (auto at = text.find("10.0.0.2"); at != std::string::npos; at = text.find("10.0.0.2", at)) text.replace(at, 8, "10.213.7.2");
  ASSERT_NE(text.find("<address>10.213.7.2</address><port>11811</port>"), std::string::npos) << text;
  std::ofstream(dir + "/discovery_server.xml") << text;
  auto ds = runtime::ChildProcess::spawn(rtt_->exec({"/usr/bin/fast-discovery-server", "-x", dir + "/discovery_server.xml"}),
                                         dir + "/discovery_server.log");
  run_split(dir, {"DSAA_DISCOVERY_SERVERS=10.213.7.2:11811"});
  EXPECT_TRUE(ds.running()) << itest::tail(dir + "/discovery_server.log");
}

}  // namespace

int main(int argc, char** argv) {
  g_self = argv[0];
  if (argc == 4 && std::string(argv[1]) == "--probe") return probe(std::atoi(argv[2]), argv[3]);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
