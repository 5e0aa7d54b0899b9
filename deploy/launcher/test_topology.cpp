#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "dsaa/config/config.hpp"
#include "topology.hpp"

using namespace dsaa;

namespace {
std::string write(const std::string& name, const std::string& text) {
  const std::string p = ::testing::TempDir() + "/" + name;
  std::ofstream(p) << text;
  return p;
}
}  // namespace

TEST(Topology, LoadsAndResolvesPaths) {
  write("svc.yaml", "service: {name: a}\n");
  const auto p = write("topo.yaml", "topology:\n  name: t\n  services:\n    - {name: a, binary: /bin/true, config: svc.yaml, ends_run: true}\n    - {name: b, binary: /bin/sleep, config: svc.yaml, args: ['1'], start_after_s: 0.5, nice: 10, realtime_priority: 20, max_restarts: 3, stop_first: true}\n");
  const auto t = launch::load_topology(p, "/usr/bin", "/tmp/out");
  ASSERT_EQ(t.services.size(), 2u);
  EXPECT_EQ(t.services[0].config, std::filesystem::path(::testing::TempDir() + "/svc.yaml").lexically_normal().string());
  EXPECT_TRUE(t.services[0].ends_run);
  EXPECT_EQ(t.services[1].args, std::vector<std::string>{"1"});
  EXPECT_DOUBLE_EQ(t.services[1].start_after_s, 0.5);
  EXPECT_EQ(t.services[0].nice, 0);
  EXPECT_EQ(t.services[1].nice, 10);
  EXPECT_EQ(t.services[0].realtime_priority, 0);
  EXPECT_EQ(t.services[1].realtime_priority, 20);
  EXPECT_EQ(t.services[0].max_restarts, 0);
  EXPECT_EQ(t.services[1].max_restarts, 3);
  EXPECT_FALSE(t.services[0].stop_first);
  EXPECT_TRUE(t.services[1].stop_first);
  EXPECT_EQ(t.log_dir, "/tmp/out/logs");
}

TEST(Topology, ErrorsNameTheKey) {
  write("svc.yaml", "service: {name: a}\n");
  const auto p = write("topo2.yaml", "topology:\n  name: t\n  services:\n    - {name: a, binary: not_built, config: svc.yaml}\n");
  try {
    launch::load_topology(p, "/nonexistent/bin", "/tmp/out");
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'topology.services[0].binary': '/nonexistent/bin/not_built' is not an executable"), std::string::npos) << e.what();
  }
  const auto q = write("topo3.yaml", "topology:\n  name: t\n  services:\n    - {name: a, binary: /bin/true, config: svc.yaml}\n    - {name: a, binary: /bin/true, config: svc.yaml}\n");
  EXPECT_THROW(launch::load_topology(q, "/usr/bin", "/tmp/out"), config::ConfigError);
  for (const char* bad : {"25", "2.5"}) {
    const auto n = write("topo4.yaml", std::string("topology:\n  name: t\n  services:\n    - {name: a, binary: /bin/true, config: svc.yaml, nice: ") + bad + "}\n");
    try {
      launch::load_topology(n, "/usr/bin", "/tmp/out");
      FAIL() << "nice " << bad;
    } catch (const config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("nice"), std::string::npos) << e.what();
    }
  }
}

TEST(Topology, NavigationPathFollowsAfCan) {
  write("svc.yaml", "service: {name: a}\n");
  const auto p = write("topo5.yaml",
                       "topology:\n  name: t\n  services:\n"
                       "    - {name: scenario, binary: /bin/true, config: svc.yaml}\n"
                       "    - {name: navigation, binary: /bin/true, config: svc.yaml, nav_path: dds}\n"
                       "    - {name: fcc_sim, binary: /bin/true, config: svc.yaml, nav_path: can}\n"
                       "    - {name: can_bridge, binary: /bin/true, config: svc.yaml, nav_path: can}\n");
  const auto without = launch::load_topology(p, "/usr/bin", "/tmp/out", false, "socket(PF_CAN): Address family not supported by protocol");
  ASSERT_EQ(without.services.size(), 2u);
  EXPECT_EQ(without.services[1].name, "navigation");
  EXPECT_EQ(without.not_started, (std::vector<std::string>{"fcc_sim", "can_bridge"}));
  EXPECT_EQ(without.nav_path,
            "navigation path: DDS (navigation); this host has no AF_CAN (socket(PF_CAN): Address family not supported by protocol); "
            "not started: fcc_sim, can_bridge");
  const auto with = launch::load_topology(p, "/usr/bin", "/tmp/out", true);
  ASSERT_EQ(with.services.size(), 3u);
  EXPECT_EQ(with.nav_path, "navigation path: CAN (fcc_sim, can_bridge); this host has AF_CAN; not started: navigation");
  const auto bad = write("topo6.yaml", "topology:\n  name: t\n  services:\n    - {name: a, binary: /bin/true, config: svc.yaml, nav_path: serial}\n");
  EXPECT_THROW(launch::load_topology(bad, "/usr/bin", "/tmp/out"), config::ConfigError);
  // A topology that names no path has no line.
  const auto plain = write("topo7.yaml", "topology:\n  name: t\n  services:\n    - {name: a, binary: /bin/true, config: svc.yaml}\n");
  EXPECT_EQ(launch::load_topology(plain, "/usr/bin", "/tmp/out").nav_path, "");
}

// dds_security: on, off, or not given (-1: each service's own setting); anything else refused.
TEST(Topology, DdsSecuritySwitch) {
  write("svc.yaml", "service: {name: a}\n");
  const std::string head = "topology:\n  name: t\n";
  const std::string svc = "  services:\n    - {name: a, binary: /bin/true, config: svc.yaml}\n";
  EXPECT_EQ(launch::load_topology(write("sec0.yaml", head + svc), "/usr/bin", "/tmp/out").dds_security, -1);
  EXPECT_EQ(launch::load_topology(write("sec1.yaml", head + "  dds_security: true\n" + svc), "/usr/bin", "/tmp/out").dds_security, 1);
  EXPECT_EQ(launch::load_topology(write("sec2.yaml", head + "  dds_security: false\n" + svc), "/usr/bin", "/tmp/out").dds_security, 0);
  EXPECT_THROW(launch::load_topology(write("sec3.yaml", head + "  dds_security: maybe\n" + svc), "/usr/bin", "/tmp/out"),
               config::ConfigError);
  // The main topology says it runs unsecured (docs/security.md, why), rather than leaving it to each service.
  const auto main = config::Config::load_file(std::string(DSAA_DEPLOY_DIR) + "/topologies/main.yaml");
  ASSERT_TRUE(main.child("topology").has("dds_security"));
  EXPECT_FALSE(main.child("topology").get<bool>("dds_security"));
}
