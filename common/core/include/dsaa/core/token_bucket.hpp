// A token bucket: `burst` events at once, `rate_hz` on average. It refills with the time between
// calls and never on a clock step back. Time is injected (monotonic ns). Not thread-safe: the
// owner locks (LogLimiter does). Used by core::LogLimiter and the MAVLink uplink's command limit.
#pragma once

#include <cstdint>
#include <optional>

namespace dsaa::core {

class TokenBucket {
 public:
  /// rate_hz > 0 and burst >= 1, both finite (std::invalid_argument otherwise); starts full.
  TokenBucket(double rate_hz, double burst);
  /// Takes one token at now_ns: true when there was one.
  bool take(int64_t now_ns);

 private:
  double rate_hz_, burst_, tokens_;
  std::optional<int64_t> last_ns_;  // last refill
};

}  // namespace dsaa::core
