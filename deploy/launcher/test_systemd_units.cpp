// systemd units from a topology (deploy/launcher/systemd_units.cpp): what the launcher applies on the
// bench is what the units ask systemd for.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "topology.hpp"
#include "systemd_units.hpp"

using namespace dsaa;
namespace fs = std::filesystem;

namespace {
struct Tree {
  fs::path deploy;
  std::string topo;
};
Tree make_tree(const std::string& services) {
  const fs::path d = fs::path(::testing::TempDir()) / "units_deploy";
  fs::create_directories(d / "config");
  fs::create_directories(d / "topologies");
  std::ofstream(d / "config/a.yaml") << "service: {name: a}\n";
  const std::string topo = (d / "topologies/box.yaml").string();
  std::ofstream(topo) << "topology:\n  name: box\n  services:\n" << services;
  return {d, topo};
}
bool has(const std::string& text, const std::string& line) { return text.find(line) != std::string::npos; }
}  // namespace

TEST(SystemdUnits, PrioritiesRestartsAffinityAndStopOrder) {
  const auto tr = make_tree(
      "    - {name: rec, binary: /bin/true, config: ../config/a.yaml, stop_first: true, realtime_priority: 10}\n"
      "    - {name: fus, binary: /bin/true, config: ../config/a.yaml, realtime_priority: 20, cpus: [2, 3], max_restarts: 5}\n"
      "    - {name: cam, binary: /bin/true, config: ../config/a.yaml, nice: 10, args: [--set, 'a.b=x y']}\n");
  const auto t = launch::load_topology(tr.topo, "/usr/bin", "/tmp/out");
  const auto u = launch::systemd_units(t, {"rtt", "/opt/dsaa", tr.deploy.string(), "dsaa"});
  ASSERT_EQ(u.size(), 4u);
  const auto& rec = u.at("dsaa-rtt-rec.service");
  const auto& fus = u.at("dsaa-rtt-fus.service");
  const auto& cam = u.at("dsaa-rtt-cam.service");
  const auto& target = u.at("dsaa-rtt.target");
  EXPECT_TRUE(has(fus, "ExecStart=/opt/dsaa/bin/true --config /opt/dsaa/deploy/config/a.yaml --name fus\n")) << fus;
  EXPECT_TRUE(has(fus, "CPUSchedulingPolicy=fifo\nCPUSchedulingPriority=20\n")) << fus;
  EXPECT_TRUE(has(fus, "CPUAffinity=2 3\n")) << fus;
  EXPECT_TRUE(has(fus, "Restart=on-failure\n") && has(fus, "StartLimitBurst=6\n")) << fus;
  EXPECT_TRUE(has(cam, "Restart=no\n") && has(cam, "Nice=10\n") && !has(cam, "CPUSchedulingPolicy")) << cam;
  EXPECT_TRUE(has(cam, " --name cam --set \"a.b=x y\"\n")) << cam;
  // Start order as listed; the stop_first recorder after all others, so it stops first.
  EXPECT_TRUE(has(cam, "After=network-online.target dsaa-rtt-fus.service\n")) << cam;
  EXPECT_TRUE(has(fus, "After=network-online.target\n")) << fus;  // the recorder before it is stop_first
  EXPECT_TRUE(has(rec, "After=network-online.target dsaa-rtt-fus.service dsaa-rtt-cam.service\n")) << rec;
  for (const auto* s : {&rec, &fus, &cam}) {
    EXPECT_TRUE(has(*s, "PartOf=dsaa-rtt.target\n") && has(*s, "WantedBy=dsaa-rtt.target\n")) << *s;
    EXPECT_TRUE(has(*s, "EnvironmentFile=-/etc/dsaa/rtt.env\n") && has(*s, "User=dsaa\n")) << *s;
  }
  EXPECT_TRUE(has(target, "Wants=network-online.target dsaa-rtt-rec.service dsaa-rtt-fus.service dsaa-rtt-cam.service\n")) << target;
  EXPECT_TRUE(has(target, "WantedBy=multi-user.target\n")) << target;
}

TEST(SystemdUnits, RefusesWhatCannotBeInstalled) {
  const auto tr = make_tree("    - {name: a, binary: /bin/true, config: /etc/hostname}\n");
  const auto t = launch::load_topology(tr.topo, "/usr/bin", "/tmp/out");
  try {
    launch::systemd_units(t, {"ip", "/opt/dsaa", tr.deploy.string(), "dsaa"});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(has(e.what(), "service 'a': config '/etc/hostname' is not under")) << e.what();
  }
  EXPECT_THROW(launch::systemd_units(t, {"ip", "opt/dsaa", tr.deploy.string(), "dsaa"}), std::invalid_argument);
  EXPECT_THROW(launch::systemd_units(t, {"", "/opt/dsaa", tr.deploy.string(), "dsaa"}), std::invalid_argument);
  // A topology that picks its navigation path by the generating host's AF_CAN is refused.
  const auto nav = make_tree("    - {name: nav, binary: /bin/true, config: ../config/a.yaml, nav_path: dds}\n"
                             "    - {name: can, binary: /bin/true, config: ../config/a.yaml, nav_path: can}\n");
  const auto tn = launch::load_topology(nav.topo, "/usr/bin", "/tmp/out");
  try {
    launch::systemd_units(tn, {"rtt", "/opt/dsaa", nav.deploy.string(), "dsaa"});
    FAIL() << "nav_path topology accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(has(e.what(), "nav_path")) << e.what();
  }
}

TEST(Topology, CpusAreCpuNumbers) {
  for (const char* bad : {"[-1]", "[1.5]", "[x]", "3"}) {
    const auto tr = make_tree(std::string("    - {name: a, binary: /bin/true, config: ../config/a.yaml, cpus: ") + bad + "}\n");
    try {
      launch::load_topology(tr.topo, "/usr/bin", "/tmp/out");
      FAIL() << bad;
    } catch (const std::exception& e) {
      EXPECT_TRUE(has(e.what(), "cpus")) << e.what();
    }
  }
}
