#include "monitor.hpp"

#include "dsaa/runtime/msg_convert.hpp"

#include "dsaa_msgs/Avoid.h"
#include "dsaa_msgs/AvoidPubSubTypes.h"
#include "dsaa_msgs/Eo.h"
#include "dsaa_msgs/EoPubSubTypes.h"
#include "dsaa_msgs/Health.h"
#include "dsaa_msgs/HealthPubSubTypes.h"
#include "dsaa_msgs/Sim.h"
#include "dsaa_msgs/SimPubSubTypes.h"
#include "dsaa_msgs/Tracks.h"
#include "dsaa_msgs/TracksPubSubTypes.h"

namespace dsaa::launch {


Monitor::Monitor(runtime::Participant& p) {
  readers_.push_back(p.reader<msg::HealthPubSubType>("dsaa/health", "health", [this](const msg::Health& h, const runtime::SampleMeta& meta) {
    std::lock_guard<std::mutex> l(m_);
    auto& v = health_[h.service().to_string()];
    v.state = runtime::to_string(h.state());
    v.message = h.message().to_string();
    v.cpu_percent = h.cpu_percent();
    v.rss_mb = static_cast<double>(h.rss_bytes()) / (1024.0 * 1024.0);
    v.max_rss_mb = std::max(v.max_rss_mb, v.rss_mb);
    v.cpu_sum += h.cpu_percent();
    ++v.samples;
    v.last_ns = meta.reception_timestamp_ns;
    v.errors.clear();
    for (const auto& c : h.counters())
      if (c.name().to_string().rfind("err.", 0) == 0 && c.value() > 0) v.errors.emplace_back(c.name().to_string(), c.value());
  }));
  readers_.push_back(p.reader<msg::SimStatusPubSubType>("dsaa/sim/status", "latched", [this](const msg::SimStatus& s, const runtime::SampleMeta&) {
    std::lock_guard<std::mutex> l(m_);
    progress_.sim_time_s = s.sim_time_s();
    progress_.duration_s = s.duration_s();
    progress_.scenario = s.scenario().to_string();
    switch (s.state()) {
      case msg::SIM_STATE_LOADED: progress_.sim_state = "loaded"; break;
      case msg::SIM_STATE_RUNNING: progress_.sim_state = "running"; break;
      case msg::SIM_STATE_PAUSED: progress_.sim_state = "paused"; break;
      case msg::SIM_STATE_FINISHED: progress_.sim_state = "finished"; break;
    }
  }));
  readers_.push_back(p.reader<msg::TrackListPubSubType>("dsaa/tracks", "state_reliable", [this](const msg::TrackList& t, const runtime::SampleMeta&) {
    std::lock_guard<std::mutex> l(m_);
    progress_.tracks = static_cast<int>(t.tracks().size());
    progress_.firm = 0;
    for (const auto& k : t.tracks()) progress_.firm += k.status() == msg::TRACK_FIRM || k.status() == msg::TRACK_COASTING;
  }));
  readers_.push_back(p.reader<msg::EoRequestPubSubType>("dsaa/eo/requests", "event_reliable", [this](const msg::EoRequest& r, const runtime::SampleMeta&) {
    std::lock_guard<std::mutex> l(m_);
    ++progress_.eo_requests;
    request_pub_ns_[r.request_id()] = r.header().publish_time_ns();
    if (request_pub_ns_.size() > 1000) request_pub_ns_.erase(request_pub_ns_.begin());
  }));
  readers_.push_back(p.reader<msg::EoMeasurementPubSubType>("dsaa/eo/measurements", "event_reliable", [this](const msg::EoMeasurement& e, const runtime::SampleMeta&) {
    std::lock_guard<std::mutex> l(m_);
    ++progress_.eo_answers;
    progress_.eo_detected += e.status() == msg::EO_DETECTED;
    auto it = request_pub_ns_.find(e.request_id());
    if (it != request_pub_ns_.end()) {
      progress_.eo_latency_last_ms = static_cast<double>(e.header().publish_time_ns() - it->second) * 1e-6;
      progress_.eo_latency_max_ms = std::max(progress_.eo_latency_max_ms, progress_.eo_latency_last_ms);
    }
  }));
  readers_.push_back(p.reader<msg::ThreatListPubSubType>("dsaa/avoid/threats", "state_reliable", [this](const msg::ThreatList& t, const runtime::SampleMeta&) {
    std::lock_guard<std::mutex> l(m_);
    progress_.alert_level = t.max_alert_level();
    progress_.max_alert_level = std::max(progress_.max_alert_level, progress_.alert_level);
  }));
  readers_.push_back(p.reader<msg::ManeuverCommandPubSubType>("dsaa/avoid/command", "latched", [this](const msg::ManeuverCommand& c, const runtime::SampleMeta&) {
    std::lock_guard<std::mutex> l(m_);
    progress_.maneuver_active = c.active();
  }));
}

std::map<std::string, HealthView> Monitor::health() const {
  std::lock_guard<std::mutex> l(m_);
  return health_;
}

Progress Monitor::progress() const {
  std::lock_guard<std::mutex> l(m_);
  return progress_;
}

bool Monitor::finished() const {
  std::lock_guard<std::mutex> l(m_);
  return progress_.sim_state == "finished";
}

}  // namespace dsaa::launch
