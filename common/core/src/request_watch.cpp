#include "dsaa/core/request_watch.hpp"

#include <stdexcept>

namespace dsaa::core {

RequestWatch::RequestWatch(int64_t timeout_ns, std::size_t max_outstanding)
    : timeout_ns_(timeout_ns), max_outstanding_(max_outstanding) {
  if (timeout_ns <= 0) throw std::invalid_argument("RequestWatch: timeout must be > 0");
  if (max_outstanding < 1) throw std::invalid_argument("RequestWatch: max_outstanding must be >= 1");
}

void RequestWatch::requested(uint64_t id, int64_t now_ns) {
  if (first_since_answer_ns_ < 0) first_since_answer_ns_ = now_ns;
  if (!pending_.emplace(id, now_ns).second) return;  // a repeated id keeps its first time
  order_.emplace_back(id, now_ns);
  while (pending_.size() > max_outstanding_) {
    // Full: the oldest still pending counts as unanswered.
    const auto [old, t] = order_.front();
    order_.pop_front();
    if (pending_.erase(old)) ++unanswered_;
  }
}

void RequestWatch::answered(uint64_t id, int64_t now_ns) {
  (void)now_ns;
  first_since_answer_ns_ = -1;  // the peer is alive: later requests start a new wait
  ++answered_;
  pending_.erase(id);  // its entry in order_ is skipped when it comes up
}

std::size_t RequestWatch::expire(int64_t now_ns) {
  std::size_t n = 0;
  while (!order_.empty() && now_ns - order_.front().second >= timeout_ns_) {
    const auto [id, t] = order_.front();
    order_.pop_front();
    const auto it = pending_.find(id);
    if (it != pending_.end() && it->second == t) {
      pending_.erase(it);
      ++n;
    }
  }
  unanswered_ += n;
  return n;
}

bool RequestWatch::silent(int64_t now_ns) const {
  return first_since_answer_ns_ >= 0 && now_ns - first_since_answer_ns_ >= timeout_ns_;
}

}  // namespace dsaa::core
