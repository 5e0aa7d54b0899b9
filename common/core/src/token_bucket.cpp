#include "dsaa/core/token_bucket.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dsaa::core {

TokenBucket::TokenBucket(double rate_hz, double burst) : rate_hz_(rate_hz), burst_(burst), tokens_(burst) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw std::invalid_argument("token bucket: rate_hz must be > 0");
  if (!(burst >= 1) || !std::isfinite(burst)) throw std::invalid_argument("token bucket: burst must be >= 1");
}

bool TokenBucket::take(int64_t now_ns) {
  if (last_ns_ && now_ns > *last_ns_) tokens_ = std::min(burst_, tokens_ + 1e-9 * static_cast<double>(now_ns - *last_ns_) * rate_hz_);
  if (!last_ns_ || now_ns > *last_ns_) last_ns_ = now_ns;  // a clock step back never refills
  if (tokens_ < 1.0) return false;
  tokens_ -= 1.0;
  return true;
}

}  // namespace dsaa::core
