// Issue 14, "fault injection in ctest": the RTT chain (scenario, navigation, radar_sim, radar,
// fusion, avoidance, recorder) as separate processes on a 150 s chase, with faults injected one
// after the other while a firm track is held:
//   radar killed (kill -9) then restarted, navigation killed then restarted, fusion killed then
//   restarted, the recorder killed then restarted on the same path, the radar link stalled
//   (radar_sim stopped with SIGSTOP for 4 s, then continued), the time source restarted (the
//   scenario killed and started again: simulated time steps back).
// For each: when the fault was detected (the consumer's health turns DEGRADED with the reason),
// when the chain recovered after the cause ended, and what was lost; docs/reliability.md
// quotes the figures. Bounds here are loose (a loaded 2-core CI box); the goals are in the doc.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "dsaa/recording/recording.hpp"
#include "dsaa/runtime/participant.hpp"
#include "dsaa/testing/harness.hpp"
#include "dsaa_msgs/Health.h"
#include "dsaa_msgs/HealthPubSubTypes.h"
#include "dsaa_msgs/Tracks.h"
#include "dsaa_msgs/TracksPubSubTypes.h"

using namespace dsaa;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

namespace {

double since(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// What the test sees of the bus: every health sample (state changes are published at once),
// every track list, and when a service's health writer lost its liveliness.
class Probe {
 public:
  explicit Probe(int domain)
      : dds_("fault_probe", domain, std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml", "dsaa_participant", {},
             runtime::security_from_env("harness")) {
    health_ = dds_.reader<msg::HealthPubSubType>("dsaa/health", "health", [this](const msg::Health& h, const runtime::SampleMeta& m) {
      std::lock_guard<std::mutex> l(m_);
      health_log_.push_back({Clock::now(), h.service().to_string(), h.state(), h.message().to_string()});
      writer_service_[m.writer] = h.service().to_string();
    });
    health_->set_liveliness_handler([this](const runtime::LivelinessChange& c) {
      if (c.not_alive_change <= 0) return;
      std::lock_guard<std::mutex> l(m_);
      auto it = writer_service_.find(c.writer);
      if (it != writer_service_.end()) lost_log_.push_back({Clock::now(), it->second});
    });
    tracks_ = dds_.reader<msg::TrackListPubSubType>("dsaa/tracks", "state_reliable", [this](const msg::TrackList& t, const runtime::SampleMeta&) {
      std::lock_guard<std::mutex> l(m_);
      TrackSeen s{Clock::now(), 0, 0};
      for (const auto& tr : t.tracks()) {
        if (tr.status() == msg::TRACK_FIRM) ++s.firm;
        s.max_id = std::max<uint64_t>(s.max_id, tr.track_id());
      }
      tracks_log_.push_back(s);
    });
  }

  struct HealthSeen {
    Clock::time_point at;
    std::string service;
    msg::ServiceState state;
    std::string message;
  };
  struct TrackSeen {
    Clock::time_point at;
    int firm;
    uint64_t max_id;
  };
  struct LostSeen {
    Clock::time_point at;
    std::string service;
  };

  /// First health sample of `service` at or after `from` in `state` whose message contains
  /// `text`; waits up to `timeout`.
  std::optional<Clock::time_point> wait_health(const std::string& service, msg::ServiceState state, const std::string& text,
                                               Clock::time_point from, std::chrono::milliseconds timeout) {
    const auto h = first(health_log_, from, timeout, [&](const HealthSeen& x) {
      return x.service == service && x.state == state && x.message.find(text) != std::string::npos;
    });
    return h ? std::optional<Clock::time_point>(h->at) : std::nullopt;
  }
  /// First health sample of `service` at or after `from` that no longer reports `text` (the
  /// fault cleared; other reasons may remain: this chain has no EO, so fusion stays DEGRADED
  /// with "EO not answering").
  std::optional<Clock::time_point> wait_cleared(const std::string& service, const std::string& text, Clock::time_point from,
                                                std::chrono::milliseconds timeout) {
    const auto h = first(health_log_, from, timeout,
                         [&](const HealthSeen& x) { return x.service == service && x.message.find(text) == std::string::npos; });
    return h ? std::optional<Clock::time_point>(h->at) : std::nullopt;
  }
  /// When the probe's health reader saw `service`'s writer lose its liveliness after `from`.
  std::optional<Clock::time_point> wait_lost(const std::string& service, Clock::time_point from, std::chrono::milliseconds timeout) {
    const auto x = first(lost_log_, from, timeout, [&](const LostSeen& l) { return l.service == service; });
    return x ? std::optional<Clock::time_point>(x->at) : std::nullopt;
  }
  /// First track list after `from` with at least `firm` firm tracks.
  std::optional<TrackSeen> wait_tracks(int firm, Clock::time_point from, std::chrono::milliseconds timeout) {
    return first(tracks_log_, from, timeout, [&](const TrackSeen& t) { return t.firm >= firm; });
  }
  uint64_t max_track_id_before(Clock::time_point t) {
    std::lock_guard<std::mutex> l(m_);
    uint64_t m = 0;
    for (const auto& s : tracks_log_)
      if (s.at < t) m = std::max(m, s.max_id);
    return m;
  }
  /// The longest interval between track lists in [from, to] (the outage a consumer saw).
  double longest_track_gap_s(Clock::time_point from, Clock::time_point to) {
    std::lock_guard<std::mutex> l(m_);
    Clock::time_point prev = from;
    double gap = 0;
    for (const auto& s : tracks_log_) {
      if (s.at < from || s.at > to) continue;
      gap = std::max(gap, since(prev, s.at));
      prev = s.at;
    }
    return std::max(gap, since(prev, to));
  }

 private:
  /// The first entry of `log` at or after `from` that `pred` accepts, waiting up to `timeout`.
  template <typename T, typename Pred>
  std::optional<T> first(const std::vector<T>& log, Clock::time_point from, std::chrono::milliseconds timeout, Pred pred) {
    std::optional<T> found;
    itest::wait_until([&] {
      std::lock_guard<std::mutex> l(m_);
      for (const auto& x : log)
        if (x.at >= from && pred(x)) {
          found = x;
          return true;
        }
      return false;
    }, timeout);
    return found;
  }

  runtime::Participant dds_;
  std::mutex m_;
  std::vector<HealthSeen> health_log_;
  std::vector<LostSeen> lost_log_;
  std::vector<TrackSeen> tracks_log_;
  std::map<runtime::WriterId, std::string> writer_service_;
  std::shared_ptr<runtime::Reader<msg::Health>> health_;
  std::shared_ptr<runtime::Reader<msg::TrackList>> tracks_;
};

struct Row {
  std::string fault, detected_by;
  double detect_s = -1, liveliness_s = -1, recover_s = -1;
  std::string lost = {};
};

}  // namespace

TEST(Faults, KillsRestartsAndAStalledLinkAreDetectedAndRecovered) {
  const std::string dir = itest::scratch_dir("faults");
  const int domain = itest::unique_domain(47);
  const int port = itest::unique_port(47);
  const std::string enc = itest::chase_encounter(dir, 150, 400, 41);
  const std::string rec_path = dir + "/recording.db";
  const auto scen = itest::patched_config("scenario", dir, {{"scenario.encounter", enc}, {"scenario.avoid_mode", "off"},
                                                              {"scenario.start_delay_s", "3.0"}, {"scenario.exit_when_finished", "false"}});
  const auto nav = itest::patched_config("navigation", dir);
  const auto rsim = itest::patched_config("radar_sim", dir, {{"radar_sim.listen_port", std::to_string(port)}});
  const auto rad = itest::patched_config("radar", dir, {{"radar.port", std::to_string(port)}});
  const auto fus = itest::patched_config("fusion", dir);
  const auto avo = itest::patched_config("avoidance", dir, {{"avoidance.mode", "advisory"},
      {"avoidance.alerting_config", std::string(DSAA_DEPLOY_DIR) + "/config/daidalus/DO_365B_no_SUM.conf"}});
  const auto rec = itest::patched_config("recorder", dir, {{"recorder.path", rec_path}});

  Probe probe(domain);
  std::map<std::string, runtime::ChildProcess> p;
  p.emplace("recorder", itest::start_service("recorder", rec, domain, dir));
  p.emplace("navigation", itest::start_service("navigation", nav, domain, dir));
  p.emplace("fusion", itest::start_service("fusion", fus, domain, dir));
  p.emplace("avoidance", itest::start_service("avoidance", avo, domain, dir));
  p.emplace("radar", itest::start_service("radar", rad, domain, dir));
  p.emplace("radar_sim", itest::start_service("radar_sim", rsim, domain, dir));
  p.emplace("scenario", itest::start_service("scenario", scen, domain, dir));
  int restarts = 0;
  const auto restart = [&](const std::string& name, const std::string& cfg) {
    p.erase(name);
    std::error_code ec;  // the dead process's log is kept beside the new one's
    fs::rename(dir + "/" + name + ".log", dir + "/" + name + ".killed" + std::to_string(restarts) + ".log", ec);
    p.emplace(name, itest::start_service(name, cfg, domain, dir, name));
    ++restarts;
  };
  const auto all_running = [&](std::string& dead) {
    for (auto& [n, c] : p)
      if (!c.running()) {
        dead = n;
        return false;
      }
    return true;
  };
  const auto logs = [&] {
    std::string s;
    for (const char* n : {"fusion", "avoidance", "radar", "navigation", "recorder"}) s += std::string("--- ") + n + "\n" + itest::tail(dir + "/" + n + ".log", 8);
    return s;
  };

  // A firm track and a healthy chain first.
  ASSERT_TRUE(probe.wait_tracks(1, Clock::now() - 1h, 60s)) << logs();
  ASSERT_TRUE(probe.wait_cleared("fusion", "waiting for navigation", Clock::now() - 1h, 20s)) << logs();
  std::vector<Row> rows;
  // kill -9 of `name`; detected when `consumer` reports `text` (DEGRADED), and when the probe's
  // health reader saw the dead service's writer lose its liveliness. Returns the kill time.
  const auto kill_and_detect = [&](Row& r, const std::string& name, const std::string& consumer, const std::string& text) {
    const auto t0 = Clock::now();
    EXPECT_EQ(::kill(p.at(name).pid(), SIGKILL), 0);
    const auto det = probe.wait_health(consumer, msg::SERVICE_DEGRADED, text, t0, 10s);
    EXPECT_TRUE(det) << consumer << " never reported '" << text << "'\n" << logs();
    r.detect_s = det ? since(t0, *det) : 99;
    if (auto l = probe.wait_lost(name, t0, 5s)) r.liveliness_s = since(t0, *l);
    return t0;
  };

  // 1. kill -9 of the radar service, then a new one.
  {
    Row r{"radar service killed, restarted", "fusion: `radar lost (no live writer)`"};
    const auto t0 = kill_and_detect(r, "radar", "fusion", "radar lost");
    const auto t1 = Clock::now();
    restart("radar", rad);
    const auto ok = probe.wait_cleared("fusion", "radar", t1, 20s);
    ASSERT_TRUE(ok) << logs();
    r.recover_s = since(t1, *ok);
    r.lost = "the radar scans of the outage (" + std::to_string(static_cast<int>(since(t0, *ok) + 0.5)) + " s); the track coasted";
    rows.push_back(r);
  }
  ASSERT_TRUE(probe.wait_tracks(1, Clock::now(), 30s)) << logs();

  // 2. kill -9 of navigation, then a new one.
  {
    Row r{"navigation killed, restarted", "fusion: `navigation lost (no live writer)`"};
    const auto t0 = kill_and_detect(r, "navigation", "fusion", "navigation lost");
    const auto av = probe.wait_health("avoidance", msg::SERVICE_DEGRADED, "stale", t0, 10s);
    EXPECT_TRUE(av) << "avoidance never flagged its inputs stale\n" << logs();
    const auto t1 = Clock::now();
    restart("navigation", nav);
    const auto ok = probe.wait_cleared("fusion", "navigation", t1, 20s);
    ASSERT_TRUE(ok) << logs();
    r.recover_s = since(t1, *ok);
    r.lost = "no track list while navigation was gone (" + fmt::format("{:.1f}", probe.longest_track_gap_s(t0, *ok)) + " s)";
    rows.push_back(r);
  }
  ASSERT_TRUE(probe.wait_tracks(1, Clock::now(), 30s)) << logs();

  // 3. kill -9 of fusion, then a new one: avoidance flags its tracks stale; the new fusion's
  //    track ids are above every id the dead one gave.
  {
    Row r{"fusion killed, restarted", "avoidance: `tracks stale (no live writer)`"};
    const uint64_t old_max = probe.max_track_id_before(Clock::now());
    kill_and_detect(r, "fusion", "avoidance", "tracks stale");
    const auto t1 = Clock::now();
    restart("fusion", fus);
    const auto ok = probe.wait_tracks(0, t1, 20s);
    ASSERT_TRUE(ok) << logs();
    r.recover_s = since(t1, ok->at);
    const auto firm = probe.wait_tracks(1, t1, 30s);
    ASSERT_TRUE(firm) << logs();
    EXPECT_GT(firm->max_id, old_max) << "a restarted fusion reused a track id";
    r.lost = "the track: a new one is firm " + fmt::format("{:.1f}", since(t1, firm->at)) + " s after the restart (3 scans), id " +
             std::to_string(firm->max_id) + " > " + std::to_string(old_max);
    rows.push_back(r);
  }

  // 4. kill -9 of the recorder: no peer goes down; a new recorder writes the next segment.
  {
    Row r{"recorder killed, restarted on the same path", "every peer still running 3 s later"};
    const auto t0 = Clock::now();
    ASSERT_EQ(::kill(p.at("recorder").pid(), SIGKILL), 0);
    if (auto l = probe.wait_lost("recorder", t0, 5s)) r.liveliness_s = since(t0, *l);
    std::string dead;
    // Nothing to wait for but time: a peer that the dead recorder took down dies within it.
    EXPECT_FALSE(itest::wait_until([&] { return !all_running(dead) && dead != "recorder"; }, 3s)) << dead << " died\n" << logs();
    const auto t1 = Clock::now();
    restart("recorder", rec);
    const auto ok = probe.wait_health("recorder", msg::SERVICE_RUNNING, "", t1, 20s);
    ASSERT_TRUE(ok) << itest::tail(dir + "/recorder.log");
    r.recover_s = since(t1, *ok);
    r.detect_s = r.liveliness_s;
    r.detected_by = "the probe's health reader (liveliness)";
    rows.push_back(r);
  }

  // 5. The radar link stalls: radar_sim stopped (SIGSTOP) for 4 s, then continued.
  {
    Row r{"radar link stalled 4 s (radar_sim SIGSTOP)", "radar: `radar link silent` (silence_timeout_s 0.8)"};
    const auto t0 = Clock::now();
    ASSERT_EQ(::kill(p.at("radar_sim").pid(), SIGSTOP), 0);
    const auto det = probe.wait_health("radar", msg::SERVICE_DEGRADED, "radar link silent", t0, 10s);
    const auto fdet = probe.wait_health("fusion", msg::SERVICE_DEGRADED, "radar", t0, 10s);
    itest::wait_until([&] { return since(t0, Clock::now()) >= 4.0; }, 5s);  // the stall lasts 4 s
    const auto t1 = Clock::now();
    ASSERT_EQ(::kill(p.at("radar_sim").pid(), SIGCONT), 0);
    ASSERT_TRUE(det) << logs();
    ASSERT_TRUE(fdet) << logs();
    r.detect_s = since(t0, *det);
    r.detected_by += ", fusion " + fmt::format("{:.2f}", since(t0, *fdet)) + " s";
    const auto ok = probe.wait_cleared("fusion", "radar", t1, 20s);
    ASSERT_TRUE(ok) << logs();
    r.recover_s = since(t1, *ok);
    r.lost = "the scans of the stall";
    rows.push_back(r);
  }

  // 6. The time source restarts: kill -9 of the scenario and a new one, whose simulated time
  //    starts again at 0. Fusion sees its navigation time step back, drops its tracks and
  //    tracks again in the new time base.
  {
    Row r{"scenario (time source) killed, restarted: time steps back", "fusion: `time base jumped`"};
    ASSERT_TRUE(probe.wait_tracks(1, Clock::now(), 30s)) << logs();
    const auto t0 = Clock::now();
    ASSERT_EQ(::kill(p.at("scenario").pid(), SIGKILL), 0);
    const auto t1 = Clock::now();
    restart("scenario", scen);
    const auto det = probe.wait_health("fusion", msg::SERVICE_DEGRADED, "time base jumped", t0, 30s);
    ASSERT_TRUE(det) << logs();
    r.detect_s = since(t1, *det);
    r.detected_by += " (from the restart; the new scenario waits start_delay_s 3 s)";
    const auto firm = probe.wait_tracks(1, *det, 30s);
    ASSERT_TRUE(firm) << logs();
    r.recover_s = since(*det, firm->at);
    r.lost = "the old tracks (reported deleted); a firm track again " + fmt::format("{:.1f}", r.recover_s) + " s after the step";
    rows.push_back(r);
  }

  std::string dead;
  EXPECT_TRUE(all_running(dead)) << dead << " is not running\n" << logs();
  for (auto it = p.begin(); it != p.end(); ++it)
    if (it->first != "recorder") it->second.signal(SIGTERM);
  EXPECT_EQ(p.at("recorder").stop(15s), 0) << itest::tail(dir + "/recorder.log");

  // The recordings: the killed recorder's file is intact up to its last commit, the new one
  // went beside it (never over it).
  std::vector<std::string> segments;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".db") segments.push_back(e.path().string());
  std::sort(segments.begin(), segments.end());
  ASSERT_EQ(segments.size(), 2u) << "expected the killed recorder's file and the next segment";
  for (const auto& s : segments) {
    recording::Reader rd(s);
    uint64_t n = 0;
    recording::Query q;
    EXPECT_NO_THROW(n = rd.for_each(q, [](const recording::Sample&) { return true; })) << s;
    EXPECT_GT(rd.count("dsaa/tracks"), 0u) << s;
    EXPECT_GT(n, 100u) << s;
  }

  std::printf("\n| fault | detected by | detected [s] | liveliness lost [s] | recovered after the cause ended [s] | lost |\n|---|---|---|---|---|---|\n");
  for (const auto& r : rows)
    std::printf("| %s | %s | %.2f | %.2f | %.2f | %s |\n", r.fault.c_str(), r.detected_by.c_str(), r.detect_s, r.liveliness_s, r.recover_s,
                r.lost.empty() ? "-" : r.lost.c_str());
  std::printf("restarts: %d\n", restarts);
  // Loose bounds for a loaded CI box (the measured figures and the goals: docs/reliability.md).
  for (const auto& r : rows) {
    const bool slow = r.fault.find("time source") != std::string::npos;
    EXPECT_LT(r.detect_s, slow ? 8.0 : 3.0) << r.fault;
    EXPECT_LT(r.recover_s, 15.0) << r.fault;
  }
}
