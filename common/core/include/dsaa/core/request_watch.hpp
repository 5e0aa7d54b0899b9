// Requests that must be answered (issue 14: an EO crash went unnoticed by fusion: 259 requests,
// 50 answers, no warning). The requester records each request and each answer; a request not
// answered within the timeout is counted unanswered once and forgotten, and the peer is *silent*
// when requests have been waiting that long with no answer at all. Time is injected (monotonic
// ns); bounded memory (at most max_outstanding requests, the oldest counted unanswered first).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <unordered_map>

namespace dsaa::core {

class RequestWatch {
 public:
  /// timeout_ns > 0; max_outstanding >= 1.
  RequestWatch(int64_t timeout_ns, std::size_t max_outstanding = 4096);

  void requested(uint64_t id, int64_t now_ns);
  /// An answer to `id` (an unknown or expired id still proves the peer alive).
  void answered(uint64_t id, int64_t now_ns);
  /// Expires the requests older than the timeout; returns how many it counted unanswered now.
  std::size_t expire(int64_t now_ns);

  /// True when a request has waited the timeout with no answer of any kind since it was made
  /// (independent of expire()).
  bool silent(int64_t now_ns) const;
  std::size_t outstanding() const { return pending_.size(); }
  uint64_t unanswered() const { return unanswered_; }  // total counted so far
  uint64_t answered_count() const { return answered_; }

 private:
  const int64_t timeout_ns_;
  const std::size_t max_outstanding_;
  std::deque<std::pair<uint64_t, int64_t>> order_;  // (id, time) in request order
  std::unordered_map<uint64_t, int64_t> pending_;   // id -> request time
  int64_t first_since_answer_ns_ = -1;  // first request after the last answer (-1: none)
  uint64_t unanswered_ = 0, answered_ = 0;
};

}  // namespace dsaa::core
