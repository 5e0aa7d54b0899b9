// The shell every DSAA service runs in (conventions: Nav2's thin main).
//
//   int main(int argc, char** argv) {
//     return dsaa::runtime::run_service(argc, argv, "navigation", [](dsaa::runtime::Service& s) {
//       ... read s.config(), create readers/writers, then s.run_at(50.0, [&] { ... });
//     });
//   }
//
// Command line: --config FILE (required), --log-level LEVEL, --name NAME, --domain N.
// Config keys common to every service (docs/configuration.md):
//   service.name          instance name, also the health key and header.source (default: service)
//   dds.domain_id         DDS domain (default 0; env DSAA_DOMAIN_ID and --domain override)
//   dds.qos_file          Fast DDS XML profiles, relative to the config file
//                         (default deploy/qos/dsaa_qos.xml of the source tree, env DSAA_QOS_FILE)
//   dds.participant_profile  participant profile in that file (default "dsaa_participant";
//                         env DSAA_PARTICIPANT_PROFILE overrides, e.g. in containers)
//   dds.interfaces        network interfaces (names or IPv4 addresses) the profile's UDP
//                         transports may use (default: the profile's own whitelist; required by
//                         dsaa_participant_udp; env DSAA_DDS_INTERFACES, comma-separated, overrides)
//   dds.security          DDS Security on (default true; env DSAA_DDS_SECURITY on|off overrides;
//                         docs/security.md)
//   dds.identity          the identity it authenticates as (default: the service's kind, the
//                         run_service name: "camera" for every camera)
//   dds.security_dir      the material of scripts/dds_secrets.py, relative to the config file
//                         (default deploy/secrets/dds of the source tree; env DSAA_DDS_SECURITY_DIR)
//   health.period_s       heartbeat period (default 1.0)
//   log.level             trace|debug|info|warn|error (default info; --log-level overrides)
//   topics.<key>          topic names (each service documents its keys and defaults)
// Strict: service, health and log accept only the keys above, dds its seven; a top-level key or
// a topics key the service never reads (a misspelling, or a section of another service) ends
// the service with exit code 2 when it starts its loop (see check_config_read).
#pragma once

#include <spdlog/spdlog.h>

#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>
#include <thread>

#include "dsaa/config/config.hpp"
#include "dsaa/core/clock.hpp"
#include "dsaa/runtime/health.hpp"
#include "dsaa/runtime/participant.hpp"
#include "dsaa/runtime/process.hpp"

namespace dsaa::runtime {

struct Options {
  std::string config_path;
  std::string log_level;   // empty: from config
  std::string name;        // empty: from config or the default
  int domain_id = -1;      // <0: from config/env
  std::vector<std::string> overrides;  // --set KEY=VALUE, applied to the config in order
};

/// Parses the common command line; throws std::invalid_argument with a one-line reason.
Options parse_options(int argc, char** argv, const std::string& service);

/// How a process joins the bus: the `dds.*` keys above, then the environment over them
/// (DSAA_DOMAIN_ID, DSAA_PARTICIPANT_PROFILE, DSAA_DDS_INTERFACES, DSAA_DDS_SECURITY;
/// DSAA_QOS_FILE and DSAA_DDS_SECURITY_DIR when the config names no file). `dds` is the
/// config's `dds` section, if any; `resolve` makes its qos_file and security_dir absolute;
/// `identity` is the default dds.identity.
struct DdsSettings {
  int domain_id = 0;
  std::string qos_file;
  std::string profile = kDefaultParticipantProfile;
  std::vector<std::string> interfaces;
  DdsSecurity security;
};
DdsSettings dds_settings(const std::optional<config::Config>& dds,
                         const std::function<std::string(const std::string&)>& resolve = {},
                         const std::string& identity = "");

class Service {
 public:
  Service(const std::string& default_name, const Options& opts);
  ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  const std::string& name() const { return name_; }
  const config::Config& config() const { return config_; }
  spdlog::logger& log() { return *log_; }
  std::shared_ptr<spdlog::logger> logger() { return log_; }
  Participant& dds() { return *participant_; }
  Counters& counters() { return counters_; }
  const core::Clock& wall_clock() const { return wall_; }
  /// Resolves a path from the config relative to the config file's folder.
  std::string resolve_path(const std::string& p) const;

  /// Topic name from `topics.<key>` or the default.
  std::string topic(const std::string& key, const std::string& default_name) const;

  template <typename PubSubType>
  std::shared_ptr<Writer<typename PubSubType::type>> writer(const std::string& topic, const std::string& profile) {
    return participant_->writer<PubSubType>(topic, profile, &counters_);
  }
  template <typename PubSubType>
  std::shared_ptr<Reader<typename PubSubType::type>> reader(const std::string& topic, const std::string& profile,
                                                            typename Reader<typename PubSubType::type>::Callback cb) {
    auto r = participant_->reader<PubSubType>(topic, profile, std::move(cb), &counters_);
    r->set_error_handler([this](const std::string& t, const std::string& what) {
      log_->error("callback on '{}' failed: {}", t, what);
    });
    return r;
  }

  /// Health state and message (published with the next heartbeat, and at once on change).
  void set_state(State s, const std::string& message = "");
  State state() const;
  /// The message of the current state (set_state's second argument).
  std::string state_message() const;

  /// True once SIGINT/SIGTERM arrived or request_stop() was called.
  bool stopping() const { return stop_.load(); }
  void request_stop();
  /// Sleeps up to `seconds`, returning early (false) when stopping.
  bool sleep_for(double seconds);
  /// Runs `tick` at `rate_hz` (absolute schedule, no drift) until stopping.
  void run_at(double rate_hz, const std::function<void()>& tick);
  /// Blocks until stopping.
  void wait();

  /// Publishes a heartbeat now (also done every health.period_s by a background thread).
  void publish_health();

  /// Declares the service's work done and its outputs closed (the recorder calls it once its
  /// file is closed; run_service does when the body returns). From then on only DDS teardown
  /// remains, and an abort inside Fast DDS's participant teardown (a 2.9.1 race in the lease
  /// check of a peer that leaves at the same moment: docs/reliability.md) ends the process
  /// with status 0 and a notice on stderr instead of SIGABRT. Any abort before this call
  /// stays an abort.
  void outputs_complete();

  /// Throws config::ConfigError on the first top-level or `topics` key of the config that
  /// nothing has read (a misspelt key would otherwise silently keep its default). Runs once,
  /// by itself, the first time the thread that built the Service calls run_at, wait,
  /// sleep_for or set_state (the service has then read its config), or when the body
  /// returns; a key read only later (in a tick) must be read before. Other threads never run it.
  void check_config_read();

 private:
  void health_loop();
  void report_join();
  void watch_peers();

  std::string name_;
  config::Config config_;
  std::shared_ptr<spdlog::logger> log_;
  std::unique_ptr<Participant> participant_;
  Counters counters_;
  core::SystemClock wall_;
  std::atomic<bool> stop_{false};
  mutable std::mutex m_;
  std::condition_variable cv_;
  State state_ = State::Starting;
  std::string state_message_;
  double health_period_s_ = 1.0;
  std::shared_ptr<void> health_writer_;  // Writer<msg::Health>, type-erased to keep this header light
  std::thread health_thread_;
  std::thread::id owner_ = std::this_thread::get_id();
  std::atomic<bool> config_checked_{false};
  int64_t start_ns_ = 0;
  HealthRates health_rates_;  // CPU share and counter rates over windows of at least 0.5 s
  std::set<std::string> reported_stuck_;  // peers watch_peers() has warned about (health thread only)
};

/// Runs a service: parses options, installs SIGINT/SIGTERM handling, builds the Service and
/// calls `body`. Any exception before or during `body` ends the process with one line
/// "<name>: error: <reason>" on stderr and exit code 2; a clean stop returns 0 (also when
/// Fast DDS aborts in its teardown after the body returned: Service::outputs_complete).
int run_service(int argc, char** argv, const std::string& default_name, const std::function<void(Service&)>& body);

}  // namespace dsaa::runtime
