// A topology: the list of services to start as separate processes, with their configs.
#pragma once

#include <string>
#include <vector>

namespace dsaa::launch {

struct ServiceSpec {
  std::string name;         // instance name (passed as --name)
  std::string binary;       // absolute path
  std::string config;       // absolute path
  std::vector<std::string> args;
  double start_after_s = 0; // delay after the previous service started
  bool ends_run = false;    // when this service exits with 0 the run is over
  bool required = true;     // its death is reported as a failure
  int nice = 0;             // scheduling niceness of the process and all its threads (-20..19)
  int realtime_priority = 0;  // 1..99: SCHED_FIFO at this priority (needs CAP_SYS_NICE); 0: normal
  int max_restarts = 0;     // a death (other than the ends_run service's clean exit) restarts it up to this often
  std::vector<int> cpus;    // CPU affinity (empty: every CPU); the units' CPUAffinity=
  bool stop_first = false;  // stopped (and waited for) before the others, while its peers are still up
  std::string nav_path;     // "can": started only on a host with AF_CAN; "dds": only on one without; "": always
};

struct Topology {
  std::string name;
  int domain_id = -1;       // <0: each config's own
  std::string log_dir;      // absolute
  double status_period_s = 2.0;
  double max_duration_s = 0;  // 0: no limit
  int dds_security = -1;    // dds_security: 1 on, 0 off, -1 not given (each service's own setting);
                            // the environment's DSAA_DDS_SECURITY wins (docs/security.md)
  std::vector<ServiceSpec> services;  // those this host starts
  std::vector<std::string> not_started;  // services of the other navigation path
  std::string nav_path;     // "navigation path: CAN (...)" / "navigation path: DDS (...)" / "" when no service says
};

/// Loads a topology YAML; paths are resolved relative to the file, binaries against `bin_dir`.
/// Throws config::ConfigError naming file, key and reason (also for a missing binary/config).
/// `af_can`: this host has AF_CAN sockets (services with nav_path "can" start, "dds" do not;
/// without, the reverse); `af_can_why` says why not (for the nav_path line).
Topology load_topology(const std::string& path, const std::string& bin_dir, const std::string& out_dir, bool af_can = false,
                       const std::string& af_can_why = "");

}  // namespace dsaa::launch
