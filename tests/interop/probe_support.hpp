// The Cyclone DDS probe (dsaa-cyclone-probe) as the interop tests drive it: its reader spec from
// the bus catalogue, its Cyclone configuration, its output.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dsaa/runtime/process.hpp"

namespace dsaa::itest {

/// CYCLONEDDS_URI for the probes: the loopback only, used with multicast (Cyclone joins and
/// advertises its multicast locators wherever multicast is allowed — its default on a real
/// interface), and a participant index (ParticipantIndex auto: separate discovery and data
/// unicast ports, what ROS 2's localhost set-up and Cyclone without multicast give). This is the
/// reader configuration that aborted Fast DDS 2.9.1 writers (docs/qos.md, "Foreign readers").
/// `lease_s` > 0: the participant's lease (Cyclone's default is 10 s).
std::string cyclone_loopback_uri(int lease_s = 0);

/// One line of a probe spec.
struct ProbeReader {
  std::string topic, type_name;
  bool reliable = true, transient_local = false;
  bool image = false;  // a camera image topic (the recorder keeps 1 in recorder.image_keep_every)
};
/// A reader per catalogue topic (services/recorder/include/dsaa/recorder/bus_types.hpp) with the
/// reliability and durability of its writers' profile in `qos_file`; images only if asked.
std::vector<ProbeReader> catalogue_readers(const std::string& qos_file, bool with_images);
/// Writes the spec file dsaa-cyclone-probe reads.
void write_probe_spec(const std::string& path, const std::vector<ProbeReader>& readers);

/// Argument vector for build/bin/dsaa-cyclone-probe (prefix it with a namespace's exec()).
std::vector<std::string> probe_argv(int domain, const std::string& spec, const std::string& out, const std::string& name,
                                    const std::vector<std::string>& extra = {});

struct ProbeSample {
  std::string topic, source;
  uint64_t seq = 0;
  int64_t publish_time_ns = 0, receive_ns = 0;
};
struct ProbeMatch {
  int64_t first_match_ns = 0;  // 0: never matched
  uint32_t max_writers = 0;
};
/// What one probe run received (its --out file).
struct ProbeOutput {
  int64_t start_ns = 0, stop_ns = 0;
  std::map<std::string, ProbeMatch> matched;  // by topic
  std::vector<ProbeSample> samples;
};
/// Reads a probe's --out file; throws std::runtime_error naming the file and line.
ProbeOutput read_probe_output(const std::string& path);

}  // namespace dsaa::itest
