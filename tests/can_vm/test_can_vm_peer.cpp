// Runs inside the VM of run_vm.sh (a kernel with CAN, vcan0 up, can-utils present): can-utils
// as the independent peer of the codec, can_bridge between CAN and DDS (DDS on the VM's
// loopback), bad frames, and fcc_sim <-> can_bridge for 30 s. Outside such a VM it skips.
#include <gtest/gtest.h>

#include <linux/can.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include "dbc_reference.hpp"
#include "dsaa/can/codec.hpp"
#include "dsaa/can/dbc.hpp"
#include "dsaa/can/socket.hpp"
#include "dsaa/runtime/participant.hpp"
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

const char* kIf = "vcan0";

std::string read_file(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string hex_frame(const can::Frame& f, unsigned dlc = 8) {
  char b[40];
  std::snprintf(b, sizeof b, "%03X#", f.id);
  std::string s = b;
  for (unsigned i = 0; i < dlc; ++i) {
    std::snprintf(b, sizeof b, "%02X", f.data[i]);
    s += b;
  }
  return s;
}

int sh(const std::string& cmd) { return std::system(cmd.c_str()); }

void cansend(const std::string& frame) { ASSERT_EQ(sh(std::string("cansend ") + kIf + " " + frame), 0) << frame; }

// The "summary:" line of a service log, with a number after `key` ("nav published 12").
std::optional<double> summary_value(const std::string& log, const std::string& key) {
  const std::string text = read_file(log);
  const auto at = text.rfind("summary:");
  if (at == std::string::npos) return std::nullopt;
  const std::string line = text.substr(at, text.find('\n', at) - at);
  std::smatch m;
  if (!std::regex_search(line, m, std::regex(key + R"re( ([0-9.]+|nan))re"))) return std::nullopt;
  return m[1] == "nan" ? std::nan("") : std::stod(m[1]);
}

can::Dbc dbc() { return can::parse_dbc(read_file(std::string(DSAA_SOURCE_DIR) + "/deploy/can/dsaa.dbc")); }

can::NavData sample_nav(int64_t t_us) {
  can::NavData n;
  n.sample_time_us = t_us;
  n.valid = true;
  n.lat_rad = 0.71611;
  n.lon_rad = 0.24330;
  n.alt_m = 1500.3;
  n.declination_rad = 0.0524;
  n.vel_ned_mps = {60.0, -2.5, 0.4};
  n.heading_rad = 0.5;
  n.pitch_rad = 0.02;
  n.roll_rad = -0.1;
  n.rates_radps = {0.01, 0.0, -0.02};
  n.accel_mps2 = {0.2, 0.0, -9.8};
  n.att_sigma_rad = {0.0035, 0.0017, 0.0017};
  n.pos_sigma_m = {1.5, 1.5, 3.0};
  n.vel_sigma_mps = {0.05, 0.05, 0.1};
  return n;
}

class CanVm : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    if (!can::af_can_available(&why) || sh("ip link show vcan0 >/dev/null 2>&1") != 0)
      GTEST_SKIP() << "needs AF_CAN and vcan0 (" << why << "): run by tests/can_vm/run_vm.sh inside its VM";
    dir_ = itest::scratch_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    domain_ = itest::unique_domain(static_cast<int>(dir_.size()));
  }
  // Started as the topologies start it: can_bridge SCHED_FIFO 30 (deploy/topologies/sim_nav.yaml).
  runtime::ChildProcess start(const std::string& service, std::map<std::string, std::string> set = {}) {
    set[service + ".interface"] = kIf;
    const auto cfg = itest::patched_config(service, dir_, set);
    auto p = runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/" + service, "--config", cfg, "--domain", std::to_string(domain_),
                                           "--name", service},
                                          dir_ + "/" + service + ".log", {}, 0, service == "can_bridge" ? 30 : 0);
    const std::string log = dir_ + "/" + service + ".log";
    EXPECT_TRUE(itest::wait_until([&] { return read_file(log).find("CAN link vcan0 up") != std::string::npos; }, 20s))
        << itest::tail(log);
    return p;
  }
  std::unique_ptr<runtime::Participant> participant() {
    return std::make_unique<runtime::Participant>("vm_probe", domain_, std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml");
  }
  std::string log(const std::string& s) const { return dir_ + "/" + s + ".log"; }
  std::string dir_;
  int domain_ = 0;
};

}  // namespace

// cansend is the writer: frames packed here from the DBC file's definitions, decoded by the
// codec after the kernel, field by field.
TEST_F(CanVm, CansendFramesDecodeFieldByField) {
  can::CanLink rx({kIf, {}, false, 0.1});
  can::RxFrame r;
  ASSERT_NE(rx.receive(r, 10), can::CanLink::Rx::kDown) << rx.last_error();
  std::mt19937 rng(21);
  int checked = 0;
  for (const auto& m : dbc().messages) {
    for (int k = 0; k < 3; ++k) {
      can::Frame f;
      f.id = m.id;
      f.dlc = 8;
      std::vector<double> v;
      for (size_t i = 0; i + 2 < m.signals.size(); ++i) {
        v.push_back(std::uniform_real_distribution<double>(m.signals[i].min, m.signals[i].max)(rng));
        can::reference::pack(m.signals[i], v.back(), f.data);
      }
      can::reference::pack(m.signals[m.signals.size() - 2], k, f.data);
      f.data[7] = can::frame_crc(f.id, f.data);
      cansend(hex_frame(f));
      bool got = false;
      for (int i = 0; i < 40 && !got; ++i) got = rx.receive(r, 100) == can::CanLink::Rx::kFrame;
      ASSERT_TRUE(got) << m.name;
      ASSERT_EQ(r.frame.id, m.id);
      const auto d = can::decode(r.frame);
      ASSERT_EQ(d.reject, can::Reject::kNone) << d.detail;
      EXPECT_EQ(d.counter, k);
      for (size_t i = 0; i < v.size(); ++i) {
        EXPECT_NEAR(d.values[i], v[i], m.signals[i].scale / 2 + 1e-9 * std::abs(v[i])) << m.name << "." << m.signals[i].name;
        ++checked;
      }
    }
  }
  std::printf("DSAA-VM cansend -> codec: %d fields checked\n", checked);
}

// NAV frames in -> dsaa/nav/state out; DDS tracks/threats/command in -> frames read by candump.
TEST_F(CanVm, BridgeBetweenCanAndDdsWithCandumpAsReader) {
  auto bridge = start("can_bridge");
  auto p = participant();
  std::mutex m;
  std::vector<msg::NavState> navs;
  auto rd = p->reader<msg::NavStatePubSubType>("dsaa/nav/state", "sensor_fast", [&](const msg::NavState& s, const runtime::SampleMeta&) {
    std::lock_guard<std::mutex> l(m);
    navs.push_back(s);
  });
  auto w_cmd = p->writer<msg::ManeuverCommandPubSubType>("dsaa/avoid/command", "latched");
  auto w_thr = p->writer<msg::ThreatListPubSubType>("dsaa/avoid/threats", "state_reliable");
  auto w_trk = p->writer<msg::TrackListPubSubType>("dsaa/tracks", "state_reliable");
  msg::ManeuverCommand cmd;
  cmd.mode(msg::AVOID_AUTO);
  cmd.active(true);
  cmd.track_id(17);
  cmd.alert_level(2);
  cmd.demanded_speed_mps(58.5);
  cmd.demanded_flight_path_rad(0.087);
  cmd.demanded_track_rad(1.2);
  cmd.predicted_miss_m(420);
  msg::ThreatList tl;
  tl.max_alert_level(2);
  msg::Threat th;
  th.track_id(17);
  th.alert_level(2);
  th.time_to_violation_s(24.5);
  th.hmd_m(120);
  th.hsep_m(3400);
  th.vsep_m(-60);
  th.tcpa_s(40.2);
  tl.threats().push_back(th);
  msg::TrackList tr;
  msg::Track t;
  t.track_id(17);
  t.status(msg::TRACK_FIRM);
  t.sensors(msg::SENSOR_RADAR | msg::SENSOR_EO);
  t.range_m(3401.5);
  t.range_sigma_m(8);
  t.azimuth_rad(-0.25);
  t.elevation_rad(0.03);
  t.range_rate_mps(-95.2);
  tr.tracks().push_back(t);

  can::CanLink tx({kIf, {}, false, 0.1});
  const auto sent = sample_nav(1766372400000000);
  // Publish and send until the bridge's output shows both directions (DDS discovery is not instant).
  std::string dump = dir_ + "/candump.log";
  ASSERT_TRUE(itest::wait_until(
      [&] {
        w_cmd->publish(cmd);
        w_thr->publish(tl);
        w_trk->publish(tr);
        can::NavFrames f;
        static uint8_t c = 0;
        EXPECT_EQ(can::encode_nav(sent, c++ & 0x0F, f), "");
        std::string err;
        for (const auto& x : f) EXPECT_TRUE(tx.send(x, err)) << err;
        std::lock_guard<std::mutex> l(m);
        return !navs.empty();
      },
      20s))
      << itest::tail(log("can_bridge"));
  {
    std::lock_guard<std::mutex> l(m);
    const auto& n = navs.front();
    EXPECT_EQ(n.nav_source(), msg::NAV_SOURCE_CAN);
    EXPECT_TRUE(n.valid());
    EXPECT_EQ(n.header().sample_time_ns(), sent.sample_time_us * 1000);
    EXPECT_NEAR(n.lat_rad(), sent.lat_rad, 1e-9);
    EXPECT_NEAR(n.lon_rad(), sent.lon_rad, 1e-9);
    EXPECT_NEAR(n.alt_m(), sent.alt_m, 0.05);
    EXPECT_NEAR(n.velocity_ned_mps().x(), 60.0, 0.007);
    EXPECT_NEAR(n.heading_rad(), 0.5, 5e-5);
    EXPECT_NEAR(n.accel_body_mps2().z(), -9.8, 0.005);
    EXPECT_NEAR(n.position_sigma_ned_m().z(), 3.0, 0.25);
  }
  // candump reads what the bridge sends; decoded here. Wait until a whole cycle with the DDS
  // inputs in it went out (the bridge sends every 100 ms).
  struct Seen {
    std::optional<can::Decoded> cmd, info, threat, geom, track, angles, status;
  } seen;
  ASSERT_TRUE(itest::wait_until(
      [&] {
        w_cmd->publish(cmd);
        w_thr->publish(tl);
        w_trk->publish(tr);
        if (sh("timeout 3 candump -L -n 40 vcan0,000:700,200:700 > " + dump) != 0) return false;
        std::ifstream in(dump);
        std::regex line(R"re(^\(([0-9.]+)\) vcan0 ([0-9A-F]{3})#([0-9A-F]*)$)re");
        std::smatch mm;
        for (std::string s; std::getline(in, s);) {
          if (!std::regex_match(s, mm, line)) continue;
          can::Frame f;
          f.id = static_cast<uint32_t>(std::stoul(mm[2], nullptr, 16));
          const std::string hx = mm[3];
          f.dlc = static_cast<uint8_t>(hx.size() / 2);
          for (size_t i = 0; i < f.dlc && i < 8; ++i) f.data[i] = static_cast<uint8_t>(std::stoul(hx.substr(2 * i, 2), nullptr, 16));
          const auto d = can::decode(f);
          EXPECT_EQ(d.reject, can::Reject::kNone) << d.detail;
          if (d.reject != can::Reject::kNone) continue;
          switch (f.id) {
            case can::id::kManeuverCmd: seen.cmd = d; break;
            case can::id::kManeuverInfo: seen.info = d; break;
            case can::id::kThreat: seen.threat = d; break;
            case can::id::kThreatGeom: seen.geom = d; break;
            case can::id::kTrack: seen.track = d; break;
            case can::id::kTrackAngles: seen.angles = d; break;
            case can::id::kDaaStatus: seen.status = d; break;
          }
        }
        return seen.cmd && seen.info && seen.threat && seen.geom && seen.track && seen.angles && seen.status &&
               seen.cmd->values[1] == 1 && seen.status->values[0] == 1;
      },
      30s))
      << read_file(dump) << itest::tail(log("can_bridge"));
  const auto mc = can::decode_maneuver(*seen.cmd, *seen.info);
  EXPECT_EQ(mc.mode, 2u);
  EXPECT_TRUE(mc.active);
  EXPECT_EQ(mc.alert_level, 2u);
  EXPECT_EQ(mc.track_id, 17u);
  EXPECT_NEAR(mc.speed_mps, 58.5, 0.05);
  EXPECT_NEAR(mc.flight_path_rad, 0.087, 5e-5);
  EXPECT_NEAR(mc.track_rad, 1.2, 5e-5);
  EXPECT_NEAR(mc.predicted_miss_m, 420, 0.5);
  const auto tt = can::decode_threat(*seen.threat, *seen.geom);
  EXPECT_EQ(tt.track_id, 17u);
  EXPECT_EQ(tt.alert_level, 2u);
  EXPECT_NEAR(tt.time_to_violation_s, 24.5, 0.05);
  EXPECT_NEAR(tt.hsep_m, 3400, 0.5);
  EXPECT_NEAR(tt.vsep_m, -60, 0.25);
  const auto kk = can::decode_track(*seen.track, *seen.angles);
  EXPECT_EQ(kk.track_id, 17u);
  EXPECT_EQ(kk.status, 1u);
  EXPECT_EQ(kk.sensors, 3u);
  EXPECT_NEAR(kk.range_m, 3401.5, 0.25);
  EXPECT_NEAR(kk.azimuth_rad, -0.25, 5e-5);
  EXPECT_NEAR(kk.range_rate_mps, -95.2, 0.05);
  const auto st = can::decode_status(*seen.status);
  EXPECT_EQ(st.threat_count, 1u);
  EXPECT_EQ(st.max_alert, 2u);
  EXPECT_TRUE(st.cmd_active);
  EXPECT_EQ(bridge.stop(), 0);
}

// Each kind of bad frame is counted under its reason and dropped; the bridge keeps working.
TEST_F(CanVm, BadFramesAreCountedAndRejectedAndTheBridgeKeepsRunning) {
  auto bridge = start("can_bridge");
  auto p = participant();
  std::atomic<int64_t> last_sample{0};
  auto rd = p->reader<msg::NavStatePubSubType>("dsaa/nav/state", "sensor_fast",
                                               [&](const msg::NavState& s, const runtime::SampleMeta&) { last_sample = s.header().sample_time_ns(); });
  can::CanLink tx({kIf, {}, false, 0.1});
  std::string err;
  uint8_t c = 0;
  auto send_nav = [&](int64_t t_us) {
    can::NavFrames f;
    EXPECT_EQ(can::encode_nav(sample_nav(t_us), c++ & 0x0F, f), "");
    for (const auto& x : f) EXPECT_TRUE(tx.send(x, err)) << err;
  };
  // A working link first (also lets DDS discovery finish).
  ASSERT_TRUE(itest::wait_until(
      [&] {
        send_nav(1000);
        return last_sample == 1000 * 1000;
      },
      20s))
      << itest::tail(log("can_bridge"));
  can::Frame vel;
  ASSERT_EQ(can::encode(*can::find_frame(can::id::kNavVel), {1, 2, 3}, c, vel), "");  // next counter on 0x103
  can::Frame bad_crc = vel;
  bad_crc.data[7] ^= 0x5A;
  cansend(hex_frame(vel, 2));      // wrong DLC
  cansend(hex_frame(bad_crc));     // bad CRC
  can::Frame unknown = vel;
  unknown.id = 0x10F;
  unknown.data[7] = can::frame_crc(unknown.id, unknown.data);
  cansend(hex_frame(unknown));     // identifier not in the catalogue (inside the kernel filter's range)
  // Repeated and stale counters, written back to back (within the counter check's resync time).
  ASSERT_TRUE(tx.send(vel, err)) << err;
  ASSERT_TRUE(tx.send(vel, err)) << err;  // repeated
  can::Frame old;
  ASSERT_EQ(can::encode(*can::find_frame(can::id::kNavVel), {1, 2, 3}, static_cast<uint8_t>((c + 15) & 0x0F), old), "");
  ASSERT_TRUE(tx.send(old, err)) << err;  // stale: behind the previous one
  cansend("20000040#0000000000000000");  // error frame: bus-off (CAN_ERR_FLAG | CAN_ERR_BUSOFF)
  ASSERT_TRUE(itest::wait_until([&] { return read_file(log("can_bridge")).find("reconnects 1") != std::string::npos; }, 20s))
      << itest::tail(log("can_bridge"));
  // Still running and still bridging.
  ++c;
  ASSERT_TRUE(itest::wait_until(
      [&] {
        send_nav(2000);
        return last_sample == 2000 * 1000;
      },
      20s))
      << itest::tail(log("can_bridge"));
  EXPECT_EQ(bridge.stop(), 0);
  const std::string text = read_file(log("can_bridge"));
  for (const char* reason : {"wrong_dlc: 1", "bad_crc: 1", "unknown_id: 1", "repeated_counter: 1", "stale_counter: 1", "bus_off: 1"})
    EXPECT_NE(text.find(reason), std::string::npos) << reason << "\n" << itest::tail(log("can_bridge"), 30);
  for (const char* logged : {"CAN frame rejected (wrong_dlc", "CAN frame rejected (bad_crc", "CAN frame rejected (unknown_id",
                             "CAN frame rejected (repeated_counter", "CAN frame rejected (stale_counter", "CAN frame rejected (bus_off"})
    EXPECT_NE(text.find(logged), std::string::npos) << logged;
  EXPECT_EQ(summary_value(log("can_bridge"), "rejected").value_or(-1), 6);
}

// The FCC simulator and the bridge for 30 s: navigation at 50 Hz one way, status, command,
// threats and tracks at 10 Hz the other; no frame lost or rejected on either side.
TEST_F(CanVm, FccSimulatorAndBridgeExchangeFor30sWithoutLoss) {
  auto bridge = start("can_bridge");
  auto p = participant();
  std::atomic<int> nav{0};
  core::MonotonicClock mono;
  std::atomic<int64_t> last_nav_ns{0};
  auto rd = p->reader<msg::NavStatePubSubType>("dsaa/nav/state", "sensor_fast", [&](const msg::NavState&, const runtime::SampleMeta&) {
    ++nav;
    last_nav_ns = mono.now_ns();
  });
  auto w_cmd = p->writer<msg::ManeuverCommandPubSubType>("dsaa/avoid/command", "latched");
  auto w_trk = p->writer<msg::TrackListPubSubType>("dsaa/tracks", "state_reliable");
  msg::ManeuverCommand cmd;
  cmd.mode(msg::AVOID_ADVISORY);
  cmd.demanded_speed_mps(60);
  cmd.demanded_track_rad(1.0);
  w_cmd->publish(cmd);
  msg::TrackList tr;
  for (uint32_t i = 1; i <= 3; ++i) {
    msg::Track t;
    t.track_id(i);
    t.status(msg::TRACK_FIRM);
    t.range_m(1000.0 * i);
    t.azimuth_rad(0.1 * i);
    tr.tracks().push_back(t);
  }
  auto fcc = start("fcc_sim", {{"fcc_sim.source", "circuit"}});
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < 30s) {  // the run's duration, not a wait for a condition
    w_trk->publish(tr);
    std::this_thread::sleep_for(100ms);
  }
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(fcc.stop(), 0);
  // The frames still queued reach the bridge: its output goes quiet.
  EXPECT_TRUE(itest::wait_until([&] { return mono.now_ns() - last_nav_ns > 500'000'000; }, 10s));
  EXPECT_EQ(bridge.stop(), 0);
  const auto sent = summary_value(log("fcc_sim"), "nav sent");
  const auto published = summary_value(log("can_bridge"), "nav published");
  ASSERT_TRUE(sent && published) << itest::tail(log("fcc_sim")) << itest::tail(log("can_bridge"));
  // The rates within 10 %: under emulation on a loaded host the guest's timers lag, and a
  // late tick is skipped, not made up (46.5 Hz seen with the host's both cores busy).
  EXPECT_GE(*sent, 0.9 * 50 * run_s) << "50 Hz";
  EXPECT_EQ(*published, *sent) << "every solution the FCC sent was published";
  EXPECT_EQ(summary_value(log("can_bridge"), "lost").value_or(-1), 0);
  EXPECT_EQ(summary_value(log("can_bridge"), "rejected").value_or(-1), 0);
  EXPECT_EQ(summary_value(log("can_bridge"), "incomplete").value_or(-1), 0);
  EXPECT_EQ(summary_value(log("fcc_sim"), "lost").value_or(-1), 0);
  EXPECT_EQ(summary_value(log("fcc_sim"), "rejected").value_or(-1), 0);
  const auto status = summary_value(log("fcc_sim"), "DAA_STATUS:");
  ASSERT_TRUE(status);
  EXPECT_GE(*status, 0.9 * 10 * run_s) << "10 Hz";
  const auto tracks = summary_value(log("fcc_sim"), "TRACK:");
  EXPECT_GE(tracks.value_or(0), 3 * 0.9 * 10 * run_s) << "3 tracks at 10 Hz";
  EXPECT_GE(nav.load(), 0.95 * *published) << "dsaa/nav/state samples received";
  // The bridge's own latency figures (kernel receive time to publish returned) for the record;
  // the benchmark of this latency is bench_can_bridge (run_vm.sh --bench), docs/can.md.
  for (const char* svc : {"fcc_sim", "can_bridge"}) {
    const std::string text = read_file(log(svc));
    const auto at = text.rfind("summary:");
    std::printf("DSAA-VM-SUMMARY %s %s\n", svc, text.substr(at, text.find('\n', at) - at).c_str());
  }
}

// On a host with AF_CAN the launcher takes the CAN path of sim_nav.yaml: fcc_sim turns the
// scenario's truth into NAV frames on can0, can_bridge publishes dsaa/nav/state from them, the
// navigation service is not started.
TEST_F(CanVm, LauncherTakesTheCanPathOfSimNav) {
  ASSERT_EQ(sh("ip link show can0 >/dev/null 2>&1"), 0) << "run_vm.sh creates can0";
  auto p = participant();
  std::atomic<int> can_navs{0}, other{0};
  auto rd = p->reader<msg::NavStatePubSubType>("dsaa/nav/state", "sensor_fast", [&](const msg::NavState& s, const runtime::SampleMeta&) {
    (s.nav_source() == msg::NAV_SOURCE_CAN ? can_navs : other)++;
  });
  auto launch = runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/dsaa-launch", "--topology",
                                              std::string(DSAA_DEPLOY_DIR) + "/topologies/sim_nav.yaml", "--out", dir_, "--domain",
                                              std::to_string(domain_)},
                                             dir_ + "/launch.log");
  // Until navigation flows over CAN (the services start one after another, slowly under emulation).
  EXPECT_TRUE(itest::wait_until([&] { return can_navs > 20; }, 120s)) << itest::tail(dir_ + "/launch.log");
  EXPECT_EQ(launch.stop(std::chrono::milliseconds(20000)), 0) << itest::tail(dir_ + "/launch.log");
  const std::string text = read_file(dir_ + "/launch.log");
  EXPECT_NE(text.find("navigation path: CAN (can_bridge, fcc_sim); this host has AF_CAN; not started: navigation"), std::string::npos)
      << itest::tail(dir_ + "/launch.log");
  EXPECT_GT(can_navs.load(), 20) << "dsaa/nav/state from the CAN path";
  EXPECT_EQ(other.load(), 0) << "no other navigation source";
  const std::string bridge_log = dir_ + "/logs/can_bridge.log";
  EXPECT_GT(summary_value(bridge_log, "nav published").value_or(0), 20) << itest::tail(bridge_log);
  EXPECT_EQ(summary_value(bridge_log, "rejected").value_or(-1), 0);
  std::printf("DSAA-VM launcher run: %d CAN navigation samples received\n", can_navs.load());
}
