// Network namespaces for multi-process tests: the "boxes" of a deployment on one machine, and
// the closed room a whole topology runs in so that nothing it sends can reach a real network.
// Needs root (CAP_NET_ADMIN); tests skip without it.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace dsaa::itest {

/// Runs `cmd` with /bin/sh; returns its exit code (stdout and stderr discarded).
int sh(const std::string& cmd);
/// Runs `cmd` with /bin/sh and returns its stdout (throws std::runtime_error when it fails).
std::string sh_output(const std::string& cmd);

/// A network namespace owned by the test: created with its loopback up, deleted (with every
/// interface in it) by the destructor.
class NetNamespace {
 public:
  /// Creates namespace `name`; throws std::runtime_error naming the command that failed.
  explicit NetNamespace(std::string name);
  ~NetNamespace();
  NetNamespace(const NetNamespace&) = delete;
  NetNamespace& operator=(const NetNamespace&) = delete;

  const std::string& name() const { return name_; }
  /// `argv` run inside the namespace (for runtime::ChildProcess::spawn).
  std::vector<std::string> exec(const std::vector<std::string>& argv) const;
  /// Adds IPv4 addresses 127.0.0.<first>.. (count of them) to the namespace's loopback, as
  /// services/scene_projector/setup_loopback.sh does on the host (the simulated GigE cameras).
  void add_loopback_addresses(int first, int count) const;

 private:
  std::string name_;
};

/// One end of a veth pair: its namespace, device name (at most 15 characters) and IPv4 address
/// with prefix ("10.213.7.1/24").
struct VethEnd {
  const NetNamespace* ns;
  std::string device;
  std::string address;
};
/// Joins two namespaces with a veth pair, IPv6 disabled on both ends (no router solicitations,
/// no duplicate-address probes), both ends up and multicast-capable with a multicast route.
void link_namespaces(const VethEnd& a, const VethEnd& b);

/// Packet counters of one interface (/sys/class/net/<dev>/statistics).
struct InterfaceCounters {
  uint64_t tx_packets = 0, rx_packets = 0, tx_bytes = 0, rx_bytes = 0;
};
/// Counters of every interface of `ns` except the loopback, by device name.
std::map<std::string, InterfaceCounters> non_loopback_counters(const NetNamespace& ns);

}  // namespace dsaa::itest
