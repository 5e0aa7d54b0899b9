#include "dsaa/testing/netns.hpp"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace dsaa::itest {

int sh(const std::string& cmd) {
  const int rc = std::system((cmd + " >/dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128;
}

std::string sh_output(const std::string& cmd) {
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run '" + cmd + "'");
  std::string out;
  std::array<char, 4096> buf{};
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int rc = pclose(p);
  if (!WIFEXITED(rc) || WEXITSTATUS(rc) != 0) throw std::runtime_error("'" + cmd + "' failed");
  return out;
}

namespace {
void must(const std::string& cmd) {
  if (sh(cmd) != 0) throw std::runtime_error("'" + cmd + "' failed");
}
}  // namespace

NetNamespace::NetNamespace(std::string name) : name_(std::move(name)) {
  must("ip netns add " + name_);
  try {
    must("ip -n " + name_ + " link set lo up");
  } catch (...) {
    sh("ip netns del " + name_);
    throw;
  }
}

NetNamespace::~NetNamespace() { sh("ip netns del " + name_); }

std::vector<std::string> NetNamespace::exec(const std::vector<std::string>& argv) const {
  std::vector<std::string> out = {"/usr/bin/env", "ip", "netns", "exec", name_};
  out.insert(out.end(), argv.begin(), argv.end());
  return out;
}

void NetNamespace::add_loopback_addresses(int first, int count) const {
  for (int i = 0; i < count; ++i) must("ip -n " + name_ + " addr add 127.0.0." + std::to_string(first + i) + "/8 dev lo");
}

void link_namespaces(const VethEnd& a, const VethEnd& b) {
  must("ip link add " + a.device + " type veth peer name " + b.device);
  for (const auto* e : {&a, &b}) {
    const std::string& ns = e->ns->name();
    must("ip link set " + e->device + " netns " + ns);
    must("ip netns exec " + ns + " sysctl -q -w net.ipv6.conf." + e->device + ".disable_ipv6=1");
    must("ip -n " + ns + " addr add " + e->address + " dev " + e->device);
    must("ip -n " + ns + " link set " + e->device + " up multicast on");
    must("ip -n " + ns + " route add 224.0.0.0/4 dev " + e->device);
  }
}

std::map<std::string, InterfaceCounters> non_loopback_counters(const NetNamespace& ns) {
  // `ip netns exec` mounts the namespace's own /sys, so /sys/class/net lists its interfaces.
  const std::string out = sh_output("ip netns exec " + ns.name() +
                                    " sh -c 'cd /sys/class/net && for d in *; do [ \"$d\" = lo ] && continue; s=$d/statistics;"
                                    " echo $d $(cat $s/tx_packets $s/rx_packets $s/tx_bytes $s/rx_bytes); done'");
  std::map<std::string, InterfaceCounters> m;
  std::istringstream in(out);
  std::string dev;
  InterfaceCounters c;
  while (in >> dev >> c.tx_packets >> c.rx_packets >> c.tx_bytes >> c.rx_bytes) m[dev] = c;
  return m;
}

}  // namespace dsaa::itest
