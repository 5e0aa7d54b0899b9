// Issue 12: the bus stays where it is configured, and nothing foreign crashes it. One run of the
// main topology (deploy/topologies/main.yaml under dsaa-launch, every service its own process,
// its default participant profile) inside a network namespace of its own: loopback plus a veth
// to a second, empty namespace, standing in for the aircraft's Ethernet. Three Eclipse Cyclone
// DDS participants (dsaa-cyclone-probe, Debian's cyclonedds) join the bus:
//   early  a reader on every topic, started before the services;
//   late   a reader on every topic but the camera images, started 20 s into the encounter: the
//          second reader of every latched topic (reliable, transient local), joining late;
//   gcs    a GcsCommand writer: GCS_SET_AVOID_MODE advisory (the run's own mode).
// They use the loopback with multicast and a participant index (itest::cyclone_loopback_uri):
// the configuration under which a second foreign reader of a latched topic aborted Fast DDS
// 2.9.1 writers (docs/qos.md, "Foreign readers").
//
// Each check is its own test on the one run:
//   NoPacketLeavesLoopback          every non-loopback interface's packet counters stay put
//   NoServiceDies                   launcher exit 0, no death, no restart
//   CycloneReadersCountWhatTheRecorderStored  per topic and writer, over the span both could see
//   LatchedValuesReachEveryReader   the last latched value before a reader joined reaches it
//   CycloneGcsCommandIsAccepted     recorded, applied by avoidance, seen by both readers
// Needs root (ip netns); skipped otherwise.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <sstream>

#include "dsaa/recorder/bus_types.hpp"
#include "dsaa/recording/recording.hpp"
#include "dsaa/runtime/process.hpp"
#include "dsaa/testing/harness.hpp"
#include "dsaa/testing/netns.hpp"
#include "probe_support.hpp"

using namespace dsaa;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

constexpr double kLateJoinSimTimeS = 20.0;  // the late probe starts once the encounter is this far
constexpr int64_t kSettleNs = 3'000'000'000;  // discovery margin after a reader or writer appears
constexpr int64_t kTailNs = 1'000'000'000;    // margin before the end of what both saw

struct Published {
  uint64_t seq;
  int64_t publish_time_ns;
};
using BySource = std::map<std::string, std::vector<Published>>;  // source -> samples, in publish order

struct MainRun {
  std::string skip;   // why the run cannot be made here (no root, no network namespaces): skip
  std::string error;  // why the run failed to be made: every check fails with it
  std::string dir;
  size_t services = 0;  // in deploy/topologies/main.yaml
  std::optional<int> launch_rc;
  std::map<std::string, itest::InterfaceCounters> before, after;
  std::vector<itest::ProbeReader> early_readers, late_readers;
  itest::ProbeOutput early, late;
  std::map<std::string, BySource> recorded;  // topic -> source -> samples
  std::set<std::string> latched_topics;
  std::string launch_log, avoidance_log, gcs_log;
};

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The encounter's simulated time in the launcher's last status line, or -1.
double launcher_sim_time_s(const std::string& log_path) {
  static const std::regex re(R"(sim running t=([0-9.]+)/)");
  const std::string log = read_file(log_path);
  double t = -1;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), re); it != std::sregex_iterator(); ++it)
    t = std::stod((*it)[1].str());
  return t;
}

class BusBoundaries : public ::testing::Test {
 public:
  static MainRun& run() { return *run_; }
  static void SetUpTestSuite() {
    run_ = std::make_unique<MainRun>();
    if (geteuid() != 0) {
      run_->skip = "needs root for ip netns";
      return;
    }
    const std::string id = std::to_string(getpid() % 100000);
    try {
      box_ = std::make_unique<itest::NetNamespace>("dsaa_box_" + id);
      peer_ = std::make_unique<itest::NetNamespace>("dsaa_peer_" + id);
    } catch (const std::exception& e) {
      run_->skip = std::string("ip netns unavailable on this machine: ") + e.what();
      return;
    }
    try {
      make_run(*run_, id);
    } catch (const std::exception& e) {
      run_->error = std::string("the run could not be made: ") + e.what();
    }
  }
  static void TearDownTestSuite() {
    run_.reset();
    peer_.reset();
    box_.reset();
  }

 protected:
  void SetUp() override {
    if (!run_->skip.empty()) GTEST_SKIP() << run_->skip;
    ASSERT_TRUE(run_->error.empty()) << run_->error;
  }

 private:
  static void make_run(MainRun& r, const std::string& id) {
    // The box's "Ethernet": a link with an address, so a transport without a whitelist uses it.
    itest::link_namespaces({box_.get(), "vbox" + id, "10.213.9.1/24"}, {peer_.get(), "vpeer" + id, "10.213.9.2/24"});
    box_->add_loopback_addresses(11, 4);  // the scene projector's GigE cameras (deploy/config/camera_*.yaml)

    r.dir = itest::scratch_dir("bus_boundaries");
    const int domain = itest::unique_domain(41);
    const std::string qos = std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml";
    r.early_readers = itest::catalogue_readers(qos, true);
    r.late_readers = itest::catalogue_readers(qos, false);
    for (const auto& pr : r.early_readers)
      if (pr.transient_local) r.latched_topics.insert(pr.topic);
    itest::write_probe_spec(r.dir + "/early.spec", r.early_readers);
    itest::write_probe_spec(r.dir + "/late.spec", r.late_readers);
    std::ofstream(r.dir + "/gcs.spec") << "# no readers: only the GcsCommand writer\n";
    const std::vector<std::string> cyclone_env = {"CYCLONEDDS_URI=" + itest::cyclone_loopback_uri()};

    r.before = itest::non_loopback_counters(*box_);
    auto early = runtime::ChildProcess::spawn(box_->exec(itest::probe_argv(domain, r.dir + "/early.spec", r.dir + "/early.csv", "cyclone-early")),
                                              r.dir + "/early.log", cyclone_env);
    if (!itest::wait_until([&] { return read_file(r.dir + "/early.log").find("readers on domain") != std::string::npos; }, 20s))
      throw std::runtime_error("the early probe did not start: " + itest::tail(r.dir + "/early.log"));

    const std::string recording = r.dir + "/recording.db";
    const std::string topology = std::string(DSAA_DEPLOY_DIR) + "/topologies/main.yaml";
    r.services = YAML::LoadFile(topology)["topology"]["services"].size();
    auto launch = runtime::ChildProcess::spawn(
        box_->exec({std::string(DSAA_BIN_DIR) + "/dsaa-launch", "--topology", topology,
                    "--out", r.dir, "--domain", std::to_string(domain)}),
        r.dir + "/launch.log", {"DSAA_RECORDING_PATH=" + recording});

    runtime::ChildProcess late, gcs;
    if (itest::wait_until([&] { return launcher_sim_time_s(r.dir + "/launch.log") >= kLateJoinSimTimeS || !launch.running(); }, 150s) &&
        launch.running()) {
      late = runtime::ChildProcess::spawn(box_->exec(itest::probe_argv(domain, r.dir + "/late.spec", r.dir + "/late.csv", "cyclone-late")),
                                          r.dir + "/late.log", cyclone_env);
      // Once its command reaches the scenario, avoidance, the recorder and both probes.
      gcs = runtime::ChildProcess::spawn(
          box_->exec(itest::probe_argv(domain, r.dir + "/gcs.spec", r.dir + "/gcs.csv", "cyclone-gcs",
                                       {"--gcs-avoid-mode", "1", "--gcs-min-readers", "5"})),
          r.dir + "/gcs.log", cyclone_env);
    }
    r.launch_rc = launch.wait_for(200s);  // the encounter is 80 s; the whole run about 100 s
    if (!r.launch_rc) launch.stop(std::chrono::milliseconds(30000));
    for (auto* p : {&gcs, &late, &early})
      if (p->started()) p->stop(std::chrono::milliseconds(10000));
    r.after = itest::non_loopback_counters(*box_);

    r.launch_log = read_file(r.dir + "/launch.log");
    r.avoidance_log = read_file(r.dir + "/logs/avoidance.log");
    r.gcs_log = read_file(r.dir + "/gcs.log");
    r.early = itest::read_probe_output(r.dir + "/early.csv");
    if (late.started()) r.late = itest::read_probe_output(r.dir + "/late.csv");
    recording::Reader rec(recording);
    rec.for_each({{}, recording::Query::Order::Publish}, [&](const recording::Sample& s) {
      r.recorded[s.topic][s.source].push_back({s.seq, s.publish_time_ns});
      return true;
    });
  }

  static std::unique_ptr<MainRun> run_;
  static std::unique_ptr<itest::NetNamespace> box_, peer_;
};
std::unique_ptr<MainRun> BusBoundaries::run_;
std::unique_ptr<itest::NetNamespace> BusBoundaries::box_, BusBoundaries::peer_;

TEST_F(BusBoundaries, NoPacketLeavesLoopback) {
  ASSERT_FALSE(run().before.empty()) << "the box has no non-loopback interface to watch";
  for (const auto& [dev, b] : run().before) {
    ASSERT_TRUE(run().after.count(dev)) << dev << " disappeared";
    const auto& a = run().after.at(dev);
    std::printf("%s: tx %llu -> %llu packets, rx %llu -> %llu packets\n", dev.c_str(), (unsigned long long)b.tx_packets,
                (unsigned long long)a.tx_packets, (unsigned long long)b.rx_packets, (unsigned long long)a.rx_packets);
    EXPECT_EQ(a.tx_packets, b.tx_packets) << dev << ": " << (a.tx_bytes - b.tx_bytes) << " bytes sent during the run";
    EXPECT_EQ(a.rx_packets, b.rx_packets) << dev << ": " << (a.rx_bytes - b.rx_bytes) << " bytes received during the run";
  }
}

TEST_F(BusBoundaries, NoServiceDies) {
  ASSERT_TRUE(run().launch_rc.has_value()) << "the run did not end\n" << itest::tail(run().dir + "/launch.log", 40);
  EXPECT_EQ(*run().launch_rc, 0) << itest::tail(run().dir + "/launch.log", 40);
  for (const char* what : {"SERVICE DIED", "RESTARTED", "stopped with code"})
    EXPECT_EQ(run().launch_log.find(what), std::string::npos) << "launch.log says '" << what << "':\n"
                                                              << itest::tail(run().dir + "/launch.log", 40);
  // Every service's heartbeat reached the launcher, and none restarted.
  std::ifstream sum(run().dir + "/health_summary.csv");
  std::string line;
  std::getline(sum, line);
  int services = 0;
  while (std::getline(sum, line)) {
    ++services;
    EXPECT_EQ(line.substr(line.rfind(',') + 1), "0") << "restarted: " << line;
  }
  EXPECT_EQ(services, static_cast<int>(run().services));
}

/// Compares what one probe received with the recording, per topic and writer (source), over
/// [first both could see + settle, last both could see - tail]: for every topic the same
/// samples; for camera images (the recorder keeps 1 in 10) every recorded one and no gap in the
/// writer's sequence numbers.
void expect_counts_equal(const std::string& probe_name, const itest::ProbeOutput& probe,
                         const std::vector<itest::ProbeReader>& readers) {
  std::map<std::string, std::map<std::string, std::map<uint64_t, int64_t>>> got;  // topic -> source -> seq -> publish time
  for (const auto& s : probe.samples) got[s.topic][s.source][s.seq] = s.publish_time_ns;
  int compared = 0;
  for (const auto& reader : readers) {
    const auto rec_it = BusBoundaries::run().recorded.find(reader.topic);
    if (rec_it == BusBoundaries::run().recorded.end()) continue;
    uint64_t rec_n = 0, probe_n = 0;
    for (const auto& [source, rec] : rec_it->second) {
      const int64_t from = std::max(probe.start_ns, rec.front().publish_time_ns) + kSettleNs;
      const int64_t to = std::min(probe.stop_ns, rec.back().publish_time_ns) - kTailNs;
      if (from >= to) continue;
      std::set<uint64_t> r_seqs, p_seqs;
      for (const auto& p : rec)
        if (p.publish_time_ns >= from && p.publish_time_ns <= to) r_seqs.insert(p.seq);
      for (const auto& [seq, t] : got[reader.topic][source])
        if (t >= from && t <= to) p_seqs.insert(seq);
      rec_n += r_seqs.size();
      probe_n += p_seqs.size();
      std::vector<uint64_t> missing;
      for (uint64_t s : r_seqs)
        if (!p_seqs.count(s)) missing.push_back(s);
      if (reader.reliable) {
        // Reliable: every sample the recorder stored reached the foreign reader, and no other.
        EXPECT_TRUE(missing.empty()) << probe_name << " " << reader.topic << " from " << source << ": " << missing.size()
                                     << " of the recorded samples never arrived (first seq " << missing.front() << ")";
        EXPECT_EQ(p_seqs.size(), r_seqs.size()) << probe_name << " " << reader.topic << " from " << source;
      } else {
        // Best effort drops by contract when a reader or the machine falls behind (the recorder's
        // own best-effort readers too): at least 95 % of what the recorder stored (images: of the
        // writer's sequence numbers in the window, since the recorder keeps 1 in 10).
        const double have = static_cast<double>(p_seqs.size());
        const double want = reader.image && !p_seqs.empty() ? static_cast<double>(*p_seqs.rbegin() - *p_seqs.begin() + 1)
                                                            : static_cast<double>(r_seqs.size());
        EXPECT_GE(have, 0.95 * want) << probe_name << " " << reader.topic << " from " << source << ": " << have << " of " << want;
        if (!reader.image) {
          EXPECT_LE(missing.size(), static_cast<std::size_t>(0.05 * static_cast<double>(r_seqs.size())) + 1);
        }
      }
      ++compared;
    }
    std::printf("%-14s %-32s recorder %6llu  %s %6llu%s\n", probe_name.c_str(), reader.topic.c_str(), (unsigned long long)rec_n,
                probe_name.c_str(), (unsigned long long)probe_n, reader.image ? "  (recorder keeps 1 image in 10)" : "");
  }
  EXPECT_GT(compared, 20) << probe_name << ": too few topic/writer pairs to compare";
}

TEST_F(BusBoundaries, CycloneReadersCountWhatTheRecorderStored) {
  expect_counts_equal("cyclone-early", run().early, run().early_readers);
  ASSERT_GT(run().late.start_ns, 0) << "the late probe never ran";
  expect_counts_equal("cyclone-late", run().late, run().late_readers);
}

TEST_F(BusBoundaries, LatchedValuesReachEveryReader) {
  int checked = 0;
  for (const auto* probe : {&run().early, &run().late}) {
    ASSERT_GT(probe->start_ns, 0) << "a probe never ran";
    std::set<std::pair<std::string, std::pair<std::string, uint64_t>>> got;
    for (const auto& s : probe->samples) got.insert({s.topic, {s.source, s.seq}});
    for (const auto& topic : run().latched_topics) {
      const auto rec_it = BusBoundaries::run().recorded.find(topic);
      if (rec_it == BusBoundaries::run().recorded.end()) continue;
      for (const auto& [source, rec] : rec_it->second) {
        // The writer's value when this reader could first have seen it: transient local hands
        // a late joiner the last sample; an early reader gets it as it is written.
        const int64_t joined = std::max(probe->start_ns, rec.front().publish_time_ns) + kSettleNs;
        const Published* last = nullptr;
        for (const auto& p : rec)
          if (p.publish_time_ns <= joined) last = &p;
        if (!last || last->publish_time_ns > probe->stop_ns - kTailNs) continue;
        EXPECT_TRUE(got.count({topic, {source, last->seq}}))
            << (probe == &run().early ? "cyclone-early" : "cyclone-late") << " " << topic << " from " << source
            << ": the latched value (seq " << last->seq << ") never arrived";
        ++checked;
      }
    }
  }
  // Camera info of four cameras, the manoeuvre command, sim status and every heartbeat, twice.
  EXPECT_GE(checked, static_cast<int>(2 * (4 + 1 + 1 + run().services)));
}

TEST_F(BusBoundaries, CycloneGcsCommandIsAccepted) {
  EXPECT_NE(run().gcs_log.find("acknowledged"), std::string::npos) << run().gcs_log;
  const auto rec = BusBoundaries::run().recorded.find("dsaa/gcs/commands");
  ASSERT_NE(rec, BusBoundaries::run().recorded.end()) << "the recorder stored no GcsCommand";
  EXPECT_TRUE(rec->second.count("cyclone-gcs")) << "the recorder stored no GcsCommand from cyclone-gcs";
  EXPECT_NE(run().avoidance_log.find("avoid mode set to 1 by cyclone-gcs"), std::string::npos)
      << "avoidance did not apply the command";
  for (const auto* probe : {&run().early, &run().late}) {
    bool seen = false;
    for (const auto& s : probe->samples) seen = seen || (s.topic == "dsaa/gcs/commands" && s.source == "cyclone-gcs");
    EXPECT_TRUE(seen) << (probe == &run().early ? "cyclone-early" : "cyclone-late") << " did not see the command";
  }
}

}  // namespace
