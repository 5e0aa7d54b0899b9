// systemd units from a topology: one service unit per entry and a target per box
// (docs/deployment.md, "The aircraft"). The topology says what the launcher does on the bench
// (priorities, restarts, stop order); the units say the same to systemd.
#pragma once

#include <map>
#include <string>

#include "topology.hpp"

namespace dsaa::launch {

struct UnitOptions {
  std::string box;         // the target: dsaa-<box>.target (e.g. "ip", "rtt")
  std::string prefix;      // install prefix: <prefix>/bin, <prefix>/deploy (absolute)
  std::string source_deploy;  // the deploy/ folder the topology's configs are in (mapped to <prefix>/deploy)
  std::string user = "dsaa";  // the account the services run as
};

/// File name -> content: dsaa-<box>-<service>.service for every service of `t` (in its order)
/// and dsaa-<box>.target wanting them all. Throws std::invalid_argument naming what is wrong
/// (a config outside `source_deploy`, a relative prefix, an empty box).
std::map<std::string, std::string> systemd_units(const Topology& t, const UnitOptions& o);

}  // namespace dsaa::launch
