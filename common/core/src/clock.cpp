#include "dsaa/core/clock.hpp"

#include <stdexcept>
#include <time.h>

namespace dsaa::core {

namespace {
int64_t read_clock(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}
}  // namespace

int64_t SystemClock::now_ns() const { return read_clock(CLOCK_REALTIME); }
int64_t MonotonicClock::now_ns() const { return read_clock(CLOCK_MONOTONIC); }

ReplayClock::ReplayClock(const Clock& reference, int64_t recorded_start_ns, double rate)
    : ref_(reference), anchor_recorded_ns_(recorded_start_ns), anchor_ref_ns_(reference.now_ns()), rate_(rate) {
  if (!(rate > 0)) throw std::invalid_argument("ReplayClock: rate must be > 0");
}

int64_t ReplayClock::now_ns() const {
  std::lock_guard<std::mutex> l(m_);
  if (paused_) return anchor_recorded_ns_;
  return anchor_recorded_ns_ + static_cast<int64_t>(rate_ * static_cast<double>(ref_.now_ns() - anchor_ref_ns_));
}

void ReplayClock::set_rate(double rate) {
  if (!(rate > 0)) throw std::invalid_argument("ReplayClock: rate must be > 0");
  const int64_t now = now_ns();
  std::lock_guard<std::mutex> l(m_);
  anchor_recorded_ns_ = now;
  anchor_ref_ns_ = ref_.now_ns();
  rate_ = rate;
}

double ReplayClock::rate() const {
  std::lock_guard<std::mutex> l(m_);
  return rate_;
}

void ReplayClock::pause() {
  const int64_t now = now_ns();
  std::lock_guard<std::mutex> l(m_);
  anchor_recorded_ns_ = now;
  paused_ = true;
}

void ReplayClock::resume() {
  std::lock_guard<std::mutex> l(m_);
  if (!paused_) return;
  anchor_ref_ns_ = ref_.now_ns();
  paused_ = false;
}

bool ReplayClock::paused() const {
  std::lock_guard<std::mutex> l(m_);
  return paused_;
}

void ReplayClock::seek(int64_t recorded_ns) {
  std::lock_guard<std::mutex> l(m_);
  anchor_recorded_ns_ = recorded_ns;
  anchor_ref_ns_ = ref_.now_ns();
}

}  // namespace dsaa::core
