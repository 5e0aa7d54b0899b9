// Error logs that bad input cannot flood (issue 14: a 10 MB stream of radar sync words wrote
// 26,000 lines in 0.7 s). A token bucket lets `burst` lines through at once and `rate_hz` on
// average; what it holds back is counted by kind, and the next line let through (or flush())
// carries the counts, so nothing is lost from the log but the repetition. It only decides: the
// caller logs, with whatever logger it has. Time is injected (monotonic ns).
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "dsaa/core/token_bucket.hpp"

namespace dsaa::core {

class LogLimiter {
 public:
  /// `rate_hz` > 0 lines per second on average, `burst` >= 1 lines at once.
  LogLimiter(double rate_hz, double burst);

  /// One event of `kind` (a short stable name, e.g. a counter suffix) at `now_ns`. When it may
  /// be logged, returns what was held back since the previous logged event ("" when nothing,
  /// else e.g. "2621 more not logged in the last 0.7 s: header_checksum 2600, bad_magic 21");
  /// nullopt when this one is held back (and counted).
  std::optional<std::string> admit(int64_t now_ns, const std::string& kind);

  /// The summary of what was held back and not reported yet ("" when nothing), in the same
  /// form; resets the counts. Call it when a burst is over (a link closes, the service stops).
  std::string flush(int64_t now_ns);

  /// Events held back since the last summary.
  uint64_t held_back() const;

 private:
  std::string summary_locked(int64_t now_ns);

  mutable std::mutex m_;
  TokenBucket bucket_;
  std::optional<int64_t> first_held_ns_;    // first event held back since the last summary
  uint64_t held_ = 0;
  std::map<std::string, uint64_t> held_by_kind_;
};

}  // namespace dsaa::core
