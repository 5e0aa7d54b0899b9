#include "dsaa/core/log_limiter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace dsaa::core {

LogLimiter::LogLimiter(double rate_hz, double burst) : bucket_(rate_hz, burst) {}

std::optional<std::string> LogLimiter::admit(int64_t now_ns, const std::string& kind) {
  std::lock_guard<std::mutex> l(m_);
  if (bucket_.take(now_ns)) return summary_locked(now_ns);
  if (held_ == 0) first_held_ns_ = now_ns;
  ++held_;
  ++held_by_kind_[kind];
  return std::nullopt;
}

std::string LogLimiter::flush(int64_t now_ns) {
  std::lock_guard<std::mutex> l(m_);
  return summary_locked(now_ns);
}

uint64_t LogLimiter::held_back() const {
  std::lock_guard<std::mutex> l(m_);
  return held_;
}

std::string LogLimiter::summary_locked(int64_t now_ns) {
  if (held_ == 0) return "";
  char span[32];
  std::snprintf(span, sizeof span, "%.1f", 1e-9 * static_cast<double>(std::max<int64_t>(0, now_ns - *first_held_ns_)));
  std::string s = std::to_string(held_) + " more not logged in the last " + span + " s:";
  bool first = true;
  for (const auto& [kind, n] : held_by_kind_) {
    s += (first ? " " : ", ") + kind + " " + std::to_string(n);
    first = false;
  }
  held_ = 0;
  held_by_kind_.clear();
  first_held_ns_.reset();
  return s;
}

}  // namespace dsaa::core
