// dsaa-launch — starts a topology (a YAML list of services and their configs) as separate
// processes, shows their health and the encounter's progress live, reports a service that
// died, and stops them all cleanly (SIGTERM to all, SIGKILL after a 20 s grace: a camera
// service releasing a GigE device that has already gone blocks in Aravis for ~12 s).
//
//   dsaa-launch --topology deploy/topologies/radar_chain.yaml [--out DIR] [--domain N]
//               [--bin DIR] [--duration S]
//
// Exit code: 0 when the run ended normally (the ends_run service finished, or SIGINT), 1 when
// a required service died beyond its max_restarts (a restarted death is reported, not a
// failure), 2 on a startup error. Writes DIR/health_summary.csv (per service:
// mean CPU %, peak RSS MB, final state) and each service's log under DIR/logs/.
// Its own participant (the monitor) takes the services' environment: DSAA_QOS_FILE,
// DSAA_PARTICIPANT_PROFILE, DSAA_DDS_INTERFACES (services/runtime/include/dsaa/runtime/service.hpp).
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "dsaa/runtime/process.hpp"
#include "dsaa/runtime/service.hpp"
#include "dsaa/can/socket.hpp"
#include "monitor.hpp"
#include "topology.hpp"
#include "systemd_units.hpp"

using namespace dsaa;
namespace fs = std::filesystem;

namespace {
volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

struct Running {
  launch::ServiceSpec spec;
  runtime::ChildProcess proc;
  std::vector<std::string> argv;
  bool reported = false;
  int restarts = 0;
  std::string died;  // DIED / KILLED when it died during the run and was not restarted
};

// What the table and health_summary.csv call a service: the process's fate first (a dead
// process's last heartbeat said RUNNING), then the heartbeat's age, then what it reported.
std::string service_state(Running& r, const launch::HealthView* h, int64_t now_ns) {
  if (!r.proc.running()) {
    const int code = r.proc.exit_code().value_or(-1);
    return code == 0 ? "EXITED" : code > 128 ? "KILLED" : "DIED";
  }
  if (!h) return "no-health";
  if (now_ns - h->last_ns > 3'000'000'000LL) return "SILENT";  // no heartbeat for 3 s
  return h->state;
}

void print_status(const launch::Topology& t, std::vector<Running>& procs, const launch::Monitor& mon, double wall_s) {
  const auto h = mon.health();
  const auto p = mon.progress();
  std::printf("\n[%7.1f s] %s  sim %s t=%.1f/%.1f s  tracks %d (firm %d)  EO req %llu ans %llu det %llu  EO latency last %.2f ms max %.2f ms  alert %d (max %d)%s\n",
              wall_s, t.name.c_str(), p.sim_state.c_str(), p.sim_time_s, p.duration_s, p.tracks, p.firm,
              static_cast<unsigned long long>(p.eo_requests), static_cast<unsigned long long>(p.eo_answers),
              static_cast<unsigned long long>(p.eo_detected), p.eo_latency_last_ms, p.eo_latency_max_ms, p.alert_level,
              p.max_alert_level, p.maneuver_active ? "  MANOEUVRE" : "");
  std::printf("  %-16s %-8s %-9s %6s %8s  %s\n", "service", "pid", "state", "cpu%", "rss MB", "notes");
  for (auto& r : procs) {
    auto it = h.find(r.spec.name);
    const bool alive = r.proc.running();
    std::string notes;
    if (!alive) {
      const int code = r.proc.exit_code().value_or(-1);
      notes = code > 128 ? "killed by signal " + std::to_string(code - 128) : "EXITED code " + std::to_string(code);
    }
    const std::string state = service_state(r, it == h.end() ? nullptr : &it->second, mon.now_ns());
    if (it != h.end()) {
      if (!it->second.message.empty()) notes += (notes.empty() ? "" : "; ") + it->second.message;
      for (const auto& [k, v] : it->second.errors) notes += (notes.empty() ? "" : "; ") + k + "=" + std::to_string(v);
      std::printf("  %-16s %-8d %-9s %6.1f %8.1f  %s\n", r.spec.name.c_str(), r.proc.pid(), state.c_str(),
                  it->second.cpu_percent, it->second.rss_mb, notes.c_str());
    } else {
      std::printf("  %-16s %-8d %-9s %6s %8s  %s\n", r.spec.name.c_str(), r.proc.pid(), state.c_str(), "-", "-", notes.c_str());
    }
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::string topo_path, out_dir = "out/run", bin_dir = DSAA_BIN_DIR, units_dir;
  launch::UnitOptions units;
  int domain = -1;
  double duration = 0;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto val = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--topology") topo_path = val();
      else if (a == "--out") out_dir = val();
      else if (a == "--bin") bin_dir = val();
      else if (a == "--domain") domain = std::stoi(val());
      else if (a == "--duration") duration = std::stod(val());
      else if (a == "--systemd") units_dir = val();
      else if (a == "--box") units.box = val();
      else if (a == "--prefix") units.prefix = val();
      else if (a == "--user") units.user = val();
      else if (a == "--help") {
        std::cout << "usage: dsaa-launch --topology FILE [--out DIR] [--domain N] [--bin DIR] [--duration S]\n"
                     "       dsaa-launch --topology FILE --systemd DIR --box NAME [--prefix /opt/dsaa] [--user dsaa]\n"
                     "         (writes the topology's systemd units and dsaa-NAME.target into DIR, starts nothing)\n";
        return 0;
      } else throw std::invalid_argument("unknown argument '" + a + "'");
    }
    if (topo_path.empty()) throw std::invalid_argument("--topology FILE is required");
  } catch (const std::exception& e) {
    std::cerr << "dsaa-launch: error: " << e.what() << "\n";
    return 2;
  }

  launch::Topology topo;
  try {
    std::string why;
    const bool af_can = can::af_can_available(&why);
    topo = launch::load_topology(topo_path, bin_dir, out_dir, af_can, why);
  } catch (const std::exception& e) {
    std::cerr << "dsaa-launch: error: " << e.what() << "\n";
    return 2;
  }
  if (domain >= 0) topo.domain_id = domain;
  if (!units_dir.empty()) {
    // The aircraft: the same topology as systemd units (docs/deployment.md, "The aircraft").
    try {
      if (units.prefix.empty()) units.prefix = "/opt/dsaa";
      // The configs a topology names live in the deploy/ folder above topologies/.
      units.source_deploy = fs::absolute(topo_path).parent_path().parent_path().string();
      const auto files = launch::systemd_units(topo, units);
      fs::create_directories(units_dir);
      for (const auto& [name, text] : files) {
        std::ofstream f(fs::path(units_dir) / name);
        f << text;
        if (!f) throw std::runtime_error("cannot write " + (fs::path(units_dir) / name).string());
      }
      std::printf("dsaa-launch: %zu units of topology '%s' in %s (dsaa-%s.target)\n", files.size(), topo.name.c_str(),
                  units_dir.c_str(), units.box.c_str());
      return 0;
    } catch (const std::exception& e) {
      std::cerr << "dsaa-launch: error: --systemd: " << e.what() << "\n";
      return 2;
    }
  }
  if (duration > 0) topo.max_duration_s = duration;
  const int dds_domain = topo.domain_id >= 0 ? topo.domain_id : 0;
  fs::create_directories(topo.log_dir);
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);

  // The topology's dds_security, unless the environment says (DSAA_DDS_SECURITY=off runs a
  // secured topology unsecured): the launcher's own participant and every service (they inherit
  // the environment) then follow it.
  if (topo.dds_security >= 0 && !std::getenv("DSAA_DDS_SECURITY")) setenv("DSAA_DDS_SECURITY", topo.dds_security ? "on" : "off", 1);
  std::unique_ptr<runtime::Participant> part;
  std::unique_ptr<launch::Monitor> mon;
  try {
    // The services' own settings from the environment (a container's profile and interfaces),
    // so the launcher hears their heartbeats on the transports they use.
    const runtime::DdsSettings dds = runtime::dds_settings(std::nullopt, {}, "launcher");
    part = std::make_unique<runtime::Participant>("dsaa-launch", dds_domain, dds.qos_file, dds.profile, dds.interfaces,
                                                  dds.security);
    mon = std::make_unique<launch::Monitor>(*part);
  } catch (const std::exception& e) {
    std::cerr << "dsaa-launch: error: " << e.what() << "\n";
    return 2;
  }

  std::printf("dsaa-launch: topology '%s', %zu services, domain %d (%s), logs in %s\n", topo.name.c_str(),
              topo.services.size(), dds_domain, part->security_summary().c_str(), topo.log_dir.c_str());
  if (part->security().enabled) {
    const auto& j = part->join_report();
    std::printf("dsaa-launch: DDS Security: joined in %.2f s, %d peer(s), %d rejoin(s)%s\n", j.join_s, j.peers, j.rejoins,
                j.complete ? "" : " (peers still unauthenticated)");
  }
  if (!topo.nav_path.empty()) std::printf("dsaa-launch: %s\n", topo.nav_path.c_str());
  std::vector<Running> procs;
  int rc = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  // Secured, a service starts once the one before it is heard (its heartbeat: it has passed its
  // join check, every peer authenticated), waiting at most 3 s: fewer handshakes at the same
  // moment, fewer of the pairs Fast DDS 2.9.1 leaves unauthenticated for good, which each
  // participant's join check then repairs by making itself anew (docs/security.md, "Start-up").
  const std::string* previous = nullptr;
  for (const auto& s : topo.services) {
    if (previous && part->security().enabled) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
      while (!g_stop && !mon->health().count(*previous) && std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (s.start_after_s > 0) std::this_thread::sleep_for(std::chrono::duration<double>(s.start_after_s));
    if (g_stop) break;
    previous = &s.name;
    std::vector<std::string> argv_s = {s.binary, "--config", s.config, "--name", s.name};
    if (topo.domain_id >= 0) {
      argv_s.push_back("--domain");
      argv_s.push_back(std::to_string(topo.domain_id));
    }
    argv_s.insert(argv_s.end(), s.args.begin(), s.args.end());
    try {
      Running r{s, runtime::ChildProcess::spawn(argv_s, topo.log_dir + "/" + s.name + ".log", {}, s.nice,
                                                s.realtime_priority, s.cpus),
                argv_s, false, 0, {}};
      std::string sched;
      if (s.nice != 0) sched += " nice " + std::to_string(s.nice);
      if (s.realtime_priority > 0) sched += " SCHED_FIFO " + std::to_string(s.realtime_priority) + " requested";
      if (!s.cpus.empty()) {
        sched += " cpus";
        for (int c : s.cpus) sched += " " + std::to_string(c);
      }
      std::printf("  started %-16s pid %d%s\n", s.name.c_str(), r.proc.pid(), sched.c_str());
      procs.push_back(std::move(r));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "dsaa-launch: cannot start %s: %s\n", s.name.c_str(), e.what());
      rc = 1;
      g_stop = 1;
    }
  }

  bool run_over = false;
  double next_status = 0;
  while (!g_stop && !run_over) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    for (auto& r : procs) {
      if (r.reported || r.proc.running()) continue;
      r.reported = true;
      const int code = r.proc.exit_code().value_or(-1);
      if (r.spec.ends_run && code == 0) {
        std::printf("dsaa-launch: %s finished: the run is over\n", r.spec.name.c_str());
        run_over = true;
      } else {
        r.died = code > 128 ? "KILLED" : "DIED";
        // Report the death with the last lines of its log, which hold its one-line reason.
        std::fprintf(stderr, "dsaa-launch: SERVICE DIED: %s (pid %d) exited with code %d; log %s/%s.log\n", r.spec.name.c_str(),
                     r.proc.pid(), code, topo.log_dir.c_str(), r.spec.name.c_str());
        std::ifstream log(topo.log_dir + "/" + r.spec.name + ".log");
        std::vector<std::string> lines;
        for (std::string line; std::getline(log, line);) {
          lines.push_back(line);
          if (lines.size() > 3) lines.erase(lines.begin());
        }
        for (const auto& l : lines) std::fprintf(stderr, "    | %s\n", l.c_str());
        if (r.restarts < r.spec.max_restarts) {
          // Restart policy (docker-compose's restart: on-failure): the new process logs to
          // <name>.restart<k>.log, the dead one's log stays as it was.
          ++r.restarts;
          const std::string log_path =
              topo.log_dir + "/" + r.spec.name + ".restart" + std::to_string(r.restarts) + ".log";
          try {
            r.proc = runtime::ChildProcess::spawn(r.argv, log_path, {}, r.spec.nice, r.spec.realtime_priority, r.spec.cpus);
            r.reported = false;
            r.died.clear();
            std::fprintf(stderr, "dsaa-launch: RESTARTED %s (%d of %d), pid %d, log %s\n", r.spec.name.c_str(),
                         r.restarts, r.spec.max_restarts, r.proc.pid(), log_path.c_str());
          } catch (const std::exception& e) {
            std::fprintf(stderr, "dsaa-launch: cannot restart %s: %s\n", r.spec.name.c_str(), e.what());
            if (r.spec.required) rc = 1;
          }
        } else if (r.spec.required) {
          rc = 1;
        }
      }
    }
    if (topo.max_duration_s > 0 && wall() > topo.max_duration_s) {
      std::printf("dsaa-launch: duration limit %.0f s reached\n", topo.max_duration_s);
      run_over = true;
    }
    if (wall() >= next_status) {
      print_status(topo, procs, *mon, wall());
      next_status = wall() + topo.status_period_s;
    }
  }
  print_status(topo, procs, *mon, wall());

  std::printf("dsaa-launch: stopping %zu services\n", procs.size());
  // Two waves: the stop_first services (the recorder) stop while every peer is still up, so
  // no peer leaves the domain during their own DDS teardown (Fast DDS 2.9.1 can abort a
  // participant whose remote peer is removed while its lease check runs: docs/reliability.md);
  // then the rest, in reverse start order, all signalled at once.
  for (const bool first : {true, false}) {
    for (auto it = procs.rbegin(); it != procs.rend(); ++it)
      if (it->spec.stop_first == first && !it->reported) it->proc.signal(SIGTERM);
    for (auto it = procs.rbegin(); it != procs.rend(); ++it) {
      if (it->reported || it->spec.stop_first != first) continue;
      const int code = it->proc.stop(std::chrono::milliseconds(20000));
      if (code != 0 && code != 128 + SIGTERM) {
        std::fprintf(stderr, "dsaa-launch: %s stopped with code %d\n", it->spec.name.c_str(), code);
        if (it->spec.required) rc = 1;
      }
    }
  }
  // Per-service resource summary (docs/performance.md quotes it).
  const auto h = mon->health();
  std::ofstream sum(fs::path(out_dir) / "health_summary.csv");
  sum << "service,samples,mean_cpu_percent,peak_rss_mb,last_state,restarts\n";
  for (auto& r : procs) {
    auto it = h.find(r.spec.name);
    // last_state: how it ended if it died during the run, else what it last reported.
    if (it == h.end()) {
      sum << r.spec.name << ",0,,,," << r.died << "," << r.restarts << "\n";
      continue;
    }
    sum << r.spec.name << "," << it->second.samples << "," << (it->second.samples ? it->second.cpu_sum / it->second.samples : 0.0) << ","
        << it->second.max_rss_mb << "," << (r.died.empty() ? it->second.state : r.died) << "," << r.restarts << "\n";
  }
  std::printf("dsaa-launch: %s (health summary %s/health_summary.csv)\n", rc == 0 ? "clean stop" : "FAILURES reported above",
              out_dir.c_str());
  return rc;
}
