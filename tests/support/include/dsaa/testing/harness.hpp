// Harness for multi-process tests: patched copies of the deploy configs, a DDS domain of the
// test's own, services started from build/bin with their logs kept, bounded waiting.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "dsaa/runtime/process.hpp"
#include "dsaa_msgs/Health.h"

namespace dsaa::runtime {
class Participant;
}

namespace dsaa::itest {

/// A scratch folder for one test run (created, kept after the test for its logs).
std::string scratch_dir(const std::string& test_name);

/// A DDS domain unlikely to collide with another test running at the same time.
int unique_domain(int salt = 0);
/// A TCP/UDP port likewise (in 40000-49999).
int unique_port(int salt = 0);

/// Copies deploy/config/<name>.yaml (or an absolute path) into `dir`, setting dotted keys
/// ("radar_sim.listen_port" -> "47201"; values parsed as YAML), and making dds.qos_file
/// absolute. Returns the new file's path.
std::string patched_config(const std::string& name, const std::string& dir,
                           const std::map<std::string, std::string>& set = {});

/// deploy/config/batch.yaml copied into `dir` with every `sources` entry made absolute (the
/// deploy configs), except those in `sources` (source name -> file, e.g. a patched service
/// config): the batch chain reading the very files a test's services read. Returns its path.
std::string batch_config(const std::string& dir, const std::map<std::string, std::string>& sources);

/// Writes <dir>/chase<duration_s>.yaml and returns its path: a chase, a VLA `intruder_east_m`
/// ahead of the VLA own-ship (40 m/s east at 1000 m), 15 m higher, at `intruder_speed_mps` east
/// (the default: 40 s, 350 m ahead, slowly pulling away; the intruder stays in the cameras' view).
std::string chase_encounter(const std::string& dir, double duration_s = 40, double intruder_east_m = 350,
                            double intruder_speed_mps = 43);

/// The main topology (deploy/topologies/main.yaml: its services, order and priorities) on this
/// test's DDS domain and ports, flying `encounter` with the own-ship not obeying the avoidance
/// (scenario avoid_mode off), recording into <dir>/recording.db: every service's config patched
/// into `dir` (`extra`: more keys per config name, e.g. {"avoidance", {{"avoidance.mode", ...}}}).
/// Returns the topology file for dsaa-launch --topology; throws std::runtime_error when main.yaml
/// names a config it does not know.
std::string main_topology(const std::string& dir, int domain, int port, const std::string& encounter,
                          const std::string& name,
                          const std::map<std::string, std::map<std::string, std::string>>& extra = {});

/// Secured (the default), waits until 0.4 s have passed since the previous call: services
/// started at the same moment may never authenticate each other under Fast DDS 2.9.1
/// (docs/security.md, "Start-up"). start_service calls it; a test that spawns services
/// itself calls it before each.
void pace_service_start();

/// Starts build/bin/<binary> --config <config> --domain <domain> --name <name>, logging to
/// <dir>/<name>.log (paced: pace_service_start).
runtime::ChildProcess start_service(const std::string& binary, const std::string& config, int domain,
                                    const std::string& dir, const std::string& name = "");

/// The last `lines` lines of a log (for failure messages).
std::string tail(const std::string& path, int lines = 20);

/// Polls `pred` every 20 ms until it is true or `timeout` passes; returns its last value.
bool wait_until(const std::function<bool()>& pred, std::chrono::milliseconds timeout);

/// The latest `dsaa/health` sample of every service, as a test's participant hears them.
class HealthWatch {
 public:
  explicit HealthWatch(runtime::Participant& p);
  /// The latest health of `service`, if one was heard.
  std::optional<msg::Health> latest(const std::string& service) const;
  /// Counter `name` of the latest health of `service`; -1 when the service or counter is unseen.
  long long counter(const std::string& service, const std::string& name) const;

 private:
  mutable std::mutex m_;
  std::map<std::string, msg::Health> latest_;
  std::shared_ptr<void> reader_;
};

}  // namespace dsaa::itest
