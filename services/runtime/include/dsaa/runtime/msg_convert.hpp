// Conversions between library types and the small shared IDL types, used by every service.
#pragma once

#include "dsaa/core/frames.hpp"
#include "dsaa_msgs/Header.h"
#include "dsaa_msgs/Health.h"

namespace dsaa::runtime {

inline msg::Vector3 to_msg(const core::Vec3& v) {
  msg::Vector3 o;
  o.x(v.x());
  o.y(v.y());
  o.z(v.z());
  return o;
}

inline msg::Vector3 to_msg(double x, double y, double z) { return to_msg(core::Vec3(x, y, z)); }

inline core::Vec3 from_msg(const msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }

inline const char* to_string(msg::ServiceState s) {
  switch (s) {
    case msg::SERVICE_STARTING: return "STARTING";
    case msg::SERVICE_RUNNING: return "RUNNING";
    case msg::SERVICE_DEGRADED: return "DEGRADED";
    case msg::SERVICE_ERROR: return "ERROR";
    case msg::SERVICE_STOPPING: return "STOPPING";
  }
  return "?";
}

}  // namespace dsaa::runtime
