// Child processes (launcher, multi-process tests) and this process's own resource use.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace dsaa::runtime {

/// A child process started with fork/exec, in its own process group. The destructor stops it
/// (SIGTERM, then SIGKILL after a grace period) so a test can never leak a process.
class ChildProcess {
 public:
  ChildProcess() = default;
  /// Starts `argv[0]` (a path) with arguments; stdout/stderr go to `log_path` when given
  /// (appended), otherwise they are inherited. `nice` (-20..19) and `realtime_priority` (0: the
  /// normal scheduler; 1..99: SCHED_FIFO at that priority, needs CAP_SYS_NICE, otherwise the
  /// child runs normally) are set in the child before exec, so every thread it creates inherits
  /// them; so is `cpus` (the CPU affinity; empty: every CPU; CPUs the machine lacks are ignored,
  /// with none of them there the child runs on every CPU). Throws std::runtime_error on failure.
  static ChildProcess spawn(const std::vector<std::string>& argv, const std::string& log_path = "",
                            const std::vector<std::string>& extra_env = {}, int nice = 0, int realtime_priority = 0,
                            const std::vector<int>& cpus = {});
  ChildProcess(ChildProcess&& o) noexcept;
  ChildProcess& operator=(ChildProcess&& o) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess();

  pid_t pid() const { return pid_; }
  bool started() const { return pid_ > 0; }
  /// True while the process has not exited (reaps it when it has).
  bool running();
  /// Exit code (or 128 + signal) once exited.
  std::optional<int> exit_code() const { return exit_code_; }
  /// Sends SIGTERM and waits up to `grace`; then SIGKILL. Returns the exit code.
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));
  /// Sends a signal to the process group.
  void signal(int sig);
  /// Waits up to `timeout` for exit; returns the exit code if it exited.
  std::optional<int> wait_for(std::chrono::milliseconds timeout);

 private:
  void reap(int status);
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

/// CPU and memory of a process, read from /proc.
struct ProcSample {
  double cpu_seconds = 0;   // [s] user + system
  uint64_t rss_bytes = 0;   // [bytes] resident set
  double wall_seconds = 0;  // [s] monotonic time of the sample
};
std::optional<ProcSample> sample_process(pid_t pid);
/// CPU share in percent of one core between two samples.
double cpu_percent(const ProcSample& a, const ProcSample& b);

/// The CPU share and counter rates a health sample reports, each over at least
/// `min_interval_s` of wall time: a sample published soon after the previous one (a state
/// change publishes at once) repeats the last figures instead of dividing one clock tick
/// (10 ms of CPU) or one count by a few milliseconds — which made a service at 1 % of a core
/// report 500 %.
class HealthRates {
 public:
  explicit HealthRates(double min_interval_s = 0.5) : min_interval_s_(min_interval_s) {}
  /// The baseline: the process sample and counter values at `t_s` (start of the service).
  void start(double t_s, const std::optional<ProcSample>& proc);
  /// Figures at `t_s` for this process sample and these counter values (name -> value; gauges
  /// get no rate and are not passed). Recomputed when `min_interval_s` has passed since the
  /// baseline, which then moves here; otherwise the last ones (a new counter: rate 0).
  void update(double t_s, const std::optional<ProcSample>& proc, const std::map<std::string, uint64_t>& counters);
  double cpu_percent() const { return cpu_percent_; }
  double rate_hz(const std::string& counter) const;

 private:
  double min_interval_s_;
  double base_t_s_ = 0;
  std::optional<ProcSample> base_proc_;
  std::map<std::string, uint64_t> base_values_;
  double cpu_percent_ = 0;
  std::map<std::string, double> rates_;
};

}  // namespace dsaa::runtime
