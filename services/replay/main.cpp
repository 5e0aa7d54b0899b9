// dsaa-replay — republishes a recording on DDS at the recorded pace (publish-time spacing),
// scaled (--rate X) or as fast as possible, optionally a subset of topics. Each sample goes out
// exactly as recorded (header included), through a type registry mapping the recorded type
// name to deserialize + write. README.md here.
//
//   dsaa-replay --recording FILE [--rate X | --as-fast-as-possible] [--topics a,b,...]
//               [--config replay.yaml] [--domain N] [--log-level L]
#include <chrono>
#include <cstring>
#include <functional>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "dsaa/recorder/bus_types.hpp"
#include "dsaa/recording/recording.hpp"
#include "dsaa/runtime/service.hpp"

using namespace dsaa;

namespace {

struct ReplayArgs {
  std::string recording;
  double rate = -1;  // <0: from config
  bool afap = false;
  std::set<std::string> topics;
};

/// Takes the replay options out of argv, leaving the common service options for run_service.
ReplayArgs take_replay_args(int argc, char** argv, std::vector<char*>& rest) {
  ReplayArgs a;
  rest.push_back(argv[0]);
  bool have_config = false;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto need = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(s + " needs a value");
      return argv[++i];
    };
    if (s == "--recording") a.recording = need();
    else if (s == "--rate") {
      const std::string v = need();
      char* end = nullptr;
      a.rate = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end || !(a.rate >= 0.01 && a.rate <= 10000))
        throw std::invalid_argument("--rate must be a number in [0.01, 10000] (got '" + v + "')");
    } else if (s == "--as-fast-as-possible") a.afap = true;
    else if (s == "--topics") {
      std::stringstream ss(need());
      std::string t;
      while (std::getline(ss, t, ','))
        if (!t.empty()) a.topics.insert(t);
    } else if (s == "--help" || s == "-h") {
      std::cout << "usage: dsaa-replay --recording FILE [--rate X | --as-fast-as-possible] [--topics a,b]"
                   " [--config FILE] [--domain N] [--log-level L]\n";
      std::exit(0);
    } else {
      if (s == "--config" || s == "-c") have_config = true;
      rest.push_back(argv[i]);
    }
  }
  if (a.recording.empty()) throw std::invalid_argument("--recording FILE is required");
  if (!have_config) {
    static char flag[] = "--config";
    static char path[] = DSAA_REPLAY_DEFAULT_CONFIG;
    rest.push_back(flag);
    rest.push_back(path);
  }
  return a;
}

/// Publishes recorded CDR bytes on one topic.
struct TopicWriter {
  std::function<bool(const std::vector<uint8_t>&)> write;  // false: bad bytes or DDS refused
  std::function<int()> matched;
  std::function<bool(double)> wait_acked;
  bool reliable = false;
};

template <typename PubSubType>
TopicWriter make_writer(runtime::Service& svc, const std::string& topic, const std::string& profile) {
  using T = typename PubSubType::type;
  auto w = svc.dds().writer<PubSubType>(topic, profile, &svc.counters());
  auto type = std::make_shared<PubSubType>();
  auto sample = std::make_shared<T>();  // images are ~1.2 MB: on the heap, reused
  TopicWriter tw;
  tw.write = [w, type, sample](const std::vector<uint8_t>& bytes) {
    if (!bus::deserialize_recorded(*type, bytes, *sample)) return false;  // older layouts upgraded
    // The raw writer keeps the recorded header (publish time, seq, source) untouched.
    return w->raw()->write(sample.get());
  };
  tw.matched = [w] { return w->matched_readers(); };
  tw.wait_acked = [w](double s) {
    return w->raw()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(s)) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  };
  tw.reliable = w->raw()->get_qos().reliability().kind == eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
  return tw;
}

}  // namespace

int main(int argc, char** argv) {
  ReplayArgs args;
  std::vector<char*> rest;
  try {
    args = take_replay_args(argc, argv, rest);
  } catch (const std::exception& e) {
    std::cerr << "dsaa-replay: error: " << e.what() << "\n";
    return 2;
  }
  return runtime::run_service(static_cast<int>(rest.size()), rest.data(), "replay", [&](runtime::Service& svc) {
    const auto rc = svc.config().child("replay");
    rc.check_keys({"rate", "wait_for_readers", "match_timeout_s", "start_delay_s", "ack_timeout_s", "profiles"});
    const double rate = args.rate > 0 ? args.rate : rc.get_range("rate", 0.01, 10000, 1.0);
    const int wait_readers = static_cast<int>(rc.get_range("wait_for_readers", 0, 100, 0));
    const double match_timeout_s = rc.get_range("match_timeout_s", 0, 600, 10);
    const double start_delay_s = rc.get_range("start_delay_s", 0, 60, 0.5);
    const double ack_timeout_s = rc.get_range("ack_timeout_s", 0, 600, 5);
    std::map<std::string, std::string> profile_override;
    if (rc.has("profiles"))
      for (const auto& it : rc.node()["profiles"]) profile_override[it.first.as<std::string>()] = it.second.as<std::string>();

    recording::Reader rec(args.recording);
    std::map<std::string, TopicWriter> writers;
    for (const auto& t : rec.topics()) {
      if (!args.topics.empty() && !args.topics.count(t.name)) continue;
      if (t.count == 0) continue;
      const std::string profile = profile_override.count(t.name) ? profile_override[t.name] : t.qos_profile;
      bool ok = false;
      try {
        ok = bus::with_type(t.type_name, [&](auto tag) {
          writers[t.name] = make_writer<typename decltype(tag)::type>(svc, t.name, profile);
        });
      } catch (const runtime::DdsError& e) {
        // Secured, replay's grant leaves out the commands (deploy/security/permissions.yaml):
        // they come from the avoidance and gateway that run against the replay.
        if (!svc.dds().security().enabled) throw;
        svc.log().warn("topic {}: not replayed: {}", t.name, e.what());
        continue;
      }
      if (!ok) {
        svc.log().warn("topic {}: type {} is not in this build's catalogue, skipped", t.name, t.type_name);
        continue;
      }
      svc.log().info("topic {} ({}, {} samples, profile {})", t.name, t.type_name, t.count, profile);
    }
    for (const auto& t : args.topics)
      if (!writers.count(t)) svc.log().warn("topic {} requested but not in the recording", t);
    if (writers.empty()) throw std::runtime_error(args.recording + ": nothing to replay");

    svc.set_state(runtime::State::Running, "replaying " + args.recording);
    if (wait_readers > 0) {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(match_timeout_s);
      for (;;) {
        bool all = true;
        for (auto& [n, w] : writers) all = all && w.matched() >= wait_readers;
        if (all || std::chrono::steady_clock::now() > deadline || svc.stopping()) break;
        svc.sleep_for(0.02);
      }
    }
    svc.sleep_for(start_delay_s);

    std::set<std::string> only;
    for (const auto& [n, w] : writers) only.insert(n);
    uint64_t sent = 0, failed = 0;
    int64_t first_pub = 0;
    const auto start = std::chrono::steady_clock::now();
    rec.for_each({only, recording::Query::Order::Publish}, [&](const recording::Sample& s) {
      if (svc.stopping()) return false;
      if (!args.afap) {
        if (sent + failed == 0) first_pub = s.publish_time_ns;
        const auto due = start + std::chrono::nanoseconds(static_cast<int64_t>(static_cast<double>(s.publish_time_ns - first_pub) / rate));
        std::this_thread::sleep_until(due);
      }
      if (writers.at(s.topic).write(s.payload)) ++sent;
      else {
        ++failed;
        svc.counters().add("err.replay");
      }
      return true;
    });
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (auto& [n, w] : writers)
      if (w.reliable && !w.wait_acked(ack_timeout_s)) svc.log().warn("topic {}: not every reader acknowledged within {} s", n, ack_timeout_s);
    svc.log().info("replayed {} samples ({} failed) in {:.3f} s", sent, failed, wall_s);
    if (failed > 0) throw std::runtime_error(std::to_string(failed) + " samples could not be replayed");
  });
}
