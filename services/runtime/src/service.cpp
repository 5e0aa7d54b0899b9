#include "dsaa/runtime/service.hpp"

#include <signal.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <chrono>
#include <filesystem>
#include <iostream>

#include "dsaa/runtime/process.hpp"
#include "dsaa_msgs/Health.h"
#include "dsaa_msgs/HealthPubSubTypes.h"

namespace dsaa::runtime {

namespace fs = std::filesystem;

namespace {
double monotonic_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

namespace {
Service* g_service = nullptr;

// The teardown net (Service::outputs_complete): armed once the service's outputs are complete.
// The handler only uses async-signal-safe calls (write, _exit).
std::atomic<bool> g_outputs_complete{false};
char g_teardown_notice[256] = "service: Fast DDS aborted during the participant teardown\n";
size_t g_teardown_notice_len = 0;

void on_abort(int sig) {
  if (g_outputs_complete.load()) {
    ssize_t ignored = ::write(STDERR_FILENO, g_teardown_notice, g_teardown_notice_len);
    (void)ignored;
    ::_exit(0);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

msg::ServiceState to_msg(State s) {
  switch (s) {
    case State::Starting: return msg::SERVICE_STARTING;
    case State::Running: return msg::SERVICE_RUNNING;
    case State::Degraded: return msg::SERVICE_DEGRADED;
    case State::Error: return msg::SERVICE_ERROR;
    case State::Stopping: return msg::SERVICE_STOPPING;
  }
  return msg::SERVICE_ERROR;
}

/// "eth1, 10.0.0.2" -> {"eth1", "10.0.0.2"} (DSAA_DDS_INTERFACES).
std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s + ",") {
    if (c == ',' || c == ' ') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  return out;
}
}  // namespace

DdsSettings dds_settings(const std::optional<config::Config>& dds, const std::function<std::string(const std::string&)>& resolve,
                         const std::string& identity) {
  DdsSettings s;
  const char* env_qos = std::getenv("DSAA_QOS_FILE");
  s.qos_file = env_qos ? env_qos : DSAA_DEFAULT_QOS_FILE;
  s.security = security_from_env(identity);
  // The environment's switch wins over the config's (as DSAA_DOMAIN_ID does over dds.domain_id).
  const bool env_switch = std::getenv("DSAA_DDS_SECURITY") != nullptr;
  if (dds) {
    dds->check_keys({"domain_id", "qos_file", "participant_profile", "interfaces", "security", "identity", "security_dir"});
    if (!env_switch) s.security.enabled = dds->get<bool>("security", false);  // off by default: docs/security.md "Start-up"
    s.security.identity = dds->get<std::string>("identity", s.security.identity);
    if (dds->has("security_dir")) {
      const auto d = dds->get<std::string>("security_dir");
      s.security.dir = resolve ? resolve(d) : d;
    }
    s.domain_id = static_cast<int>(dds->get_int("domain_id", 0, 232, 0));
    if (dds->has("qos_file")) {
      const auto q = dds->get<std::string>("qos_file");
      s.qos_file = resolve ? resolve(q) : q;
    }
    s.profile = dds->get<std::string>("participant_profile", s.profile);
    if (dds->has("interfaces")) s.interfaces = dds->get<std::vector<std::string>>("interfaces");
  }
  if (const char* env = std::getenv("DSAA_DOMAIN_ID")) {
    char* end = nullptr;
    const long v = std::strtol(env, &end, 10);
    if (!*env || *end || v < 0 || v > 232)
      throw std::invalid_argument(std::string("DSAA_DOMAIN_ID must be an integer in [0, 232] (got '") + env + "')");
    s.domain_id = static_cast<int>(v);
  }
  if (const char* env = std::getenv("DSAA_PARTICIPANT_PROFILE")) s.profile = env;  // deployments (compose)
  if (const char* env = std::getenv("DSAA_DDS_INTERFACES")) s.interfaces = split_list(env);
  return s;
}

Service::Service(const std::string& default_name, const Options& opts)
    : config_(config::Config::load_file(opts.config_path)) {
  config_.apply_overrides(opts.overrides);
  name_ = !opts.name.empty() ? opts.name : default_name;
  if (auto svc = config_.optional_child("service")) {
    svc->check_keys({"name"});
    const auto configured = svc->get<std::string>("name", name_);
    if (opts.name.empty()) name_ = configured;
  }
  if (name_.size() > 31) config_.fail("service.name", "must be at most 31 characters");

  std::string level = "info";
  if (auto l = config_.optional_child("log")) {
    l->check_keys({"level"});
    level = l->get_enum("level", {"trace", "debug", "info", "warn", "error", "off"}, "info");
  }
  if (!opts.log_level.empty()) level = opts.log_level;
  log_ = spdlog::stderr_color_mt(name_);
  log_->set_level(spdlog::level::from_str(level));
  log_->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");

  DdsSettings dds;
  try {  // a constructor that throws runs no destructor: the logger must not stay registered
    dds = dds_settings(config_.optional_child("dds"), [this](const std::string& p) { return resolve_path(p); }, default_name);
    if (opts.domain_id >= 0) dds.domain_id = opts.domain_id;
    if (auto h = config_.optional_child("health")) {
      h->check_keys({"period_s"});
      health_period_s_ = h->get_range("period_s", 0.05, 60, 1.0);
    }
    (void)config_.optional_child("topics");  // topics.<key> are read by topic(); must be a map

    participant_ = std::make_unique<Participant>(name_, dds.domain_id, dds.qos_file, dds.profile, dds.interfaces, dds.security);
    if (dds.security.enabled) {
      participant_->set_peer_handler([log = log_](const std::string& event, const PeerState& p) {
        log->debug("DDS peer '{}' {} ({}): {}", p.name, p.guid, p.subject.empty() ? "no identity" : p.subject, event);
      });
      report_join();
    }
    health_writer_ = participant_->writer<msg::HealthPubSubType>("dsaa/health", "health", nullptr);
  } catch (...) {
    health_writer_.reset();
    participant_.reset();
    spdlog::drop(name_);
    throw;
  }
  start_ns_ = wall_.now_ns();
  health_rates_.start(monotonic_s(), sample_process(getpid()));
  log_->info("started: pid {}, domain {}, qos '{}', profile '{}' ({}; {})", getpid(), dds.domain_id, dds.qos_file, dds.profile,
             participant_->transports(), participant_->security_summary());
  health_thread_ = std::thread([this] { health_loop(); });
}

Service::~Service() {
  config_checked_.store(true);  // never from a destructor
  request_stop();
  set_state(State::Stopping);
  if (health_thread_.joinable()) health_thread_.join();
  publish_health();
  health_writer_.reset();
  participant_.reset();
  log_->info("stopped");
  spdlog::drop(name_);
}

std::string Service::resolve_path(const std::string& p) const { return config_.resolve_path(p); }

void Service::report_join() {
  const JoinReport& j = participant_->join_report();
  counters_.add("dds.rejoins", static_cast<uint64_t>(j.rejoins));
  std::string stuck;
  for (const auto& s : j.stuck) stuck += (stuck.empty() ? "" : "; ") + s;
  if (j.rejoins > 0)
    log_->warn("DDS Security: participant made anew {} time(s): handshake never completed with {} (Fast DDS 2.9.1; "
               "docs/security.md, Start-up)", j.rejoins, stuck);
  if (!j.complete)
    log_->warn("DDS Security: joined with peers still unauthenticated after {:.1f} s and {} rejoin(s): {}", j.join_s, j.rejoins, stuck);
  log_->info("DDS Security: joined in {:.2f} s, {} peer(s) authenticated, {} rejoin(s)", j.join_s, j.peers, j.rejoins);
}

void Service::watch_peers() {
  // After the join check: a peer that discovered this participant later and never completed
  // its handshake (the newcomer's own join check makes it anew; this side only reports it).
  const auto stuck = participant_->unauthenticated_peers(Participant::kJoinStuckS * 2);
  counters_.set("dds.unauthenticated_peers", stuck.size());
  for (const auto& p : stuck)
    if (reported_stuck_.insert(p.guid).second)
      log_->warn("DDS Security: peer '{}' {} ({}) discovered {:.1f} s ago, still not authenticated", p.name, p.guid, p.subject,
                 monotonic_s() - p.discovered_s);
}

void Service::check_config_read() {
  // A service stopped during its setup may not have read everything: nothing to report then.
  if (std::this_thread::get_id() != owner_ || stopping() || config_checked_.exchange(true)) return;
  const std::string reader = "service " + name_;
  config_.check_all_read(reader);
  if (auto t = config_.optional_child("topics")) t->check_all_read(reader);
}

std::string Service::topic(const std::string& key, const std::string& default_name) const {
  if (auto t = config_.optional_child("topics")) return t->get<std::string>(key, default_name);
  return default_name;
}

void Service::set_state(State s, const std::string& message) {
  check_config_read();
  bool changed = false;
  {
    std::lock_guard<std::mutex> l(m_);
    changed = s != state_ || message != state_message_;
    state_ = s;
    state_message_ = message;
  }
  if (changed) {
    if (s == State::Running || s == State::Stopping || s == State::Starting)
      log_->info("state {}{}{}", to_string(s), message.empty() ? "" : ": ", message);
    else
      log_->warn("state {}{}{}", to_string(s), message.empty() ? "" : ": ", message);
    if (health_writer_) publish_health();
  }
}

State Service::state() const {
  std::lock_guard<std::mutex> l(m_);
  return state_;
}

std::string Service::state_message() const {
  std::lock_guard<std::mutex> l(m_);
  return state_message_;
}

void Service::outputs_complete() {
  if (g_outputs_complete.exchange(true)) return;
  log_->info("outputs complete: only DDS teardown remains");
}

void Service::request_stop() {
  stop_.store(true);
  cv_.notify_all();
}

bool Service::sleep_for(double seconds) {
  check_config_read();
  std::unique_lock<std::mutex> l(m_);
  return !cv_.wait_for(l, std::chrono::duration<double>(seconds), [this] { return stop_.load(); });
}

void Service::run_at(double rate_hz, const std::function<void()>& tick) {
  if (!(rate_hz > 0)) throw std::invalid_argument("run_at: rate must be > 0");
  check_config_read();
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
  auto next = std::chrono::steady_clock::now();
  while (!stopping()) {
    tick();
    next += period;
    const auto now = std::chrono::steady_clock::now();
    if (next < now - 10 * period) next = now;  // fell far behind (debugger, overload): do not burst
    std::unique_lock<std::mutex> l(m_);
    cv_.wait_until(l, next, [this] { return stop_.load(); });
  }
}

void Service::wait() {
  check_config_read();
  std::unique_lock<std::mutex> l(m_);
  cv_.wait(l, [this] { return stop_.load(); });
}

void Service::health_loop() {
  while (sleep_for(health_period_s_)) {
    if (participant_->security().enabled) watch_peers();
    publish_health();
  }
}

void Service::publish_health() {
  auto writer = std::static_pointer_cast<Writer<msg::Health>>(health_writer_);
  if (!writer) return;
  msg::Health h;
  const int64_t now = wall_.now_ns();
  h.header().sample_time_ns(now);
  h.service(name_);
  {
    std::lock_guard<std::mutex> l(m_);
    h.state(to_msg(state_));
    h.message(state_message_.substr(0, 127));
  }
  h.pid(static_cast<uint32_t>(getpid()));
  h.uptime_s(static_cast<double>(now - start_ns_) * 1e-9);
  const auto proc = sample_process(getpid());
  static std::mutex health_mutex;  // publish_health may run on the health thread and a caller
  std::lock_guard<std::mutex> hl(health_mutex);
  if (proc) h.rss_bytes(proc->rss_bytes);
  auto snap = counters_.snapshot();
  std::map<std::string, uint64_t> counted;
  for (const auto& e : snap)
    if (!e.gauge) counted[e.name] = e.value;
  health_rates_.update(monotonic_s(), proc, counted);
  h.cpu_percent(health_rates_.cpu_percent());
  std::vector<msg::Counter> out;
  for (const auto& e : snap) {
    if (out.size() >= 48) break;
    msg::Counter c;
    c.name(e.name.substr(0, 39));
    c.value(e.value);
    c.rate_hz(e.gauge ? 0.0 : health_rates_.rate_hz(e.name));
    out.push_back(c);
  }
  h.counters(out);
  writer->publish(h);
}

int run_service(int argc, char** argv, const std::string& default_name, const std::function<void(Service&)>& body) {
  std::string name = default_name;
  // Block SIGINT/SIGTERM in every thread (DDS threads inherit the mask); one thread waits for them.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGUSR2);  // internal wake-up of the signal thread at exit
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::atomic<bool> signalled{false};
  std::atomic<Service*> svc{nullptr};
  {
    const std::string notice = default_name +
                               ": notice: Fast DDS aborted in its participant teardown after the service had closed its outputs "
                               "(Fast DDS 2.9.1 lease-check race, docs/reliability.md); exit status 0\n";
    g_teardown_notice_len = std::min(notice.size(), sizeof(g_teardown_notice) - 1);
    std::memcpy(g_teardown_notice, notice.data(), g_teardown_notice_len);
    struct sigaction sa {};
    sa.sa_handler = on_abort;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGABRT, &sa, nullptr);
  }
  std::thread sig_thread([&] {
    int sig = 0;
    sigwait(&set, &sig);
    if (sig == SIGUSR2) return;
    signalled = true;
    if (auto* s = svc.load()) s->request_stop();
  });
  int rc = 0;
  try {
    const Options opts = parse_options(argc, argv, default_name);
    if (!opts.name.empty()) name = opts.name;
    Service service(default_name, opts);
    name = service.name();
    g_service = &service;
    svc = &service;
    if (signalled) service.request_stop();
    body(service);
    service.check_config_read();  // a body that ended by itself, without a loop
    service.request_stop();
    service.outputs_complete();
    g_service = nullptr;
    svc = nullptr;
  } catch (const std::exception& e) {
    std::cerr << name << ": error: " << e.what() << std::endl;
    rc = 2;
  }
  if (!signalled) pthread_kill(sig_thread.native_handle(), SIGUSR2);
  sig_thread.join();
  return rc;
}

}  // namespace dsaa::runtime
