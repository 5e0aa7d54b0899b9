// radar — the tracking computer's end of the radar link: a TCP client that reconnects with
// exponential backoff, validates every frame of the radar plot protocol
// (docs/radar_protocol.md), counts and logs bad frames by reason, and publishes each scan
// on dsaa/radar/plots. Link state is in the health counters. README.md in this folder.
#include <algorithm>
#include <array>
#include <cmath>

#include "dsaa/core/clock.hpp"
#include "dsaa/core/log_limiter.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/radar/protocol.hpp"
#include "dsaa/radar/tcp.hpp"
#include "dsaa/runtime/sensor_convert.hpp"
#include "dsaa/runtime/service.hpp"
#include "dsaa_msgs/Radar.h"
#include "dsaa_msgs/RadarPubSubTypes.h"

using namespace dsaa;

namespace {

const char* to_string(radar::RadarState s) {
  switch (s) {
    case radar::RadarState::Initialising: return "initialising";
    case radar::RadarState::Standby: return "standby";
    case radar::RadarState::Scanning: return "scanning";
    case radar::RadarState::Fault: return "fault";
  }
  return "unknown";
}

struct LinkConfig {
  std::string host;
  uint16_t port;
  int connect_timeout_ms;
  double silence_timeout_s;  // no valid frame this long: DEGRADED (the link stays up)
  double link_timeout_s;     // ... and this long: link down, reconnect
  double backoff_initial_s, backoff_max_s, backoff_factor;
  double log_rate_hz, log_burst;
};

}  // namespace

int main(int argc, char** argv) {
  return runtime::run_service(argc, argv, "radar", [](runtime::Service& svc) {
    const auto c = svc.config().child("radar");
    c.check_keys({"host", "port", "connect_timeout_s", "silence_timeout_s", "link_timeout_s", "reconnect_initial_s", "reconnect_max_s",
                  "reconnect_factor", "log_rate_hz", "log_burst"});
    LinkConfig lc;
    lc.host = c.get<std::string>("host", "127.0.0.1");
    lc.port = static_cast<uint16_t>(c.get_range("port", 1, 65535, 47100));
    lc.connect_timeout_ms = static_cast<int>(1000 * c.get_range("connect_timeout_s", 0.01, 60, 1.0));
    lc.link_timeout_s = c.get_range("link_timeout_s", 0.1, 600, 3.0);
    lc.silence_timeout_s = c.get_range("silence_timeout_s", 0.05, lc.link_timeout_s, std::min(0.8, lc.link_timeout_s));
    lc.backoff_initial_s = c.get_range("reconnect_initial_s", 0.01, 60, 0.2);
    lc.backoff_max_s = c.get_range("reconnect_max_s", lc.backoff_initial_s, 600, 5.0);
    lc.backoff_factor = c.get_range("reconnect_factor", 1.0, 10.0, 2.0);
    lc.log_rate_hz = c.get_range("log_rate_hz", 0.01, 1000, 2);
    lc.log_burst = c.get_range("log_burst", 1, 1e6, 20);

    auto writer = svc.writer<msg::RadarScanPubSubType>(svc.topic("plots", "dsaa/radar/plots"), "scan");
    auto& ctr = svc.counters();
    ctr.set("link_up", 0);
    for (std::size_t k = 0; k < radar::kFrameErrorCount; ++k) {
      ctr.add(std::string("err.") + radar::to_string(static_cast<radar::FrameError>(k)), 0);
    }
    ctr.add("link.connects", 0);
    ctr.add("link.reconnects", 0);
    ctr.add("link.disconnects", 0);
    ctr.add("link.silences", 0);

    radar::Backoff backoff(lc.backoff_initial_s, lc.backoff_max_s, lc.backoff_factor);
    core::MonotonicClock mono;
    uint64_t errors_seen = 0;
    bool ever_connected = false;
    std::string down_reason = "not connected yet";
    svc.set_state(runtime::State::Degraded, "radar link down: " + down_reason);

    // Every bad frame is counted; the log gets log_burst lines at once and log_rate_hz on
    // average, each carrying the counts of what it held back (a flood of junk cannot flood it).
    core::LogLimiter limiter(lc.log_rate_hz, lc.log_burst);
    auto on_error = [&](const radar::DecodeError& e) {
      ctr.add(std::string("err.") + radar::to_string(e.kind));
      ++errors_seen;
      if (const auto held = limiter.admit(mono.now_ns(), radar::to_string(e.kind))) {
        svc.log().warn("bad radar frame ({}): {} [{} bytes dropped, {} bad frames so far]{}{}", radar::to_string(e.kind),
                       e.reason, e.bytes_skipped, errors_seen, held->empty() ? "" : "; ", *held);
      }
    };

    while (!svc.stopping()) {
      radar::TcpClient link;
      std::string err;
      if (!link.connect(lc.host, lc.port, lc.connect_timeout_ms, err)) {
        const double wait_s = backoff.next_delay_s();
        svc.log().debug("radar link: {}; retry in {:.2f} s", err, wait_s);
        ctr.add("link.connect_failures");
        if (svc.state() != runtime::State::Degraded) svc.set_state(runtime::State::Degraded, "radar link down: " + err);
        svc.sleep_for(wait_s);
        continue;
      }
      backoff.reset();
      ctr.add("link.connects");
      if (ever_connected) ctr.add("link.reconnects");
      ever_connected = true;
      ctr.set("link_up", 1);
      svc.set_state(runtime::State::Running, "radar link up " + lc.host + ":" + std::to_string(lc.port));
      svc.log().info("radar link up {}:{}", lc.host, lc.port);
      svc.publish_health();

      radar::StreamDecoder decoder;
      std::optional<uint32_t> last_seq;
      int64_t last_frame_ns = mono.now_ns();
      bool silent = false;        // DEGRADED for silence_timeout_s without a valid frame
      bool radar_fault = false;   // the last status reported a fault
      std::array<uint8_t, 65536> buf{};
      std::string why_down;
      while (!svc.stopping()) {
        const long n = link.read(buf.data(), buf.size(), 100, err);
        if (n < 0) {
          why_down = err;
          break;
        }
        if (n > 0) {
          ctr.add("in.tcp.bytes", static_cast<uint64_t>(n));
          decoder.feed(buf.data(), static_cast<std::size_t>(n));
        }
        for (int guard = 0; guard < 100000; ++guard) {
          auto r = decoder.next();
          if (!r) break;
          if (auto* e = std::get_if<radar::DecodeError>(&*r)) {
            on_error(*e);
            continue;
          }
          const auto& f = std::get<radar::Frame>(*r);
          last_frame_ns = mono.now_ns();
          if (silent) {
            silent = false;
            svc.log().info("radar link: frames again");
            if (!radar_fault) svc.set_state(runtime::State::Running, "radar link up, frames again");
          }
          ctr.add("in.tcp.frames");
          if (last_seq && f.sequence != *last_seq + 1) ctr.add("seq_gaps");
          last_seq = f.sequence;
          if (const auto* b = std::get_if<radar::PlotBatch>(&f.message)) {
            auto scan = runtime::scan_to_msg(*b);
            writer->publish(scan);
            ctr.add("plots", b->plots.size());
          } else {
            const auto& st = std::get<radar::Status>(f.message);
            ctr.add("in.tcp.status");
            ctr.set("radar_state", static_cast<uint64_t>(st.state));
            ctr.set("radar_fault_bits", st.fault_bits);
            const bool fault = st.state == radar::RadarState::Fault || st.fault_bits != 0;
            radar_fault = fault;
            if (fault && svc.state() == runtime::State::Running) {
              svc.set_state(runtime::State::Degraded, std::string("radar reports ") + to_string(st.state));
            } else if (!fault && svc.state() != runtime::State::Running) {
              svc.set_state(runtime::State::Running, "radar link up, radar " + std::string(to_string(st.state)));
            }
          }
        }
        const double quiet_s = core::ns_to_s(mono.now_ns() - last_frame_ns);
        if (!silent && quiet_s > lc.silence_timeout_s) {
          // Alive but silent (a stalled radar or link): said at once; the link is kept, as the
          // radar may only be late, until link_timeout_s.
          silent = true;
          ctr.add("link.silences");
          svc.log().warn("radar link silent: no valid frame for {:.2f} s", quiet_s);
          svc.set_state(runtime::State::Degraded, fmt::format("radar link silent: no valid frame for {:.2f} s", quiet_s));
          svc.publish_health();
        }
        if (quiet_s > lc.link_timeout_s) {
          why_down = "no valid frame for " + std::to_string(lc.link_timeout_s) + " s";
          break;
        }
      }
      if (auto e = decoder.finish()) on_error(*e);
      if (const std::string held = limiter.flush(mono.now_ns()); !held.empty()) svc.log().warn("bad radar frames: {}", held);
      link.close();
      ctr.set("link_up", 0);
      if (svc.stopping()) break;
      ctr.add("link.disconnects");
      svc.log().warn("radar link down: {}", why_down);
      svc.set_state(runtime::State::Degraded, "radar link down: " + why_down);
      svc.publish_health();
      svc.sleep_for(backoff.next_delay_s());
    }
  });
}
