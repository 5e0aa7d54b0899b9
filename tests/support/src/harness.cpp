#include <sys/socket.h>
#include <netinet/in.h>
#include <arpa/inet.h>
#include "dsaa/testing/harness.hpp"
#include "dsaa/runtime/participant.hpp"
#include "dsaa_msgs/HealthPubSubTypes.h"
#include <thread>
#include <mutex>

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace dsaa::itest {

namespace fs = std::filesystem;

namespace {
// A number as YAML and file names want it: 40, 1015, 42.5 (no trailing zeros).
std::string fmt_number(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}
}  // namespace

std::string scratch_dir(const std::string& test_name) {
  const fs::path p = fs::temp_directory_path() / ("dsaa_" + test_name + "_" + std::to_string(getpid()));
  fs::create_directories(p);
  return p.string();
}

int unique_domain(int salt) { return 1 + static_cast<int>((getpid() * 7 + salt) % 200); }
namespace {
// Whether `port` on 127.0.0.1 can be bound now, for TCP and for UDP.
bool bindable(int port) {
  for (int type : {SOCK_STREAM, SOCK_DGRAM}) {
    const int fd = ::socket(AF_INET, type | SOCK_CLOEXEC, 0);
    if (fd < 0) return false;
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    ::close(fd);
    if (!ok) return false;
  }
  return true;
}
}  // namespace

// Below the kernel's ephemeral range (32768-60999), where no outgoing connection of a concurrent
// test can take the port between this choice and the service's bind (a TCP test once lost its
// port to a browser's connection), and free for TCP and UDP now, with the next three (the tests
// use port .. port + 3).
int unique_port(int salt) {
  int p = 20000 + static_cast<int>((getpid() * 13 + salt * 101) % 12000);
  for (int tries = 0; tries < 200; ++tries, p = 20000 + (p - 20000 + 37) % 12000)
    if (bindable(p) && bindable(p + 1) && bindable(p + 2) && bindable(p + 3)) return p;
  return p;
}

std::string patched_config(const std::string& name, const std::string& dir, const std::map<std::string, std::string>& set) {
  const fs::path src = fs::path(name).is_absolute() ? fs::path(name) : fs::path(DSAA_DEPLOY_DIR) / "config" / (name + ".yaml");
  YAML::Node root = YAML::LoadFile(src.string());
  // Resolve the QoS file against the original location.
  if (root["dds"] && root["dds"]["qos_file"]) {
    const fs::path q = root["dds"]["qos_file"].as<std::string>();
    if (q.is_relative()) root["dds"]["qos_file"] = (src.parent_path() / q).lexically_normal().string();
  }
  for (const auto& [key, value] : set) {
    std::vector<std::string> parts;
    std::stringstream ss(key);
    for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
    std::vector<YAML::Node> chain{root};
    for (size_t i = 0; i + 1 < parts.size(); ++i) {
      YAML::Node next = chain.back()[parts[i]];
      chain.push_back(next);
    }
    chain.back()[parts.back()] = YAML::Load(value);
  }
  const fs::path out = fs::path(dir) / src.filename();
  std::ofstream(out) << root;
  return out.string();
}

void pace_service_start() {
  static std::mutex m;
  static std::chrono::steady_clock::time_point last{};
  std::lock_guard<std::mutex> l(m);
  if (runtime::security_from_env("").enabled) std::this_thread::sleep_until(last + std::chrono::milliseconds(400));
  last = std::chrono::steady_clock::now();
}

runtime::ChildProcess start_service(const std::string& binary, const std::string& config, int domain, const std::string& dir,
                                    const std::string& name) {
  const std::string n = name.empty() ? binary : name;
  std::vector<std::string> argv = {std::string(DSAA_BIN_DIR) + "/" + binary, "--config", config, "--domain",
                                   std::to_string(domain), "--name", n};
  pace_service_start();
  return runtime::ChildProcess::spawn(argv, dir + "/" + n + ".log");
}

std::string batch_config(const std::string& dir, const std::map<std::string, std::string>& sources) {
  const std::string deploy_cfg = std::string(DSAA_DEPLOY_DIR) + "/config/";
  std::map<std::string, std::string> set;
  for (const auto& s : YAML::LoadFile(deploy_cfg + "batch.yaml")["sources"]) {
    const std::string name = s.first.as<std::string>();
    const auto it = sources.find(name);
    set["sources." + name] = it != sources.end() ? it->second : deploy_cfg + s.second.as<std::string>();
  }
  for (const auto& [name, file] : sources)
    if (!set.count("sources." + name)) throw std::runtime_error("batch.yaml has no source " + name);
  return patched_config("batch", dir, set);
}

std::string chase_encounter(const std::string& dir, double duration_s, double intruder_east_m, double intruder_speed_mps) {
  const std::string name = "chase" + fmt_number(duration_s);
  const std::string enc = dir + "/" + name + ".yaml";
  std::ofstream(enc) << "encounter:\n"
                        "  name: " << name << "\n  duration_s: " << fmt_number(duration_s) << "\n"
                        "  origin: {lat_deg: 41.03, lon_deg: 13.94, alt_m: 0}\n  ground_alt_m: 0\n"
                        "  sun: {azimuth_deg: 200, elevation_deg: 40}\n"
                        "  ownship:\n    name: FLARE\n    type: vla\n"
                        "    initial: {north_m: 0, east_m: 0, alt_m: 1000, speed_mps: 40, heading_deg: 90, climb_rate_mps: 0}\n"
                        "  intruders:\n    - name: VLA\n      type: vla\n"
                        "      initial: {north_m: 15, east_m: " << fmt_number(intruder_east_m) << ", alt_m: 1015, speed_mps: "
                     << fmt_number(intruder_speed_mps) << ", heading_deg: 90}\n";
  return enc;
}

std::string main_topology(const std::string& dir, int domain, int port, const std::string& encounter,
                          const std::string& name,
                          const std::map<std::string, std::map<std::string, std::string>>& extra) {
  std::map<std::string, std::map<std::string, std::string>> set = {
      {"scenario", {{"scenario.encounter", encounter}, {"scenario.avoid_mode", "off"}, {"scenario.start_delay_s", "4.0"}}},
      {"radar_sim", {{"radar_sim.listen_port", std::to_string(port)}}},
      {"radar", {{"radar.port", std::to_string(port)}}},
      {"gcs_gateway",
       {{"gcs_gateway.link.bind_port", std::to_string(port + 1)},
        {"gcs_gateway.link.gcs_port", std::to_string(port + 2)},
        {"gcs_gateway.web.port", std::to_string(port + 3)},
        // no GCS here: the unsigned link, asked for explicitly
        {"gcs_gateway.link.signing_passphrase_file", "\"\""},
        {"gcs_gateway.link.require_signing", "false"}}},
      {"recorder", {{"recorder.path", dir + "/recording.db"}}}};
  {  // the copy is elsewhere: the avoidance's alerting config (relative to its file) made absolute
    const std::string deploy_cfg = std::string(DSAA_DEPLOY_DIR) + "/config/";
    const YAML::Node av = YAML::LoadFile(deploy_cfg + "avoidance.yaml")["avoidance"]["alerting_config"];
    if (av && !fs::path(av.as<std::string>()).is_absolute())
      set["avoidance"]["avoidance.alerting_config"] = deploy_cfg + av.as<std::string>();
  }
  for (const auto& [cfg, keys] : extra)
    for (const auto& [k, v] : keys) set[cfg][k] = v;
  YAML::Node root = YAML::LoadFile(std::string(DSAA_DEPLOY_DIR) + "/topologies/main.yaml");
  YAML::Node t = root["topology"];
  t["name"] = name;
  t["domain_id"] = domain;
  for (auto svc : t["services"]) {
    // Each service pointed at its patched config (the scene projector finds the cameras' configs
    // next to its own); the main job's `--set` overrides (its flight-test encounter, avoidance
    // advisory) give way to the test's patched configs.
    const std::string c = fs::path(svc["config"].as<std::string>()).stem().string();
    if (!fs::exists(std::string(DSAA_DEPLOY_DIR) + "/config/" + c + ".yaml"))
      throw std::runtime_error("main.yaml names a config that is not in deploy/config: " + c);
    const auto it = set.find(c);
    svc["config"] = patched_config(c, dir, it == set.end() ? std::map<std::string, std::string>{} : it->second);
    svc.remove("args");
  }
  const std::string topo = dir + "/topology.yaml";
  std::ofstream(topo) << root;
  return topo;
}

std::string tail(const std::string& path, int lines) {
  std::ifstream in(path);
  std::vector<std::string> v;
  for (std::string l; std::getline(in, l);) {
    v.push_back(l);
    if (static_cast<int>(v.size()) > lines) v.erase(v.begin());
  }
  std::string out;
  for (const auto& l : v) out += l + "\n";
  return out;
}

bool wait_until(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred();
}

HealthWatch::HealthWatch(runtime::Participant& p) {
  reader_ = p.reader<msg::HealthPubSubType>("dsaa/health", "health", [this](const msg::Health& h, const runtime::SampleMeta&) {
    std::lock_guard<std::mutex> l(m_);
    latest_[h.service().to_string()] = h;
  });
}

std::optional<msg::Health> HealthWatch::latest(const std::string& service) const {
  std::lock_guard<std::mutex> l(m_);
  const auto s = latest_.find(service);
  return s == latest_.end() ? std::nullopt : std::optional<msg::Health>(s->second);
}

long long HealthWatch::counter(const std::string& service, const std::string& name) const {
  const auto h = latest(service);
  if (!h) return -1;
  for (const auto& c : h->counters())
    if (c.name().to_string() == name) return static_cast<long long>(c.value());
  return -1;
}

}  // namespace dsaa::itest
