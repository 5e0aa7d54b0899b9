// The same topology across two hosts: network namespaces stand in for the simulation box and
// the RTT box, joined by a veth pair, with the UDP-only participant profile so every sample
// really crosses the link. scenario + navigation run in "sim"; radar_sim + radar and a probe
// in "rtt". The probe must receive navigation state (crossing the link) and radar plots made
// from truth (truth crosses the link to radar_sim, plots come back over DDS locally).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <mutex>
#include <thread>

#include "dsaa/runtime/participant.hpp"
#include "dsaa/testing/harness.hpp"
#include "dsaa_msgs/Navigation.h"
#include "dsaa_msgs/NavigationPubSubTypes.h"
#include "dsaa_msgs/Radar.h"
#include "dsaa_msgs/RadarPubSubTypes.h"

using namespace dsaa;
using namespace std::chrono_literals;

namespace {

std::string g_self;

int sh(const std::string& cmd) { return std::system((cmd + " >/dev/null 2>&1").c_str()); }

// Probe mode: count nav states and radar plots for up to 40 s; exit 0 once both arrived.
int probe(int domain) {
  runtime::Participant p("probe", domain, std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml", "dsaa_participant_udp");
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
    sim_ = "dsaa_sim_" + id_;
    rtt_ = "dsaa_rtt_" + id_;
    if (sh("ip netns add " + sim_) != 0) GTEST_SKIP() << "ip netns unavailable on this machine";
    ASSERT_EQ(sh("ip netns add " + rtt_), 0);
    const std::string va = "vs" + id_, vb = "vr" + id_;
    ASSERT_EQ(sh("ip link add " + va + " type veth peer name " + vb), 0);
    ASSERT_EQ(sh("ip link set " + va + " netns " + sim_), 0);
    ASSERT_EQ(sh("ip link set " + vb + " netns " + rtt_), 0);
    for (const auto& [ns, dev, addr] : {std::tuple{sim_, va, "10.213.7.1/24"}, std::tuple{rtt_, vb, "10.213.7.2/24"}}) {
      ASSERT_EQ(sh("ip -n " + ns + " addr add " + addr + " dev " + dev), 0);
      ASSERT_EQ(sh("ip -n " + ns + " link set " + dev + " up multicast on"), 0);
      ASSERT_EQ(sh("ip -n " + ns + " link set lo up"), 0);
      ASSERT_EQ(sh("ip -n " + ns + " route add 224.0.0.0/4 dev " + dev), 0);
    }
  }
  void TearDown() override {
    if (sim_.empty()) return;
    sh("ip netns del " + sim_);
    sh("ip netns del " + rtt_);
  }
  runtime::ChildProcess in_ns(const std::string& ns, const std::string& binary, const std::string& config, int domain,
                              const std::string& dir) {
    return runtime::ChildProcess::spawn({"/usr/bin/env", "ip", "netns", "exec", ns, std::string(DSAA_BIN_DIR) + "/" + binary,
                                         "--config", config, "--domain", std::to_string(domain)},
                                        dir + "/" + binary + ".log");
  }
  std::string id_, sim_, rtt_;
};

TEST_F(Netns, SimAndRttBoxesTalkOverTheLink) {
  const std::string dir = itest::scratch_dir("netns");
  const int domain = itest::unique_domain(31);
  const std::map<std::string, std::string> udp = {{"dds.participant_profile", "dsaa_participant_udp"}};
  auto with = [&](std::map<std::string, std::string> m) {
    m.insert(udp.begin(), udp.end());
    return m;
  };
  const auto scen = itest::patched_config("scenario", dir, with({{"scenario.encounter", "chasing"}, {"scenario.exit_when_finished", "false"}}));
  const auto nav = itest::patched_config("navigation", dir, udp);
  const auto rsim = itest::patched_config("radar_sim", dir, udp);
  const auto rad = itest::patched_config("radar", dir, udp);
  auto p1 = in_ns(rtt_, "radar", rad, domain, dir);
  auto p2 = in_ns(rtt_, "radar_sim", rsim, domain, dir);
  auto p3 = in_ns(sim_, "navigation", nav, domain, dir);
  auto p4 = in_ns(sim_, "scenario", scen, domain, dir);
  auto pr = runtime::ChildProcess::spawn({"/usr/bin/env", "ip", "netns", "exec", rtt_, g_self, "--probe", std::to_string(domain)},
                                         dir + "/probe.log");
  const auto rc = pr.wait_for(60s);
  ASSERT_TRUE(rc.has_value()) << "probe did not finish";
  EXPECT_EQ(*rc, 0) << itest::tail(dir + "/probe.log") << "radar_sim:\n" << itest::tail(dir + "/radar_sim.log");
  std::printf("%s", itest::tail(dir + "/probe.log", 3).c_str());
}

}  // namespace

int main(int argc, char** argv) {
  g_self = argv[0];
  if (argc == 3 && std::string(argv[1]) == "--probe") return probe(std::atoi(argv[2]));
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
