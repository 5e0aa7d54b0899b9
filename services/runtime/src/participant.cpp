#include "dsaa/runtime/participant.hpp"

#include <arpa/inet.h>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/TCPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv6TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <ifaddrs.h>
#include <netinet/in.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>
#include <thread>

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

/// The DDS Security properties of `sec` (Fast DDS builtin plugins), after checking that every
/// file is there: a missing one is named, with how to make it.
void apply_security(DomainParticipantQos& qos, const DdsSecurity& sec) {
  namespace fs = std::filesystem;
  if (sec.identity.empty()) throw DdsError("DDS Security is on but no identity is given (dds.identity)");
  const fs::path dir(sec.dir), id = dir / sec.identity;
  auto file = [&](const fs::path& p) {
    if (!fs::is_regular_file(p))
      throw DdsError("DDS Security: " + p.string() + " is missing (identity '" + sec.identity +
                     "': is it in deploy/security/permissions.yaml? make the files with scripts/dds_secrets.py" +
                     (sec.dir.empty() ? "" : " --out " + sec.dir) + ", or set dds.security false)");
    return "file://" + fs::absolute(p).string();
  };
  auto& props = qos.properties().properties();
  auto set = [&](const std::string& k, const std::string& v) { props.emplace_back(k, v); };
  const std::string ca = file(dir / "ca.pem");
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", ca);
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(id / "cert.pem"));
  set("dds.sec.auth.builtin.PKI-DH.private_key", file(id / "key.pem"));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", ca);
  set("dds.sec.access.builtin.Access-Permissions.governance", file(dir / "governance.p7s"));
  set("dds.sec.access.builtin.Access-Permissions.permissions", file(id / "permissions.p7s"));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

/// Networks without multicast: the participant discovers through Fast DDS discovery servers
/// (`fast-discovery-server -i N -l IP -p PORT`) instead of SPDP multicast. `list` is
/// "IP:PORT;IP:PORT" (env DSAA_DISCOVERY_SERVERS), the position of an entry being its server id
/// (ROS_DISCOVERY_SERVER's syntax, parsed by Fast DDS's own `load_environment_server_info`); an
/// empty entry skips an id. Fast DDS would take a missing port as 11811 and resolve host names;
/// here every entry must be a literal IPv4:PORT, and a bad one stops the service naming it.
/// Returns the summary for the log.
std::string apply_discovery_servers(DomainParticipantQos& qos, const std::string& list) {
  namespace fr = eprosima::fastrtps::rtps;
  std::string summary;
  std::size_t start = 0;
  for (int id = 0; start <= list.size(); ++id) {
    const std::size_t end = std::min(list.find(';', start), list.size());
    const std::string entry = list.substr(start, end - start);
    start = end + 1;
    if (entry.empty()) continue;
    const auto colon = entry.rfind(':');
    in_addr a{};
    const std::string ip = entry.substr(0, colon == std::string::npos ? entry.size() : colon);
    const std::string port = colon == std::string::npos ? "" : entry.substr(colon + 1);
    char* rest = nullptr;
    const long p = port.empty() ? 0 : std::strtol(port.c_str(), &rest, 10);
    if (inet_pton(AF_INET, ip.c_str(), &a) != 1 || p <= 0 || p > 65535 || (rest && *rest))
      throw DdsError("DSAA_DISCOVERY_SERVERS: entry '" + entry + "' is not IPv4:PORT (e.g. 10.0.0.2:11811)");
    summary += (summary.empty() ? "" : ", ") + std::to_string(id) + "@" + entry;
  }
  if (summary.empty()) throw DdsError("DSAA_DISCOVERY_SERVERS is set but names no server (IP:PORT;IP:PORT)");
  auto& dc = qos.wire_protocol().builtin.discovery_config;
  if (!fr::load_environment_server_info(list, dc.m_DiscoveryServers))
    throw DdsError("DSAA_DISCOVERY_SERVERS: Fast DDS refused '" + list + "'");
  dc.discoveryProtocol = fr::DiscoveryProtocol_t::CLIENT;
  return "discovery servers " + summary;
}

}  // namespace

/// Follows the remote participants of the domain (discovery and, secured, authentication), so a
/// pair that discovered each other but whose handshake never completed can be seen
/// (docs/security.md, "Start-up").
class PeerWatch : public DomainParticipantListener {
 public:
  void on_participant_discovery(DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using D = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    const std::string guid = prefix(info.info.m_guid);
    PeerState copy;
    std::string event;
    {
      std::lock_guard<std::mutex> l(m_);
      if (info.status == D::DISCOVERED_PARTICIPANT) {
        PeerState& p = peers_[guid];
        p = PeerState{};
        p.guid = guid;
        p.name = info.info.m_participantName.to_string();
        for (const auto& prop : info.info.identity_token_.properties())
          if (prop.name() == "dds.cert.sn") p.subject = prop.value();
        p.discovered_s = now_s();
        // Authentication (or its refusal) and the remote's endpoints can come before the
        // discovery is reported to the user.
        auto early = early_auth_.find(guid);
        if (early != early_auth_.end()) {
          p.authenticated_s = early->second;
          early_auth_.erase(early);
        }
        p.refused = early_refused_.erase(guid) > 0;
        p.endpoints_seen = with_endpoints_.count(guid) > 0;
        copy = p;
        event = "discovered";
      } else if (info.status == D::REMOVED_PARTICIPANT || info.status == D::DROPPED_PARTICIPANT) {
        auto it = peers_.find(guid);
        if (it == peers_.end()) return;
        copy = it->second;
        peers_.erase(it);
        event = info.status == D::REMOVED_PARTICIPANT ? "removed" : "dropped";
      } else {
        return;
      }
    }
    notify(event, copy);
  }

  void onParticipantAuthentication(DomainParticipant*, eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    using A = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo;
    const std::string guid = prefix(info.guid);
    PeerState copy;
    {
      std::lock_guard<std::mutex> l(m_);
      auto it = peers_.find(guid);
      if (it == peers_.end()) {
        if (info.status == A::AUTHORIZED_PARTICIPANT) early_auth_[guid] = now_s();
        else early_refused_.insert(guid);
        return;
      }
      if (info.status == A::AUTHORIZED_PARTICIPANT) it->second.authenticated_s = now_s();
      else it->second.refused = true;
      copy = it->second;
    }
    notify(info.status == A::AUTHORIZED_PARTICIPANT ? "authenticated" : "refused", copy);
  }

  // A remote endpoint reaches us through the remote's (secured: encrypted) endpoint discovery,
  // which it sends only once it has authenticated us: proof that the pair works both ways.
  void on_subscriber_discovery(DomainParticipant*, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    endpoint_seen(info.info.guid());
  }
  void on_publisher_discovery(DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    endpoint_seen(info.info.guid());
  }

  std::vector<PeerState> peers() const {
    std::lock_guard<std::mutex> l(m_);
    std::vector<PeerState> out;
    for (const auto& [g, p] : peers_) out.push_back(p);
    return out;
  }
  void set_handler(std::function<void(const std::string&, const PeerState&)> f) {
    std::lock_guard<std::mutex> l(handler_m_);
    handler_ = std::move(f);
  }
  static double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

 private:
  static std::string prefix(const eprosima::fastrtps::rtps::GUID_t& g) {
    std::string s;
    char b[3];
    for (auto v : g.guidPrefix.value) {
      std::snprintf(b, sizeof b, "%02x", v);
      s += b;
    }
    return s;
  }
  void endpoint_seen(const eprosima::fastrtps::rtps::GUID_t& endpoint) {
    const std::string guid = prefix(endpoint);
    std::lock_guard<std::mutex> l(m_);
    with_endpoints_.insert(guid);
    auto it = peers_.find(guid);
    if (it != peers_.end()) it->second.endpoints_seen = true;
  }
  void notify(const std::string& event, const PeerState& p) {
    std::lock_guard<std::mutex> l(handler_m_);
    if (handler_) handler_(event, p);
  }
  mutable std::mutex m_;
  std::map<std::string, PeerState> peers_;
  std::map<std::string, double> early_auth_;
  std::set<std::string> early_refused_, with_endpoints_;
  std::mutex handler_m_;
  std::function<void(const std::string&, const PeerState&)> handler_;
};

bool parse_switch(const std::string& value, const std::string& what) {
  std::string v = value;
  std::transform(v.begin(), v.end(), v.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (v == "on" || v == "1" || v == "true" || v == "yes") return true;
  if (v == "off" || v == "0" || v == "false" || v == "no") return false;
  throw std::invalid_argument(what + " must be on or off (got '" + value + "')");
}

DdsSecurity security_from_env(const std::string& identity) {
  DdsSecurity s;
  s.enabled = false;  // off unless asked for (docs/security.md, "Start-up")
  s.identity = identity;
  if (const char* e = std::getenv("DSAA_DDS_SECURITY")) s.enabled = parse_switch(e, "DSAA_DDS_SECURITY");
  const char* dir = std::getenv("DSAA_DDS_SECURITY_DIR");
  s.dir = dir && *dir ? dir : DSAA_DEFAULT_SECURITY_DIR;
  return s;
}

std::string topic_counter_name(const std::string& topic) {
  std::string s = topic;
  if (s.rfind("dsaa/", 0) == 0) s = s.substr(5);
  for (auto& c : s)
    if (c == '/') c = '.';
  return s;
}

Participant::Participant(const std::string& name, int domain_id, const std::string& qos_file,
                         const std::string& participant_profile, const std::vector<std::string>& interfaces,
                         const DdsSecurity& security)
    : name_(name), domain_id_(domain_id), security_(security) {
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
  if (const char* ds = std::getenv("DSAA_DISCOVERY_SERVERS"); ds && *ds) transports_ += "; " + apply_discovery_servers(pqos, ds);
  pqos.name(name);
  if (security_.enabled) apply_security(pqos, security_);
  create_domain_participant(pqos);
  // DSAA_DDS_JOIN_CHECK=off: no join check (to reproduce the Fast DDS 2.9.1 start-up failure it
  // repairs: docs/security.md, "Start-up").
  const char* check = std::getenv("DSAA_DDS_JOIN_CHECK");
  if (security_.enabled && (!check || parse_switch(check, "DSAA_DDS_JOIN_CHECK"))) join_check(pqos);
  publisher_ = participant_->create_publisher(PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw DdsError("cannot create DDS publisher/subscriber");
  live_thread_ = std::thread([this] { liveliness_loop(); });
}

void Participant::create_domain_participant(const DomainParticipantQos& qos) {
  watch_ = std::make_unique<PeerWatch>();
  // The listener takes no status of the participant's entities (StatusMask::none()): it sees
  // only participant and endpoint discovery and authentication, which no mask filters.
  participant_ = DomainParticipantFactory::get_instance()->create_participant(domain_id_, qos, watch_.get(), StatusMask::none());
  if (!participant_)
    throw DdsError("cannot create DDS participant on domain " + std::to_string(domain_id_) +
                   (security_.enabled ? " (DDS Security refused identity '" + security_.identity + "' in " + security_.dir +
                                            ": certificate, key, governance or permissions not valid for this CA and domain? "
                                            "remake them with scripts/dds_secrets.py)"
                                      : ""));
}

JoinDecision join_decision(const std::vector<PeerState>& peers, double now, double created_s) {
  JoinDecision d;
  int waiting = 0;
  double progress = created_s;  // the last handshake that completed (or the creation)
  for (const auto& p : peers) {
    if (p.subject.empty() || p.refused) continue;
    if (p.authenticated()) {
      ++d.authenticated;
      progress = std::max(progress, p.authenticated_s);
      continue;
    }
    ++waiting;
    if (now - p.discovered_s >= Participant::kJoinStuckS) d.stuck.push_back(p);
  }
  // Stuck only when nothing moves: a participant short of CPU (a niced process on a busy box)
  // completes its handshakes one by one, and making it anew would throw that work away.
  if (now - progress < Participant::kJoinStuckS) d.stuck.clear();
  if (!d.stuck.empty()) d.kind = JoinDecision::Rejoin;
  else if (!waiting && now - created_s >= Participant::kJoinMinS) d.kind = JoinDecision::Done;
  return d;
}

void Participant::join_check(const DomainParticipantQos& qos) {
  const double t0 = PeerWatch::now_s();
  double created = t0;
  for (;;) {
    JoinDecision d;
    double now = t0;
    do {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      now = PeerWatch::now_s();
      d = join_decision(watch_->peers(), now, created);
    } while (d.kind == JoinDecision::Wait && now - t0 < kJoinMaxS);
    join_.join_s = now - t0;
    join_.peers = d.authenticated;
    if (d.kind == JoinDecision::Done) return;
    for (const auto& p : d.stuck) {
      char b[64];
      std::snprintf(b, sizeof b, " %.1f s unauthenticated", now - p.discovered_s);
      join_.stuck.push_back((p.name.empty() ? p.guid : p.name) + " (" + p.subject + ")" + b);
    }
    if (d.kind == JoinDecision::Wait || join_.rejoins >= kJoinMaxRejoins || now - t0 >= kJoinMaxS) {
      join_.complete = false;
      return;
    }
    // Made anew: a new GUID prefix, so every peer discovers a new participant and starts a new
    // handshake with it; the old one's announcement of its removal ends its pairs.
    ++join_.rejoins;
    participant_->set_listener(nullptr);
    DomainParticipantFactory::get_instance()->delete_participant(participant_);
    participant_ = nullptr;
    create_domain_participant(qos);
    created = PeerWatch::now_s();
  }
}

void Participant::add_live_writer(DataWriter* w) {
  // Only writers that offer MANUAL_BY_TOPIC liveliness with a lease are asserted: Fast DDS
  // tracks no other (asserting an AUTOMATIC writer with an infinite lease, the latched
  // profile's, fails with "Could not assert liveliness of writer", every period).
  const auto& lv = w->get_qos().liveliness();
  if (lv.kind != eprosima::fastdds::dds::MANUAL_BY_TOPIC_LIVELINESS_QOS || lv.lease_duration == eprosima::fastrtps::c_TimeInfinite)
    return;
  std::lock_guard<std::mutex> l(live_m_);
  live_writers_.push_back(w);
}

void Participant::remove_live_writer(DataWriter* w) {
  std::lock_guard<std::mutex> l(live_m_);
  live_writers_.erase(std::remove(live_writers_.begin(), live_writers_.end(), w), live_writers_.end());
}

void Participant::liveliness_loop() {
  std::unique_lock<std::mutex> l(live_m_);
  while (!live_cv_.wait_for(l, std::chrono::duration<double>(kLivelinessAssertPeriodS), [this] { return live_stop_; })) {
    // Writers whose profile offers MANUAL_BY_TOPIC liveliness (add_live_writer): a reliable
    // writer sends a liveliness heartbeat, a best-effort one is asserted by its samples (Fast
    // DDS has no heartbeat for it).
    for (DataWriter* w : live_writers_) w->assert_liveliness();
  }
}

Participant::~Participant() {
  {
    std::lock_guard<std::mutex> l(live_m_);
    live_stop_ = true;
  }
  live_cv_.notify_all();
  if (live_thread_.joinable()) live_thread_.join();
  if (!participant_) return;
  participant_->delete_contained_entities();
  participant_->set_listener(nullptr);
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

std::vector<PeerState> Participant::peers() const { return watch_->peers(); }

std::vector<PeerState> stuck_peers(const std::vector<PeerState>& peers, double now, double after_s) {
  std::vector<PeerState> out;
  for (const auto& p : peers) {
    if (p.subject.empty() || p.authenticated() || p.refused || now - p.discovered_s < after_s) continue;
    const bool superseded = std::any_of(peers.begin(), peers.end(), [&](const PeerState& q) {
      return q.guid != p.guid && q.name == p.name && q.subject == p.subject && q.authenticated() && q.discovered_s > p.discovered_s;
    });
    if (!superseded) out.push_back(p);
  }
  return out;
}

std::vector<PeerState> Participant::unauthenticated_peers(double after_s) const {
  if (!security_.enabled) return {};
  return stuck_peers(watch_->peers(), PeerWatch::now_s(), after_s);
}

void Participant::set_peer_handler(std::function<void(const std::string&, const PeerState&)> f) { watch_->set_handler(std::move(f)); }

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
  if (!t) throw DdsError("cannot create topic '" + topic + "'" + (security_.enabled ? " (" + refusal_hint("use") + ")" : ""));
  topics_[topic] = t;
  return t;
}

std::string Participant::security_summary() const {
  return security_.enabled ? "secured as dsaa." + security_.identity : "unsecured";
}

std::string Participant::refusal_hint(const std::string& action) const {
  if (!security_.enabled) return "unknown profile?";
  return "unknown profile, or DDS Security does not let identity '" + security_.identity + "' " + action +
         " it: see its grant in deploy/security/permissions.yaml";
}

}  // namespace dsaa::runtime
