#include "topology.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "dsaa/config/config.hpp"

namespace dsaa::launch {

namespace fs = std::filesystem;

Topology load_topology(const std::string& path, const std::string& bin_dir, const std::string& out_dir, bool af_can,
                       const std::string& af_can_why) {
  const auto root = config::Config::load_file(path);
  const auto c = root.child("topology");
  c.check_keys({"name", "domain_id", "status_period_s", "max_duration_s", "dds_security", "services"});
  const fs::path here = fs::absolute(path).parent_path();
  Topology t;
  t.name = c.get<std::string>("name");
  t.domain_id = static_cast<int>(c.get_range("domain_id", -1, 232, -1));
  t.status_period_s = c.get_range("status_period_s", 0.2, 60, 2.0);
  t.max_duration_s = c.get_range("max_duration_s", 0, 86400, 0);
  if (c.has("dds_security")) t.dds_security = c.get<bool>("dds_security") ? 1 : 0;
  t.log_dir = (fs::absolute(out_dir) / "logs").lexically_normal().string();
  std::set<std::string> names;
  for (const auto& s : c.list("services")) {
    s.check_keys({"name", "binary", "config", "args", "start_after_s", "ends_run", "required", "nice", "realtime_priority",
                  "max_restarts", "stop_first", "nav_path", "cpus"});
    ServiceSpec spec;
    spec.name = s.get<std::string>("name");
    if (!names.insert(spec.name).second) s.fail("name", "duplicate service name '" + spec.name + "'");
    const std::string bin = s.get<std::string>("binary");
    spec.binary = fs::path(bin).is_absolute() ? bin : (fs::path(bin_dir) / bin).string();
    if (access(spec.binary.c_str(), X_OK) != 0) s.fail("binary", "'" + spec.binary + "' is not an executable (not built?)");
    spec.config = (here / s.get<std::string>("config")).lexically_normal().string();
    if (!fs::exists(spec.config)) s.fail("config", "'" + spec.config + "' does not exist");
    if (s.has("args"))
      for (std::size_t i = 0; i < s.node()["args"].size(); ++i) spec.args.push_back(s.node()["args"][i].as<std::string>());
    spec.start_after_s = s.get_range("start_after_s", 0, 600, 0);
    spec.ends_run = s.get<bool>("ends_run", false);
    spec.required = s.get<bool>("required", true);
    auto int_key = [&](const char* key, double lo, double hi) {
      const double v = s.get_range(key, lo, hi, 0);
      if (v != std::floor(v)) s.fail(key, "must be an integer");
      return static_cast<int>(v);
    };
    spec.nice = int_key("nice", -20, 19);
    spec.realtime_priority = int_key("realtime_priority", 0, 99);
    spec.max_restarts = int_key("max_restarts", 0, 100);
    spec.stop_first = s.get<bool>("stop_first", false);
    if (s.has("cpus")) {
      const auto cpus = s.get_numbers("cpus");
      for (std::size_t i = 0; i < cpus.size(); ++i) {
        if (cpus[i] < 0 || cpus[i] > 1023 || cpus[i] != std::floor(cpus[i]))
          s.fail("cpus", "entry " + std::to_string(i) + " is not a CPU number 0..1023");
        spec.cpus.push_back(static_cast<int>(cpus[i]));
      }
    }
    spec.nav_path = s.get_enum("nav_path", {"", "can", "dds"}, "");
    t.services.push_back(spec);
  }
  if (t.services.empty()) c.fail("services", "lists no service");
  // The navigation path: over CAN from the flight control computer where this host has
  // AF_CAN, else the DDS path of the navigation service (docs/can.md).
  std::vector<ServiceSpec> run;
  std::string on, off;
  for (auto& spec : t.services) {
    const bool start = spec.nav_path.empty() || (spec.nav_path == "can") == af_can;
    std::string& list = start ? on : off;
    if (!spec.nav_path.empty()) list += (list.empty() ? "" : ", ") + spec.name;
    if (start) run.push_back(std::move(spec));
    else t.not_started.push_back(spec.name);
  }
  t.services = std::move(run);
  if (!on.empty() || !off.empty()) {
    t.nav_path = std::string("navigation path: ") + (af_can ? "CAN (" : "DDS (") + on + "); ";
    t.nav_path += af_can ? "this host has AF_CAN" : "this host has no AF_CAN" + (af_can_why.empty() ? "" : " (" + af_can_why + ")");
    if (!off.empty()) t.nav_path += "; not started: " + off;
  }
  if (t.services.empty()) c.fail("services", "lists no service this host starts");
  return t;
}

}  // namespace dsaa::launch
