#include "dsaa/runtime/participant.hpp"

#include <arpa/inet.h>
#include <fastdds/rtps/transport/TCPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv6TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <ifaddrs.h>
#include <netinet/in.h>

#include <cerrno>
#include <cstring>

namespace dsaa::runtime {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
namespace rtps = eprosima::fastdds::rtps;

namespace {

/// IPv4 addresses of `interfaces`: each entry an interface name (all its IPv4 addresses) or an
/// IPv4 address, taken as it is. Fast DDS 2.9 whitelists take addresses only.
std::vector<std::string> interface_addresses(const std::vector<std::string>& interfaces) {
  std::vector<std::string> out;
  if (interfaces.empty()) return out;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) throw DdsError(std::string("dds.interfaces: cannot list the network interfaces: ") + std::strerror(errno));
  std::unique_ptr<ifaddrs, void (*)(ifaddrs*)> guard(list, freeifaddrs);
  for (const auto& entry : interfaces) {
    in_addr a{};
    if (inet_pton(AF_INET, entry.c_str(), &a) == 1) {
      out.push_back(entry);
      continue;
    }
    bool exists = false, has_ipv4 = false;
    for (const ifaddrs* i = list; i; i = i->ifa_next) {
      if (entry != i->ifa_name) continue;
      exists = true;
      if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET) continue;
      char buf[INET_ADDRSTRLEN] = {};
      inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(i->ifa_addr)->sin_addr, buf, sizeof buf);
      out.push_back(buf);
      has_ipv4 = true;
    }
    if (!exists) throw DdsError("dds.interfaces: no network interface '" + entry + "' on this host");
    if (!has_ipv4) throw DdsError("dds.interfaces: interface '" + entry + "' has no IPv4 address");
  }
  return out;
}

template <typename Descriptor>
bool whitelist_copy(std::shared_ptr<rtps::TransportDescriptorInterface>& d, const std::vector<std::string>& addresses) {
  auto typed = std::dynamic_pointer_cast<Descriptor>(d);
  if (!typed) return false;
  // A copy: the descriptor from the XML profile is shared by every participant of the process.
  auto copy = std::make_shared<Descriptor>(*typed);
  copy->interfaceWhiteList = addresses;
  d = copy;
  return true;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

/// Keeps the participant's traffic on the interfaces its profile (or `addresses`) lists: the
/// whitelist of every UDPv4/TCPv4 transport becomes `addresses` when given; Fast DDS's built-in
/// transports (UDP on every interface) and a socket transport without a whitelist are refused.
/// Returns where the traffic goes, for the log.
std::string bound_transports(DomainParticipantQos& qos, const std::vector<std::string>& addresses, const std::string& profile) {
  const std::string who = "participant profile '" + profile + "'";
  auto& t = qos.transport();
  if (t.use_builtin_transports)
    throw DdsError(who + " uses Fast DDS's built-in transports, which send on every network interface: list its "
                   "transports with useBuiltinTransports false (deploy/qos/dsaa_qos.xml)");
  std::string summary;
  bool whitelisted = false;
  for (auto& d : t.user_transports) {
    if (!addresses.empty())
      whitelisted |= whitelist_copy<rtps::UDPv4TransportDescriptor>(d, addresses) ||
                     whitelist_copy<rtps::TCPv4TransportDescriptor>(d, addresses);
    std::string kind = "SHM";
    if (std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(d)) kind = "UDPv4";
    else if (std::dynamic_pointer_cast<rtps::UDPv6TransportDescriptor>(d)) kind = "UDPv6";
    else if (std::dynamic_pointer_cast<rtps::TCPTransportDescriptor>(d)) kind = "TCP";
    else if (!std::dynamic_pointer_cast<rtps::SharedMemTransportDescriptor>(d)) kind = "custom";
    if (auto s = std::dynamic_pointer_cast<rtps::SocketTransportDescriptor>(d)) {
      if (s->interfaceWhiteList.empty())
        throw DdsError(who + " has a " + kind + " transport without an interface whitelist, which would send on every "
                       "network interface: name its interfaces in dds.interfaces (env DSAA_DDS_INTERFACES)");
      kind += " on " + join(s->interfaceWhiteList);
    }
    summary += (summary.empty() ? "" : ", ") + kind;
  }
  if (!addresses.empty() && !whitelisted)
    throw DdsError("dds.interfaces given, but " + who + " has no UDPv4 or TCPv4 transport to restrict to them");
  if (summary.empty()) throw DdsError(who + " lists no transport");
  return summary;
}

}  // namespace

std::string topic_counter_name(const std::string& topic) {
  std::string s = topic;
  if (s.rfind("dsaa/", 0) == 0) s = s.substr(5);
  for (auto& c : s)
    if (c == '/') c = '.';
  return s;
}

Participant::Participant(const std::string& name, int domain_id, const std::string& qos_file,
                         const std::string& participant_profile, const std::vector<std::string>& interfaces)
    : name_(name), domain_id_(domain_id) {
  auto* factory = DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(qos_file) != ReturnCode_t::RETCODE_OK)
    throw DdsError("cannot load QoS profiles from '" + qos_file + "'");
  // By name, never Fast DDS's "default participant QoS": until a first participant exists,
  // that is the library's own (built-in transports), not the file's default profile.
  const std::string profile = participant_profile.empty() ? kDefaultParticipantProfile : participant_profile;
  DomainParticipantQos pqos;
  if (factory->get_participant_qos_from_profile(profile, pqos) != ReturnCode_t::RETCODE_OK)
    throw DdsError("participant QoS profile '" + profile + "' not found in '" + qos_file + "'");
  transports_ = bound_transports(pqos, interface_addresses(interfaces), profile);
  pqos.name(name);
  participant_ = factory->create_participant(domain_id, pqos);
  if (!participant_) throw DdsError("cannot create DDS participant on domain " + std::to_string(domain_id));
  publisher_ = participant_->create_publisher(PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw DdsError("cannot create DDS publisher/subscriber");
}

Participant::~Participant() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

Topic* Participant::topic_for(const std::string& topic, TypeSupport type) {
  std::lock_guard<std::mutex> l(m_);
  auto it = topics_.find(topic);
  if (it != topics_.end()) {
    if (it->second->get_type_name() != type.get_type_name())
      throw DdsError("topic '" + topic + "' already used with type " + it->second->get_type_name());
    return it->second;
  }
  if (participant_->find_type(type.get_type_name()).empty() && type.register_type(participant_) != ReturnCode_t::RETCODE_OK)
    throw DdsError("cannot register type " + type.get_type_name());
  Topic* t = participant_->create_topic(topic, type.get_type_name(), TOPIC_QOS_DEFAULT);
  if (!t) throw DdsError("cannot create topic '" + topic + "'");
  topics_[topic] = t;
  return t;
}

}  // namespace dsaa::runtime
