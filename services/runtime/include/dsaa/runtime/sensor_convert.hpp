// The producers' messages of the sensor chain, one conversion each: a navigation solution as
// dsaa/nav/state (navigation), a radar scan as dsaa/radar/plots (radar), tracker reports as
// dsaa/tracks and the track status both ways (fusion, avoidance). The services call these, and
// so do the per-core parity tests that feed a service what its producer would send.
#pragma once

#include <cstdint>

#include "dsaa/radar/protocol.hpp"
#include "dsaa/sim/nav_errors.hpp"
#include "dsaa/tracking/tracker.hpp"
#include "dsaa_msgs/Navigation.h"
#include "dsaa_msgs/Radar.h"
#include "dsaa_msgs/Tracks.h"

namespace dsaa::runtime {

/// A navigation solution sampled at `sample_ns` from source `kind`, valid.
msg::NavState nav_state_to_msg(int64_t sample_ns, const sim::NavSolution& s, msg::NavSource kind);
/// Every plot of a scan; the header's sample time is the scan's end.
msg::RadarScan scan_to_msg(const radar::PlotBatch& b);

msg::TrackStatus to_msg(tracking::TrackStatus s);
tracking::TrackStatus from_msg(msg::TrackStatus s);
/// A tracker report: state and row-major 9x9 covariance, BRF figures, update times and counts.
msg::Track track_to_msg(const tracking::TrackReport& r);

}  // namespace dsaa::runtime
