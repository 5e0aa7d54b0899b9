// The launcher's live view: every service's health heartbeat, plus the encounter's progress
// (simulated time, tracks, EO answers and their latency, alert level).
#pragma once

#include "dsaa/core/clock.hpp"

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "dsaa/runtime/participant.hpp"

namespace dsaa::launch {

struct HealthView {
  std::string state = "-";
  std::string message;
  double cpu_percent = 0;
  double rss_mb = 0;
  double max_rss_mb = 0;
  double cpu_sum = 0;
  int samples = 0;
  int64_t last_ns = 0;
  std::vector<std::pair<std::string, uint64_t>> errors;  // err.* counters
};

struct Progress {
  double sim_time_s = 0;
  double duration_s = 0;
  std::string sim_state = "-";
  std::string scenario;
  int tracks = 0, firm = 0;
  uint64_t eo_requests = 0, eo_answers = 0, eo_detected = 0;
  double eo_latency_last_ms = 0;
  double eo_latency_max_ms = 0;
  int alert_level = 0;
  int max_alert_level = 0;
  bool maneuver_active = false;
};

class Monitor {
 public:
  explicit Monitor(runtime::Participant& p);
  std::map<std::string, HealthView> health() const;
  Progress progress() const;
  bool finished() const;
  /// Now on the clock of HealthView::last_ns (the wall clock the participant stamps samples with).
  int64_t now_ns() const { return clock_.now_ns(); }

 private:
  core::SystemClock clock_;
  mutable std::mutex m_;
  std::map<std::string, HealthView> health_;
  Progress progress_;
  std::map<uint64_t, int64_t> request_pub_ns_;
  std::vector<std::shared_ptr<void>> readers_;
};

}  // namespace dsaa::launch
