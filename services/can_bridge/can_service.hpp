// What both CAN participants (can_bridge, fcc_sim) share: the link settings from the config,
// the receive thread that checks every frame and counts and logs each rejected one by reason,
// and the end-of-run summary. Header-only.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "dsaa/can/socket.hpp"
#include "dsaa/runtime/service.hpp"

namespace dsaa::canlink {

/// `<section>.interface`, `reconnect_s`, `filters: [{id, mask}]`, `error_frames`.
inline can::LinkOptions link_options(const config::Config& c, std::vector<can::Filter> default_filters) {
  can::LinkOptions o;
  o.interface = c.get<std::string>("interface", "can0");
  o.reconnect_s = c.get_range("reconnect_s", 0.01, 10, 0.2);
  o.error_frames = c.get<bool>("error_frames", true);
  o.filters = std::move(default_filters);
  if (c.has("filters")) {
    o.filters.clear();
    for (const auto& f : c.list("filters")) {
      f.check_keys({"id", "mask"});
      auto ident = [&](const char* key) {  // decimal or 0x hex, 11 bits
        const std::string v = f.get<std::string>(key);
        size_t used = 0;
        unsigned long x = 0;
        try {
          x = std::stoul(v, &used, 0);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != v.size() || x > 0x7FF) f.fail(key, "'" + v + "' is not an 11-bit identifier (0 .. 0x7FF)");
        return static_cast<uint32_t>(x);
      };
      o.filters.push_back({ident("id"), ident("mask")});
    }
  }
  return o;
}

/// The receive side: one thread reading the link, checking frames (FrameChecker), counting
/// rx.accepted / rx.lost / rx.reject.<reason> and logging each reject (the first `log_first`
/// of a reason, then every 100th). Accepted frames go to `on_frame` with their kernel time.
class Receiver {
 public:
  using OnFrame = std::function<void(const can::Decoded&, const can::RxFrame&)>;
  Receiver(runtime::Service& svc, can::CanLink& link, can::Node self, int log_first, OnFrame on_frame)
      : svc_(svc), link_(link), checker_(self), log_first_(log_first), on_frame_(std::move(on_frame)) {
    thread_ = std::thread([this] { loop(); });
  }
  ~Receiver() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  bool link_up() const { return up_; }
  /// "accepted N, lost L, rejected {reason: n, ...}, reconnects R".
  std::string summary() const {
    std::lock_guard<std::mutex> l(m_);
    std::string s = "accepted " + std::to_string(checker_.accepted()) + ", lost " + std::to_string(checker_.lost()) + ", rejected " +
                    std::to_string(checker_.rejected_total()) + " {";
    bool first = true;
    for (const auto& [r, n] : by_reason_) {
      s += (first ? "" : ", ") + r + ": " + std::to_string(n);
      first = false;
    }
    return s + "}, reconnects " + std::to_string(link_.reconnects());
  }
  uint64_t lost() const {
    std::lock_guard<std::mutex> l(m_);
    return checker_.lost();
  }

 private:
  void reject(const std::string& reason, const std::string& detail) {
    uint64_t n;
    {
      std::lock_guard<std::mutex> l(m_);
      n = ++by_reason_[reason];
    }
    svc_.counters().add("rx.reject." + reason);
    if (n <= static_cast<uint64_t>(log_first_) || n % 100 == 0)
      svc_.log().warn("CAN frame rejected ({}, #{}): {}", reason, n, detail);
  }

  void loop() {
    can::RxFrame r;
    while (!stop_ && !svc_.stopping()) {
      const auto rx = link_.receive(r, 100);
      if (rx == can::CanLink::Rx::kDown) {
        if (up_.exchange(false)) {
          svc_.counters().add("link.down");
          svc_.log().error("CAN link {} down: {}; reopening every {} s", link_.options().interface, link_.last_error(),
                           link_.options().reconnect_s);
        }
        svc_.counters().set("link.up", 0);
        continue;
      }
      if (!up_.exchange(true)) {
        svc_.counters().set("link.up", 1);
        svc_.log().info("CAN link {} up (reconnects {})", link_.options().interface, link_.reconnects());
      }
      if (rx != can::CanLink::Rx::kFrame) continue;
      if (r.error) {
        {
          std::lock_guard<std::mutex> l(m_);
          checker_.count_error_frame();
        }
        char b[96];
        std::snprintf(b, sizeof b, "error frame class 0x%08X%s", r.error_class, r.bus_off ? " (bus-off: closing, reconnecting)" : "");
        reject(r.bus_off ? "bus_off" : "error_frame", b);
        continue;
      }
      uint32_t lost = 0;
      can::Decoded d;
      {
        std::lock_guard<std::mutex> l(m_);
        d = checker_.check(r.frame, mono_.now_ns(), lost);
      }
      if (d.reject != can::Reject::kNone) {
        reject(can::to_string(d.reject), d.detail);
        continue;
      }
      svc_.counters().add("rx.accepted");
      if (lost) {
        svc_.counters().add("rx.lost", lost);
        svc_.log().warn("CAN {}: {} frame(s) lost before counter {}", d.def->name, lost, d.counter);
      }
      on_frame_(d, r);
    }
  }

  runtime::Service& svc_;
  can::CanLink& link_;
  mutable std::mutex m_;
  can::FrameChecker checker_;
  std::map<std::string, uint64_t> by_reason_;
  int log_first_;
  OnFrame on_frame_;
  core::MonotonicClock mono_;
  std::atomic<bool> stop_{false}, up_{false};
  std::thread thread_;
};

/// Sends frames, counting tx.frames and tx.error (logged once per distinct reason run).
class Sender {
 public:
  Sender(runtime::Service& svc, can::CanLink& link) : svc_(svc), link_(link) {}
  bool send(const can::Frame& f) {
    std::string err;
    if (link_.send(f, err)) {
      svc_.counters().add("tx.frames");
      ++sent_;
      last_err_.clear();
      return true;
    }
    svc_.counters().add("tx.error");
    if (err != last_err_) svc_.log().warn("CAN send of 0x{:03X} failed: {}", f.id, err);
    last_err_ = err;
    return false;
  }
  /// Counts an encode failure (a value the catalogue cannot carry), logged with its field.
  void encode_error(const std::string& what) {
    svc_.counters().add("tx.encode_error");
    if (what != last_encode_err_) svc_.log().warn("CAN frame not sent: {}", what);
    last_encode_err_ = what;
  }
  uint64_t sent() const { return sent_; }

 private:
  runtime::Service& svc_;
  can::CanLink& link_;
  std::string last_err_, last_encode_err_;
  uint64_t sent_ = 0;
};

}  // namespace dsaa::canlink
