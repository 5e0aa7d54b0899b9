// Fault tests of the radar link, with real processes from build/bin on loopback:
//  1. radar_sim killed mid-run -> radar reports link down in health, reconnects when
//     radar_sim returns, plots resume.
//  2. a raw TCP server (this test) sends garbage, truncated, oversized, NaN and corrupted
//     frames between valid ones -> error counters rise in health, radar lives, the valid
//     frames after the bad ones are still published.
//  3. the chain truth -> radar_sim -> TCP -> radar -> DDS: plot errors against truth have
//     mean near zero and sigma within 20 % of the configured figures.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "dsaa/core/stats.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/radar/protocol.hpp"
#include "dsaa/radar/radar_model.hpp"
#include "dsaa/radar/tcp.hpp"
#include "dsaa/runtime/msg_convert.hpp"
#include "dsaa/runtime/participant.hpp"
#include "dsaa/runtime/process.hpp"
#include "dsaa_msgs/Health.h"
#include "dsaa_msgs/HealthPubSubTypes.h"
#include "dsaa_msgs/Radar.h"
#include "dsaa_msgs/RadarPubSubTypes.h"
#include "dsaa_msgs/Sim.h"
#include "dsaa_msgs/SimPubSubTypes.h"

using namespace dsaa;
using namespace std::chrono_literals;

namespace {

int test_domain() { return 101 + static_cast<int>(getpid() % 120); }
std::string qos_file() { return std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml"; }

uint16_t free_port() {
  radar::TcpServer probe("127.0.0.1", 0);
  return probe.port();
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + std::to_string(getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

std::string radar_config(uint16_t port, double link_timeout_s = 2.0) {
  return write_file("radar_test_radar.yaml",
                    "service: {name: radar}\ndds: {qos_file: " + qos_file() +
                        "}\nhealth: {period_s: 0.2}\nradar:\n  host: 127.0.0.1\n  port: " + std::to_string(port) +
                        "\n  connect_timeout_s: 0.5\n  link_timeout_s: " + std::to_string(link_timeout_s) +
                        "\n  silence_timeout_s: 0.8\n  reconnect_initial_s: 0.1\n"
                        "  reconnect_max_s: 0.8\n  reconnect_factor: 2.0\n");
}

std::string radar_sim_config(uint16_t port) {
  return write_file("radar_test_radar_sim.yaml",
                    "service: {name: radar_sim}\ndds: {qos_file: " + qos_file() +
                        "}\nhealth: {period_s: 0.2}\nradar_sim:\n  listen_port: " + std::to_string(port) +
                        "\n  status_period_s: 0.2\n  seed: 3\n  model: {clutter_plots_per_scan: 0, scan_period_s: 0.5,"
                        " azimuth_sigma_deg: 1.7, elevation_sigma_deg: 1.7, range_cell_m: 20, range_noise_sigma_m: 5,"
                        " range_rate_sigma_mps: 1.0}\n");
}

runtime::ChildProcess spawn(const std::string& exe, const std::string& config) {
  return runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/" + exe, "--config", config, "--domain",
                                       std::to_string(test_domain())},
                                      ::testing::TempDir() + "/" + std::to_string(getpid()) + "_radar_test_" + exe + ".log");
}

/// Waits (bounded) until pred() holds.
bool wait_until(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  const int steps = static_cast<int>(timeout / 50ms);
  for (int i = 0; i < steps; ++i) {
    if (pred()) return true;
    std::this_thread::sleep_for(50ms);
  }
  return pred();
}

/// The test's own DDS participant: the latest health per service and every radar scan.
class Observer {
 public:
  Observer() : dds_("radar_test", test_domain(), qos_file(), "", {}, runtime::security_from_env("harness")) {
    health_r_ = dds_.reader<msg::HealthPubSubType>("dsaa/health", "health", [this](const msg::Health& h, const runtime::SampleMeta&) {
      std::lock_guard<std::mutex> l(m_);
      health_[h.service().to_string()] = h;
    });
    scans_r_ = dds_.reader<msg::RadarScanPubSubType>("dsaa/radar/plots", "event_reliable",
                                                     [this](const msg::RadarScan& s, const runtime::SampleMeta&) {
                                                       std::lock_guard<std::mutex> l(m_);
                                                       scans_.push_back(s);
                                                     });
  }
  std::optional<msg::Health> health(const std::string& service) {
    std::lock_guard<std::mutex> l(m_);
    auto it = health_.find(service);
    if (it == health_.end()) return std::nullopt;
    return it->second;
  }
  /// A counter of the latest health of `service`, or -1 when not seen.
  long long counter(const std::string& service, const std::string& name) {
    auto h = health(service);
    if (!h) return -1;
    for (const auto& c : h->counters()) {
      if (c.name().to_string() == name) return static_cast<long long>(c.value());
    }
    return -1;
  }
  std::vector<msg::RadarScan> scans() {
    std::lock_guard<std::mutex> l(m_);
    return scans_;
  }
  std::size_t scans_with_plots() {
    std::lock_guard<std::mutex> l(m_);
    std::size_t n = 0;
    for (const auto& s : scans_) n += s.plots().empty() ? 0 : 1;
    return n;
  }
  runtime::Participant& dds() { return dds_; }

 private:
  runtime::Participant dds_;
  std::mutex m_;
  std::map<std::string, msg::Health> health_;
  std::vector<msg::RadarScan> scans_;
  std::shared_ptr<runtime::Reader<msg::Health>> health_r_;
  std::shared_ptr<runtime::Reader<msg::RadarScan>> scans_r_;
};

/// Truth of the static scene: own-ship level, heading north, 1000 m up; one VLA 1.5 km
/// ahead, slightly right.
msg::SimTruth static_scene(int64_t t_ns) {
  msg::SimTruth t;
  t.header().sample_time_ns(t_ns);
  t.sim_time_s(static_cast<double>(t_ns) * 1e-9);
  msg::AircraftState own;
  own.alt_m(1000);
  msg::AircraftState in;
  in.id(1);
  in.aircraft_type(msg::AIRCRAFT_VLA);
  in.position_ned_m(runtime::to_msg(1500, 100, 0));
  in.alt_m(1000);
  t.ownship(own);
  t.intruders({in});
  return t;
}

/// Publishes make(t) every 20 ms of wall time, advancing truth time by step_ns each time.
class TruthFeeder {
 public:
  TruthFeeder(runtime::Participant& dds, std::function<msg::SimTruth(int64_t)> make = static_scene,
              int64_t step_ns = 20'000'000)
      : make_(std::move(make)) {
    w_ = dds.writer<msg::SimTruthPubSubType>("dsaa/sim/truth", "truth");
    thread_ = std::thread([this, step_ns] {
      int64_t t_ns = 1'000'000'000;
      for (int i = 0; i < 100000 && !stop_; ++i) {  // bounded: ~33 min at 50 Hz
        msg::SimTruth t = make_(t_ns);
        w_->publish(t);
        t_ns += step_ns;
        std::this_thread::sleep_for(20ms);
      }
    });
  }
  ~TruthFeeder() {
    stop_ = true;
    thread_.join();
  }

 private:
  std::function<msg::SimTruth(int64_t)> make_;
  std::shared_ptr<runtime::Writer<msg::SimTruth>> w_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

radar::PlotBatch batch(uint32_t scan_id) {
  radar::PlotBatch b;
  b.scan_id = scan_id;
  b.scan_start_ns = 1'000'000'000LL * scan_id;
  b.scan_end_ns = b.scan_start_ns + 1'000'000'000LL;
  radar::Plot p;
  p.plot_id = scan_id;
  p.sample_time_ns = b.scan_start_ns + 500'000'000LL;
  p.range_m = 1510;
  p.azimuth_rad = 0.07;
  p.elevation_rad = 0.0;
  p.range_rate_mps = -3;
  p.snr_db = 25;
  p.range_sigma_m = 7.6;
  p.azimuth_sigma_rad = p.elevation_sigma_rad = 0.03;
  p.range_rate_sigma_mps = 1;
  b.plots = {p, p};
  b.plots[1].plot_id += 1000;
  b.plots[1].range_m = 3000;
  return b;
}

radar::Status status(int64_t t_ns) {
  radar::Status s;
  s.radar_time_ns = t_ns;
  s.state = radar::RadarState::Scanning;
  s.transmitting = true;
  s.scan_period_s = 1.0;
  return s;
}

void put_u32(std::vector<uint8_t>& f, std::size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) f[at + i] = static_cast<uint8_t>(v >> (8 * i));
}
void fix_payload_crc(std::vector<uint8_t>& f) {
  const std::size_t len = f.size() - radar::kHeaderSize - radar::kTrailerSize;
  put_u32(f, radar::kHeaderSize + len, radar::crc32(f.data() + radar::kHeaderSize, len));
}

bool has_scan(Observer& obs, uint32_t id) {
  for (const auto& s : obs.scans()) {
    if (s.scan_id() == id) return true;
  }
  return false;
}

}  // namespace

TEST(RadarFaults, RadarSimKilledThenReturns) {
  const uint16_t port = free_port();
  Observer obs;
  TruthFeeder truth(obs.dds());
  const std::string sim_cfg = radar_sim_config(port);
  auto sim = spawn("radar_sim", sim_cfg);
  auto radar = spawn("radar", radar_config(port));

  ASSERT_TRUE(wait_until([&] { return obs.scans_with_plots() >= 2 && obs.counter("radar", "link_up") == 1; }, 30s))
      << "no plots from the radar chain; see " << ::testing::TempDir() << "/" << getpid() << "_radar_test_*.log";
  EXPECT_EQ(obs.counter("radar", "link.reconnects"), 0);

  sim.signal(SIGKILL);
  sim.wait_for(5s);
  ASSERT_FALSE(sim.running());
  ASSERT_TRUE(wait_until([&] {
    auto h = obs.health("radar");
    return h && obs.counter("radar", "link_up") == 0 && h->state() == msg::SERVICE_DEGRADED;
  }, 15s)) << "radar did not report the link down";
  EXPECT_NE(obs.health("radar")->message().to_string().find("link down"), std::string::npos);
  EXPECT_TRUE(radar.running());
  const std::size_t before = obs.scans_with_plots();

  sim = spawn("radar_sim", sim_cfg);
  ASSERT_TRUE(wait_until([&] {
    return obs.counter("radar", "link_up") == 1 && obs.counter("radar", "link.reconnects") >= 1 &&
           obs.scans_with_plots() >= before + 2;
  }, 30s)) << "radar did not reconnect or plots did not resume";
  EXPECT_EQ(obs.health("radar")->state(), msg::SERVICE_RUNNING);
  EXPECT_TRUE(radar.running());
  EXPECT_EQ(radar.stop(), 0);
}

TEST(RadarFaults, StalledRadarIsSaidSilentAtOnceAndTheLinkIsKept) {
  // A radar that stops sending but keeps its connection (radar_sim stopped with SIGSTOP): the
  // service says so after silence_timeout_s (0.8 s; the status heartbeat here comes every
  // 0.2 s) without dropping the link, which it would drop only after link_timeout_s (here 30 s),
  // and is RUNNING again with the first frame after the stall.
  const uint16_t port = free_port();
  Observer obs;
  TruthFeeder truth(obs.dds());
  auto sim = spawn("radar_sim", radar_sim_config(port));
  auto radar = spawn("radar", radar_config(port, 30.0));
  ASSERT_TRUE(wait_until([&] { return obs.scans_with_plots() >= 2 && obs.counter("radar", "link_up") == 1; }, 30s))
      << "no plots from the radar chain; see " << ::testing::TempDir() << "/" << getpid() << "_radar_test_*.log";
  ASSERT_EQ(obs.counter("radar", "link.silences"), 0);
  sim.signal(SIGSTOP);
  std::optional<msg::Health> silent;
  const bool said = wait_until([&] {
    auto h = obs.health("radar");
    if (h && h->state() == msg::SERVICE_DEGRADED && h->message().to_string().find("radar link silent") != std::string::npos) silent = h;
    return silent.has_value();
  }, 15s);
  sim.signal(SIGCONT);
  ASSERT_TRUE(said) << "radar did not report the stalled link";
  long long link_up = -1;
  for (const auto& c : silent->counters())
    if (c.name().to_string() == "link_up") link_up = static_cast<long long>(c.value());
  EXPECT_EQ(link_up, 1) << "the link was dropped, not kept: " << silent->message().to_string();
  ASSERT_TRUE(wait_until([&] {
    auto h = obs.health("radar");
    return h && h->state() == msg::SERVICE_RUNNING && obs.counter("radar", "link.silences") == 1;
  }, 15s)) << "radar not RUNNING again after the stall";
  EXPECT_EQ(obs.counter("radar", "link.disconnects"), 0);
  EXPECT_EQ(radar.stop(), 0);
}

TEST(RadarFaults, BadFramesCountedProcessLivesValidFramesStillPublish) {
  radar::TcpServer server("127.0.0.1", 0);
  Observer obs;
  auto radar = spawn("radar", radar_config(server.port()));
  ASSERT_TRUE(wait_until([&] { server.poll(0); return server.client_count() >= 1; }, 20s)) << "radar never connected";
  // Wait until our reader matched the radar's writer (reliable, volatile: later samples arrive).
  ASSERT_TRUE(wait_until([&] { return obs.counter("radar", "link_up") == 1; }, 20s));
  std::this_thread::sleep_for(500ms);

  uint32_t seq = 0;
  auto send = [&](const std::vector<uint8_t>& bytes) {
    server.broadcast(bytes);
    server.poll(10);
  };
  send(radar::encode(batch(1), ++seq));
  // Garbage.
  std::vector<uint8_t> garbage(1000);
  for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<uint8_t>((i * 131 + 7) % 251);
  send(garbage);
  // Truncated: the first 60 bytes of a batch, then a valid frame.
  auto cut = radar::encode(batch(90), ++seq);
  cut.resize(60);
  send(cut);
  send(radar::encode(batch(2), ++seq));
  // Oversized: a valid header announcing 1 MB.
  auto big = radar::encode(batch(91), ++seq);
  put_u32(big, 8, 1u << 20);
  put_u32(big, 16, radar::crc32(big.data(), 16));
  send(big);
  // NaN range in plot 0.
  auto nan = radar::encode(batch(92), ++seq);
  put_u32(nan, radar::kHeaderSize + radar::kPlotBatchFixedSize + 12, 0x7FC00000u);
  fix_payload_crc(nan);
  send(nan);
  // Payload checksum mismatch.
  auto bad_crc = radar::encode(batch(93), ++seq);
  bad_crc[radar::kHeaderSize + 30] ^= 0x40;
  send(bad_crc);
  // Valid frames after all of that.
  send(radar::encode(batch(3), ++seq));
  send(radar::encode(status(4'000'000'000LL), ++seq));

  const auto err = [&](const char* n) { return obs.counter("radar", std::string("err.") + n); };
  const bool all_counted = wait_until([&] {
    server.poll(0);
    return err("bad_magic") >= 1 && err("truncated") >= 1 && err("bad_length") >= 1 && err("bad_field") >= 1 &&
           err("payload_checksum") >= 1 && has_scan(obs, 3);
  }, 20s);
  EXPECT_TRUE(all_counted) << "bad_magic " << err("bad_magic") << " truncated " << err("truncated") << " bad_length "
                           << err("bad_length") << " bad_field " << err("bad_field") << " payload_checksum "
                           << err("payload_checksum");
  EXPECT_TRUE(has_scan(obs, 1));
  EXPECT_TRUE(has_scan(obs, 2));
  EXPECT_TRUE(has_scan(obs, 3));
  for (uint32_t bad : {90u, 91u, 92u, 93u}) EXPECT_FALSE(has_scan(obs, bad)) << "bad scan " << bad << " published";
  for (const auto& s : obs.scans()) {
    if (s.scan_id() != 3) continue;
    ASSERT_EQ(s.plots().size(), 2u);
    EXPECT_NEAR(s.plots()[0].range_m(), 1510, 1e-3);
    EXPECT_EQ(s.header().sample_time_ns(), 4'000'000'000LL);
    EXPECT_EQ(s.header().source().to_string(), "radar");
  }
  EXPECT_TRUE(radar.running());
  EXPECT_EQ(obs.counter("radar", "link_up"), 1);

  // Pure noise for a while, then a valid frame: still alive, still publishing.
  std::vector<uint8_t> noise(20000);
  uint32_t x = 12345;
  for (auto& b : noise) {
    x = x * 1664525u + 1013904223u;
    b = static_cast<uint8_t>(x >> 24);
  }
  send(noise);
  send(radar::encode(batch(4), ++seq));
  EXPECT_TRUE(wait_until([&] { server.poll(0); return has_scan(obs, 4); }, 10s));
  EXPECT_TRUE(radar.running());
  EXPECT_EQ(radar.stop(), 0);
}

// Truth moves (own-ship flying north with a fixed attitude, the intruder wandering in range,
// azimuth and elevation); every published plot is compared with the truth at its sample
// time, which this test can recompute exactly.
namespace {
struct Moving {
  static constexpr double kOwnSpeed = 40.0;
  static double ts(int64_t t_ns) { return static_cast<double>(t_ns) * 1e-9; }
  static core::Vec3 own_pos(double t) { return {kOwnSpeed * t, 0.0, -1000.0}; }
  static core::Vec3 rel_brf(double t) {
    const double r = 1500 + 400 * std::sin(0.21 * t), az = core::deg_to_rad(60) * std::sin(0.13 * t),
                 el = core::deg_to_rad(6) * std::sin(0.17 * t);
    return core::rae_to_cartesian({r, az, el});
  }
  static constexpr double kHeading = 0.3, kPitch = 0.05, kRoll = -0.08;
  static radar::Ownship ownship(double t) {
    radar::Ownship o;
    o.position_ned_m = own_pos(t);
    o.velocity_ned_mps = {kOwnSpeed, 0, 0};
    o.heading_rad = kHeading;
    o.pitch_rad = kPitch;
    o.roll_rad = kRoll;
    o.height_agl_m = 1000;
    return o;
  }
  static radar::Target intruder(double t) {
    radar::Target tg;
    tg.id = 1;
    tg.position_ned_m = own_pos(t) + core::m321(kHeading, kPitch, kRoll).transpose() * rel_brf(t);
    tg.velocity_ned_mps = {-30, 12, 1};
    return tg;
  }
  static msg::SimTruth truth(int64_t t_ns) {
    const double t = ts(t_ns);
    msg::SimTruth m;
    m.header().sample_time_ns(t_ns);
    m.sim_time_s(t);
    const radar::Ownship o = ownship(t);
    msg::AircraftState own;
    own.position_ned_m(runtime::to_msg(o.position_ned_m));
    own.velocity_ned_mps(runtime::to_msg(o.velocity_ned_mps));
    own.heading_rad(kHeading);
    own.pitch_rad(kPitch);
    own.roll_rad(kRoll);
    own.alt_m(1000);
    const radar::Target tg = intruder(t);
    msg::AircraftState in;
    in.id(1);
    in.aircraft_type(msg::AIRCRAFT_VLA);
    in.position_ned_m(runtime::to_msg(tg.position_ned_m));
    in.velocity_ned_mps(runtime::to_msg(tg.velocity_ned_mps));
    in.alt_m(1000 - tg.position_ned_m.z());
    m.ownship(own);
    m.intruders({in});
    return m;
  }
};
}  // namespace

TEST(RadarChain, PlotErrorsMatchConfiguredStatistics) {
  const uint16_t port = free_port();
  Observer obs;
  TruthFeeder truth(obs.dds(), Moving::truth, 80'000'000);  // 4x real time
  auto sim = spawn("radar_sim", radar_sim_config(port));
  auto radar = spawn("radar", radar_config(port));
  // 0.5 s scans at 4x: ~8 scans per wall second; 200 plots take ~25-30 s.
  ASSERT_TRUE(wait_until([&] { return obs.scans_with_plots() >= 200; }, 90s))
      << "only " << obs.scans_with_plots() << " scans with plots";
  core::RunningStats er, ea, ee, erd;
  std::size_t scans = 0;
  for (const auto& s : obs.scans()) {
    ++scans;
    for (const auto& p : s.plots()) {
      const double t = Moving::ts(p.sample_time_ns());
      const auto g = radar::RadarModel::geometry(Moving::ownship(t), Moving::intruder(t));
      er.add(p.range_m() - g.rae.range_m);
      ea.add(core::angle_diff(p.azimuth_rad(), g.rae.azimuth_rad));
      ee.add(p.elevation_rad() - g.rae.elevation_rad);
      erd.add(p.range_rate_mps() - g.range_rate_mps);
      EXPECT_NEAR(p.azimuth_sigma_rad(), core::deg_to_rad(1.7), 1e-6);
    }
  }
  const double n = static_cast<double>(er.count());
  ASSERT_GE(n, 200);
  EXPECT_LE(n, static_cast<double>(scans));  // at most one plot per target per scan
  const double range_sigma = std::sqrt(25.0 + 400.0 / 12.0), ang_sigma = core::deg_to_rad(1.7);
  const double k = 4.0 / std::sqrt(n);
  EXPECT_NEAR(er.mean(), 0.0, k * range_sigma) << "range error mean";
  EXPECT_NEAR(er.stddev(), range_sigma, 0.2 * range_sigma) << "range error sigma";
  EXPECT_NEAR(ea.mean(), 0.0, k * ang_sigma) << "azimuth error mean";
  EXPECT_NEAR(ea.stddev(), ang_sigma, 0.2 * ang_sigma) << "azimuth error sigma";
  EXPECT_NEAR(ee.mean(), 0.0, k * ang_sigma) << "elevation error mean";
  EXPECT_NEAR(ee.stddev(), ang_sigma, 0.2 * ang_sigma) << "elevation error sigma";
  EXPECT_NEAR(erd.mean(), 0.0, k * 1.0) << "range-rate error mean";
  EXPECT_NEAR(erd.stddev(), 1.0, 0.2) << "range-rate error sigma";
  std::printf("radar chain: %zu plots in %zu scans; range err mean %.2f m sd %.2f m; az mean %.3f sd %.3f deg; "
              "el mean %.3f sd %.3f deg; rr mean %.3f sd %.3f m/s\n",
              er.count(), scans, er.mean(), er.stddev(), core::rad_to_deg(ea.mean()), core::rad_to_deg(ea.stddev()),
              core::rad_to_deg(ee.mean()), core::rad_to_deg(ee.stddev()), erd.mean(), erd.stddev());
  // Resident memory of the two services, from their health.
  for (const char* svc : {"radar", "radar_sim"}) {
    auto h = obs.health(svc);
    ASSERT_TRUE(h.has_value()) << svc;
    std::printf("%s: rss %.1f MB, cpu %.1f %%\n", svc, static_cast<double>(h->rss_bytes()) / 1e6, h->cpu_percent());
  }
  EXPECT_EQ(radar.stop(), 0);
  EXPECT_EQ(sim.stop(), 0);
}
