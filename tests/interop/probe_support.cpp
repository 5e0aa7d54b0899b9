#include "probe_support.hpp"

#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "dsaa/recorder/bus_types.hpp"

namespace dsaa::itest {

std::string cyclone_loopback_uri(int lease_s) {
  // SocketReceiveBufferSize: a 1.2 MB visible image arrives as a burst of 64 kB fragments;
  // Cyclone's default buffer would drop some of it (best effort) on a loaded machine.
  const std::string lease = lease_s > 0 ? "<LeaseDuration>" + std::to_string(lease_s) + "s</LeaseDuration>" : "";
  return "<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces></General>"
         "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>" +
         lease + "</Discovery><Internal><SocketReceiveBufferSize min=\"4MiB\"/></Internal>";
}

std::vector<ProbeReader> catalogue_readers(const std::string& qos_file, bool with_images) {
  using eprosima::fastrtps::xmlparser::XMLP_ret;
  using eprosima::fastrtps::xmlparser::XMLProfileManager;
  if (XMLProfileManager::loadXMLFile(qos_file) != XMLP_ret::XML_OK)
    throw std::runtime_error("cannot load QoS profiles from '" + qos_file + "'");
  std::vector<ProbeReader> out;
  for (const auto& t : bus::catalogue()) {
    if (t.image && !with_images) continue;
    eprosima::fastrtps::PublisherAttributes a;
    if (XMLProfileManager::fillPublisherAttributes(t.system_profile, a) != XMLP_ret::XML_OK)
      throw std::runtime_error(qos_file + ": no data_writer profile '" + t.system_profile + "'");
    ProbeReader r;
    r.topic = t.default_name;
    r.type_name = t.type_name;
    r.reliable = a.qos.m_reliability.kind == eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
    r.transient_local = a.qos.m_durability.kind == eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS;
    r.image = t.image;
    out.push_back(r);
  }
  return out;
}

void write_probe_spec(const std::string& path, const std::vector<ProbeReader>& readers) {
  std::ofstream out(path);
  for (const auto& r : readers)
    out << r.topic << " " << r.type_name << " " << (r.reliable ? "reliable" : "best_effort") << " "
        << (r.transient_local ? "transient_local" : "volatile") << "\n";
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
}

std::vector<std::string> probe_argv(int domain, const std::string& spec, const std::string& out, const std::string& name,
                                    const std::vector<std::string>& extra) {
  std::vector<std::string> a = {std::string(DSAA_BIN_DIR) + "/dsaa-cyclone-probe", "--domain", std::to_string(domain),
                                "--spec", spec, "--out", out, "--name", name};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

ProbeOutput read_probe_output(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read probe output '" + path + "'");
  ProbeOutput o;
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    auto bad = [&] { return std::runtime_error(path + ":" + std::to_string(n) + ": malformed line '" + line + "'"); };
    try {
      if (f.size() == 2 && f[0] == "#start_ns") o.start_ns = std::stoll(f[1]);
      else if (f.size() == 2 && f[0] == "#stop_ns") o.stop_ns = std::stoll(f[1]);
      else if (f.size() == 4 && f[0] == "#matched") o.matched[f[1]] = {std::stoll(f[2]), static_cast<uint32_t>(std::stoul(f[3]))};
      else if (f.size() == 5) o.samples.push_back({f[0], f[1], std::stoull(f[2]), std::stoll(f[3]), std::stoll(f[4])});
      else throw bad();
    } catch (const std::logic_error&) {
      throw bad();
    }
  }
  return o;
}

}  // namespace dsaa::itest
