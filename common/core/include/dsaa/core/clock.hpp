// Injected time (conventions: F Prime's time port). Libraries take a Clock or timestamps;
// only a service's main chooses the system, simulated or replay clock.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>

namespace dsaa::core {

/// A source of time in nanoseconds since the Unix epoch (or since scenario start for sims).
class Clock {
 public:
  virtual ~Clock() = default;
  virtual int64_t now_ns() const = 0;
};

/// Wall-clock time (CLOCK_REALTIME), the time every message's publish stamp uses.
class SystemClock final : public Clock {
 public:
  int64_t now_ns() const override;
};

/// Monotonic time (CLOCK_MONOTONIC) for measuring durations.
class MonotonicClock final : public Clock {
 public:
  int64_t now_ns() const override;
};

/// Time that advances only when told to: simulations and tests drive it.
class SimulatedClock final : public Clock {
 public:
  explicit SimulatedClock(int64_t start_ns = 0) : t_(start_ns) {}
  int64_t now_ns() const override { return t_.load(std::memory_order_acquire); }
  void set(int64_t t_ns) { t_.store(t_ns, std::memory_order_release); }
  void advance(int64_t dt_ns) { t_.fetch_add(dt_ns, std::memory_order_acq_rel); }

 private:
  std::atomic<int64_t> t_;
};

/// Replays recorded time against a reference clock: now = recorded_start + rate * (ref - ref_start).
/// Pausing freezes the replayed time; resuming continues from where it stopped.
class ReplayClock final : public Clock {
 public:
  ReplayClock(const Clock& reference, int64_t recorded_start_ns, double rate = 1.0);
  int64_t now_ns() const override;
  void set_rate(double rate);
  double rate() const;
  void pause();
  void resume();
  bool paused() const;
  /// Jumps to a recorded time.
  void seek(int64_t recorded_ns);

 private:
  const Clock& ref_;
  mutable std::mutex m_;
  int64_t anchor_recorded_ns_;
  int64_t anchor_ref_ns_;
  double rate_;
  bool paused_ = false;
};

}  // namespace dsaa::core
