// The bus catalogue as the recorder and dsaa-replay see it: every topic of docs/topics.md with
// its type, the QoS profile its publishers use and the recorder's reader profile; and the type
// registry mapping a type name to CDR serialize / deserialize through the generated type
// support. Only services include this (it knows dsaa_msgs and Fast DDS).
#pragma once

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "dsaa_msgs/Avoid.h"
#include "dsaa_msgs/AvoidPubSubTypes.h"
#include "dsaa_msgs/Camera.h"
#include "dsaa_msgs/CameraPubSubTypes.h"
#include "dsaa_msgs/Eo.h"
#include "dsaa_msgs/EoPubSubTypes.h"
#include "dsaa_msgs/Gcs.h"
#include "dsaa_msgs/GcsPubSubTypes.h"
#include "dsaa_msgs/Health.h"
#include "dsaa_msgs/HealthPubSubTypes.h"
#include "dsaa_msgs/Navigation.h"
#include "dsaa_msgs/NavigationPubSubTypes.h"
#include "dsaa_msgs/Radar.h"
#include "dsaa_msgs/RadarPubSubTypes.h"
#include "dsaa_msgs/Sim.h"
#include "dsaa_msgs/SimPubSubTypes.h"
#include "dsaa_msgs/Tracks.h"
#include "dsaa_msgs/TracksPubSubTypes.h"

namespace dsaa::bus {

/// One topic of the catalogue.
struct TopicSpec {
  std::string key;             // config key under topics.
  std::string default_name;    // docs/topics.md default
  std::string type_name;       // registered DDS type name, e.g. "dsaa::msg::SimTruth"
  std::string system_profile;  // data_writer profile of the system's publishers (replay uses it)
  std::string recorder_profile;  // recorder / recorder_latched / recorder_best_effort / recorder_image
  bool image = false;          // subject to image decimation
};

/// Every topic of docs/topics.md (camera topics for the four cameras, and the scene
/// projector's per-camera frame truth).
inline std::vector<TopicSpec> catalogue() {
  std::vector<TopicSpec> t = {
      {"truth", "dsaa/sim/truth", "dsaa::msg::SimTruth", "truth", "recorder"},
      {"sim_control", "dsaa/sim/control", "dsaa::msg::SimControl", "command", "recorder"},
      {"sim_status", "dsaa/sim/status", "dsaa::msg::SimStatus", "latched", "recorder_latched"},
      {"nav_state", "dsaa/nav/state", "dsaa::msg::NavState", "sensor_fast", "recorder_best_effort"},
      {"radar_plots", "dsaa/radar/plots", "dsaa::msg::RadarScan", "scan", "recorder"},
      {"eo_requests", "dsaa/eo/requests", "dsaa::msg::EoRequest", "event_reliable", "recorder"},
      {"eo_measurements", "dsaa/eo/measurements", "dsaa::msg::EoMeasurement", "event_reliable", "recorder"},
      {"eo_windows", "dsaa/eo/windows", "dsaa::msg::EoWindow", "image", "recorder_best_effort"},
      {"tracks", "dsaa/tracks", "dsaa::msg::TrackList", "state_reliable", "recorder"},
      {"threats", "dsaa/avoid/threats", "dsaa::msg::ThreatList", "state_reliable", "recorder"},
      {"command", "dsaa/avoid/command", "dsaa::msg::ManeuverCommand", "latched", "recorder_latched"},
      {"gcs_commands", "dsaa/gcs/commands", "dsaa::msg::GcsCommand", "command", "recorder"},
      {"health", "dsaa/health", "dsaa::msg::Health", "health", "recorder_latched"},
  };
  for (const std::string cam : {"pan", "color", "ir_left", "ir_right"}) {
    const bool ir = cam.rfind("ir_", 0) == 0;
    t.push_back({cam + "_image", "dsaa/camera/" + cam + "/image", ir ? "dsaa::msg::ImageThermal" : "dsaa::msg::ImageVisible",
                 "image", "recorder_image", true});
    t.push_back({cam + "_info", "dsaa/camera/" + cam + "/info", "dsaa::msg::CameraInfo", "latched", "recorder_latched"});
    t.push_back({cam + "_truth", "dsaa/sim/camera/" + cam + "/truth", "dsaa::msg::CameraFrameTruth", "event_reliable", "recorder"});
  }
  return t;
}

/// Header fields common to Header and ImageHeader.
struct HeaderFields {
  int64_t sample_time_ns = 0, publish_time_ns = 0;
  uint64_t seq = 0;
  std::string source;
};
inline HeaderFields header_fields(const msg::Header& h) {
  return {h.sample_time_ns(), h.publish_time_ns(), h.seq(), std::string(h.source().c_str())};
}
inline HeaderFields header_fields(const msg::ImageHeader& h) {
  const auto& s = h.source();
  return {h.sample_time_ns(), h.publish_time_ns(), h.seq(), std::string(s.data(), strnlen(s.data(), s.size()))};
}

/// CDR bytes of a sample through its generated type support.
template <typename PubSubType>
std::vector<uint8_t> serialize(PubSubType& type, const typename PubSubType::type& sample) {
  auto* p = const_cast<typename PubSubType::type*>(&sample);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(p)());
  if (!type.serialize(p, &payload)) throw std::runtime_error("cannot serialize a " + std::string(type.getName()));
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

/// Sample from CDR bytes; false when the bytes do not hold a valid sample of this type.
template <typename PubSubType>
bool deserialize(PubSubType& type, const std::vector<uint8_t>& bytes, typename PubSubType::type& out) {
  if (bytes.size() < 4) return false;  // not even an encapsulation header
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  try {
    return type.deserialize(&payload, &out);
  } catch (const std::exception&) {
    return false;
  }
}

/// A sample in an older layout of its type, where one exists; none by default.
template <typename PubSubType>
bool deserialize_older_layout(PubSubType&, const std::vector<uint8_t>&, typename PubSubType::type&) {
  return false;
}
/// The layout of catalogue version 1, before `ground_alt_m` was appended (the last field, 8 bytes
/// short): decoded with zero padding, ground 0 m, what every service used then.
template <typename PubSubType>
bool deserialize_without_ground(PubSubType& type, const std::vector<uint8_t>& bytes, typename PubSubType::type& m) {
  std::vector<uint8_t> padded(bytes);
  padded.resize(bytes.size() + 16, 0);  // up to 7 bytes of alignment, then the double
  return deserialize(type, padded, m);
}
inline bool deserialize_older_layout(msg::SimTruthPubSubType& type, const std::vector<uint8_t>& bytes, msg::SimTruth& m) {
  return deserialize_without_ground(type, bytes, m);
}
inline bool deserialize_older_layout(msg::NavStatePubSubType& type, const std::vector<uint8_t>& bytes, msg::NavState& m) {
  return deserialize_without_ground(type, bytes, m);
}
/// A recorded sample: this catalogue's layout, else an older one (docs/topics.md, "Versioning").
template <typename PubSubType>
bool deserialize_recorded(PubSubType& type, const std::vector<uint8_t>& bytes, typename PubSubType::type& out) {
  return deserialize(type, bytes, out) || deserialize_older_layout(type, bytes, out);
}

template <typename T>
struct Tag {
  using type = T;
};

/// Calls f(Tag<PubSubType>{}) for the type support registered under `type_name`; false if
/// the name is not a catalogue type.
template <typename F>
bool with_type(const std::string& type_name, F&& f) {
  using namespace dsaa::msg;
#define DSAA_BUS_TYPE(T)                          \
  if (type_name == "dsaa::msg::" #T) {            \
    f(Tag<T##PubSubType>{});                      \
    return true;                                  \
  }
  DSAA_BUS_TYPE(SimTruth)
  DSAA_BUS_TYPE(SimControl)
  DSAA_BUS_TYPE(SimStatus)
  DSAA_BUS_TYPE(NavState)
  DSAA_BUS_TYPE(RadarScan)
  DSAA_BUS_TYPE(EoRequest)
  DSAA_BUS_TYPE(EoMeasurement)
  DSAA_BUS_TYPE(EoWindow)
  DSAA_BUS_TYPE(TrackList)
  DSAA_BUS_TYPE(ThreatList)
  DSAA_BUS_TYPE(ManeuverCommand)
  DSAA_BUS_TYPE(GcsCommand)
  DSAA_BUS_TYPE(Health)
  DSAA_BUS_TYPE(ImageVisible)
  DSAA_BUS_TYPE(ImageThermal)
  DSAA_BUS_TYPE(CameraInfo)
  DSAA_BUS_TYPE(CameraFrameTruth)
#undef DSAA_BUS_TYPE
  return false;
}

}  // namespace dsaa::bus
